"""The `nbv_planner` component: the explorer (uav_explorer.planning.explorer) with its strategy and
fallback, built from the planner's parameters, ROS-free.

The strategies come from the registry with their parameter blocks ``~<strategy>/...``; randomness from
``~seed`` only, one generator shared by the strategy and its fallback.
"""
import yaml

from uav_explorer.core import params, resources
from uav_explorer.core.params import Param, Spec, non_negative, positive
from uav_explorer.planning import explorer, strategies


def strategy_name(v):
    return None if v else 'must name a strategy (registered, or module:Class)'


NODE_PARAMS = [
    Param('strategy', str, 'the next-best-view strategy: a registered name (see the blocks below) or '
          'module:Class', strategy_name),
    Param('fallback', str, "the strategy used when the strategy has no goal ('' : hover instead)"),
    Param('seed', int, 'seeds every random choice', non_negative),
    Param('world', str, "a world name or path (its bounds, targets and takeoff height)"),
    Param('brake', str, "the cluttered-world settings: 'auto' (the world's file says), 'true' or 'false'"),
    Param('allow_unknown', bool, 'paths may cross Unknown Regions'),
    Param('arrival_tolerance', float, '[m] a goal this near is reached: replan', positive),
    Param('stall_timeout', float, '[s] sim time without 0.25 m of progress: replan', positive),
    Param('goal_timeout', float, '[s] sim time on one goal: replan', positive),
    Param('takeoff_tolerance', float, '[m] takeoff is done this near the takeoff height', positive),
    Param('base_frame', str, "the quadrotor's body frame"),
    Param('frame_id', str, 'the map frame'),
    Param('tf_timeout', float, "[s] wall time to wait for the quadrotor's pose at a grid's stamp", non_negative),
    Param('service_timeout', float, '[s] wall time to wait for the plan_path service at start, and for each answer',
          positive),
    Param('lockstep', bool, 'acknowledge on `processed`'),
]
#: the node's own parameters, then each registered strategy's block ~<name>/...
PARAMS = Spec('nbv_planner', NODE_PARAMS + [p for name in strategies.names()
                                            for p in strategies.block_spec(strategies.get(name))])


class BuildError(ValueError):
    """A strategy that cannot be built; ``key`` is the parameter to name (~strategy, ~fallback, a block's)."""

    def __init__(self, key, message):
        super().__init__('~%s: %s' % (key, message))
        self.key = key


def make_strategy(key, spec, P, rng, world, get_param=None):
    """The strategy `spec` with its block.

    Args:
        key (str): the parameter that named it (for the message).
        spec (str): a registered name or module:Class.
        P (dict): PARAMS' values (the registered strategies' blocks among them).
        rng (np.random.Generator), world (World).
        get_param (callable or None): a private name -> value or params.MISSING, for the block of a
            module:Class strategy (read here, since PARAMS cannot list it).

    Raises:
        BuildError: naming the key (unknown strategy, bad block, a bad combination).
    """
    try:
        cls = strategies.get(spec)
        if ':' in spec:  # from outside the package: its block is read here, not in PARAMS
            block = strategies.block_name(cls)
            get = get_param or (lambda n: params.MISSING)
            values = strategies.read_block(cls, lambda n: get('%s/%s' % (block, n)), {})
        else:
            prefix = spec + '/'
            values = {k[len(prefix):]: v for k, v in P.items() if k.startswith(prefix)}
        return strategies.build(spec, values, rng, world)
    except strategies.StrategyError as e:
        raise BuildError(key, str(e))
    except (params.ParamError, ValueError) as e:
        raise BuildError(key, '%s: %s' % (spec, e))


def make_pair(P, rng, world, get_param=None):
    """(strategy, fallback or None). A strategy may name its own fallback in its block (view_gain:
    frontier); it takes ~fallback's place.

    Raises:
        BuildError.
    """
    strategy = make_strategy('strategy', P['strategy'], P, rng, world, get_param)
    own = getattr(strategy, 'fallback_name', None)
    key, spec = ('fallback', P['fallback']) if own is None else ('%s/fallback' % P['strategy'], own)
    fallback = make_strategy(key, spec, P, rng, world, get_param) if spec and spec != P['strategy'] else None
    return strategy, fallback


