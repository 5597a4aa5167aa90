"""The strategy registry: name -> class, and nothing else (a leaf, as rotors' ControllerFactory). ROS-free.

It knows no strategy: each registers itself in its own file, and importing
:mod:`uav_explorer.planning.strategies` registers the built-in ones. A strategy is a class with
``choose(view)`` (see uav_explorer.planning.view)::

    @register('frontier')
    class Frontier:
        PARAMS = [Param('min_distance', float, '[m] ...', non_negative)]  # its block ~frontier/...

        @classmethod
        def from_params(cls, params, rng, world):   # params: its block, read and checked
            return cls(params['min_distance'])

        def choose(self, view): ...

``PARAMS`` (uav_explorer.core.params.Param, names relative to the block) and ``from_params`` are
optional: without them the class is built as ``cls()``. A strategy kept outside the package is named
``module:Class`` (``strategy:=my_pkg.my_module:MyStrategy``); its block is ``~<Class.name>``, the
class attribute ``name`` or else the class name in lower case.
"""
import importlib

from uav_explorer.core import params as params_mod

_REGISTRY = {}


class StrategyError(ValueError):
    """A strategy name that is not registered, or a module:Class that cannot be used."""


def register(name):
    """Class decorator: registers a strategy under `name` (and sets ``cls.name``)."""
    def decorate(cls):
        if name in _REGISTRY and _REGISTRY[name] is not cls:
            raise ValueError('strategy %r is registered twice (%s, %s)' % (name, _REGISTRY[name], cls))
        if not callable(getattr(cls, 'choose', None)):
            raise TypeError('strategy %r: %s has no choose(view)' % (name, cls.__name__))
        cls.name = name
        _REGISTRY[name] = cls
        return cls
    return decorate


def names():
    """tuple of str: the strategies registered so far, in registration order."""
    return tuple(_REGISTRY)


def block_name(cls):
    """The name of a strategy's parameter block (``~<block>/...``)."""
    return getattr(cls, 'name', None) or cls.__name__.lower()


def get(spec):
    """The class of a registered name or of a ``module:Class``.

    Raises:
        StrategyError: not registered (naming the registered ones), a module that does not import,
            a missing attribute or one without ``choose``.
    """
    if ':' not in spec:
        if spec not in _REGISTRY:
            raise StrategyError('unknown strategy %r: registered are %s (or give module:Class)'
                                % (spec, ', '.join(_REGISTRY)))
        return _REGISTRY[spec]
    module, _, attr = spec.partition(':')
    try:
        mod = importlib.import_module(module)
    except Exception as e:  # ImportError, or whatever the module raises while it loads
        raise StrategyError('strategy %r: module %r does not import: %s: %s' % (spec, module, type(e).__name__, e))
    cls = getattr(mod, attr, None)
    if cls is None:
        raise StrategyError('strategy %r: module %r has no %r' % (spec, module, attr))
    if not callable(getattr(cls, 'choose', None)):
        raise StrategyError('strategy %r: %s has no choose(view) method' % (spec, attr))
    return cls


def block_spec(cls, prefix=''):
    """The Params of a strategy's block, named ``<prefix><block>/<param>``."""
    return [params_mod.Param(prefix + block_name(cls) + '/' + p.name, p.kind, p.doc, p.check, p.optional)
            for p in getattr(cls, 'PARAMS', [])]


def build(spec, block, rng, world):
    """A strategy instance from its name and its parameter block.

    Args:
        spec (str): a registered name or module:Class.
        block (dict): the block's values, read and checked (:func:`read_block`).
        rng (np.random.Generator): the planner's seeded generator (shared with the fallback).
        world (uav_explorer.core.world.World): what the strategy may know of the world (targets, bounds).

    Raises:
        StrategyError: see :func:`get`; ValueError from the strategy for a bad combination.
    """
    cls = get(spec)
    make = getattr(cls, 'from_params', None)
    return make(block, rng, world) if make is not None else cls()


def read_block(cls, get_value, defaults):
    """A strategy's block read and checked by its PARAMS.

    Args:
        cls (type): the strategy class.
        get_value (callable): name relative to the block -> value or params.MISSING.
        defaults (dict): the block's defaults (relative names).

    Returns:
        dict: relative name -> value.

    Raises:
        params.ParamError: naming ``~<block>/<param>``.
    """
    spec = params_mod.Spec('nbv_planner', block_spec(cls))  # its defaults: nbv_planner's YAML, or the user's
    prefix = block_name(cls) + '/'
    return {k[len(prefix):]: v for k, v in spec.read(lambda n: get_value(n[len(prefix):]),
                                                     {prefix + k: v for k, v in defaults.items()}).items()}