def build(P, world, plan, rng, get_param=None):
    """The Explorer of one trial: takeoff, the replan triggers, the strategy and its fallback.

    Args:
        P (dict): PARAMS' values. world (World). plan (callable): the path planner (see Explorer).
        rng (np.random.Generator): seeded with ~seed.

    Returns:
        (explorer.Explorer, needs_cells): whether the strategy or its fallback reads the Cell map.

    Raises:
        BuildError.
    """
    strategy, fallback = make_pair(P, rng, world, get_param)
    ex = explorer.Explorer(
        strategy, fallback, plan, world.bounds_min[2] + world.takeoff_height,
        arrival_tolerance=P['arrival_tolerance'], stall_ns=int(P['stall_timeout'] * 1e9),
        goal_ns=int(P['goal_timeout'] * 1e9), takeoff_tolerance=P['takeoff_tolerance'],
        allow_unknown=P['allow_unknown'], name=P['strategy'],
        view_extra={'bounds': (world.bounds_min.copy(), world.bounds_max.copy())})
    needs_cells = any(getattr(s, 'needs_cells', False) for s in (strategy, fallback) if s is not None)
    return ex, needs_cells


def from_config(spec, rng, world=None, **overrides):
    """A strategy built as the node builds it: its block from config/nbv_planner.yaml (the one place
    of its defaults), with `overrides` on top — for benchmarks, tests and the sweep's checks.

    Raises:
        StrategyError, params.ParamError, ValueError: as the node would refuse them.
    """
    cls = strategies.get(spec)
    with open(resources.config('nbv_planner.yaml')) as f:
        block = (yaml.safe_load(f) or {}).get(strategies.block_name(cls)) or {}
    values = strategies.read_block(cls, lambda n: overrides.get(n, params.MISSING), block)
    unknown = sorted(set(overrides) - {p.name for p in getattr(cls, 'PARAMS', [])})
    if unknown:
        raise params.ParamError('~%s: no parameter %s' % (strategies.block_name(cls), ', '.join(unknown)))
    return strategies.build(spec, values, rng, world)


#: nbv_planner parameters a trial sets from its own arguments (world:=, strategy:=, seed:=), not a
#: variant file
PER_TRIAL = ('strategy', 'seed', 'world')


def read_variant(path, worlds, names, world_name=lambda w: w):
    """The text and the mapping of a variant file (``nbv_params:=`` / ``--nbv-params``: nbv_planner
    parameters over its defaults), checked as nbv_planner would check them in every trial: YAML that
    parses, each key a parameter of nbv_planner (its own or a strategy's block) that a trial does not
    set itself, each value of its kind and in range, and each strategy of `names` built with it in each
    world of `worlds` (a height band outside a world is refused here, not in the trial).

    Raises:
        ValueError: naming the file, and the key or the line.
    """
    import numpy as np
    from uav_explorer.core.world import load_world
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        raise ValueError('%s: cannot be read (%s)' % (path, e.strerror or e))
    try:
        tree = yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise ValueError('%s: not YAML: %s' % (path, ' '.join(str(e).split())))
    spec = PARAMS
    outside = [strategies.get(n) for n in names if ':' in n]  # their blocks are theirs to read
    if outside:
        spec = Spec('nbv_planner', PARAMS.params + [p for cls in outside for p in strategies.block_spec(cls)])
    try:
        flat = spec.flatten(tree if tree is not None else [], path)
        unknown = spec.unknown(flat)
        if unknown:
            raise params.ParamError('%s is not a parameter of nbv_planner' % ', '.join('~' + n for n in unknown))
        fixed = sorted(set(flat) & set(PER_TRIAL))
        if fixed:
            raise params.ParamError('~%s is set per trial (world:=, strategy:=, seed:=), not here'
                                    % ', '.join(fixed))
        for name, value in flat.items():
            spec.by_name[name].convert(value)
    except params.ParamError as e:
        raise ValueError('%s: %s' % (path, str(e)[len(path) + 2:] if str(e).startswith(path + ': ') else e))
    for s in names:
        cls = strategies.get(s)
        block = (tree or {}).get(strategies.block_name(cls)) or {}
        if ':' in s:  # built as the node builds it: its block from the file alone
            for w in worlds:
                try:
                    strategies.build(s, strategies.read_block(cls, lambda n: block.get(n, params.MISSING), {}),
                                     np.random.default_rng(0), load_world(w))
                except (params.ParamError, ValueError) as e:
                    raise ValueError('%s: %s in world %s: %s' % (path, s, world_name(w), e))
            continue
        for w in worlds:
            try:
                from_config(s, np.random.default_rng(0), load_world(w), **block)
            except (params.ParamError, ValueError) as e:
                raise ValueError('%s: %s in world %s: %s' % (path, s, world_name(w), e))
    return text, tree
