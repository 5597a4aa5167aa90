"""Where a component's parameter values come from, ROS-free.

A value is what the user set (the parameter server, or the engine's overrides), else the default:
``config/<node>.yaml``, with ``config/<node>_brake.yaml`` on top when the trial flies with the
cluttered-world settings. Whether it does is the world's to say (its file's ``cluttered`` key, see
uav_explorer.core.world) unless ``brake`` overrides it ('true' / 'false'; 'auto' follows the world).
"""
from uav_explorer.core import params, resources

#: the nodes whose defaults change in a cluttered world, and the file that changes them
BRAKE_FILES = {'controller': 'controller_brake.yaml', 'occupancy_grid': 'occupancy_grid_brake.yaml',
               'nbv_planner': 'nbv_planner_brake.yaml'}
BRAKE_VALUES = ('auto', 'true', 'false')


def brake_value(v):
    """The `brake` setting as one of BRAKE_VALUES: a bool (as roslaunch hands `true` over) or a string.

    Raises:
        params.ParamError: anything else, naming ~brake.
    """
    if isinstance(v, bool):
        return 'true' if v else 'false'
    s = str(v).strip().lower()
    s = {'1': 'true', '0': 'false', '': 'auto'}.get(s, s)
    if s not in BRAKE_VALUES:
        raise params.ParamError("~brake: must be auto, true or false, got %r" % (v,))
    return s


def cluttered(world, brake='auto'):
    """Whether a trial in `world` flies with the cluttered-world settings (`brake` overrides the world)."""
    b = brake_value(brake)
    if b == 'auto':
        return bool(world is not None and world.cluttered)
    return b == 'true'


def defaults(spec, world=None, brake='auto'):
    """The flattened defaults of a node: its YAML, and its brake overlay when the trial is cluttered.

    Raises:
        params.ParamError: a file that does not parse; resources.ResourceError: no package found.
    """
    out = spec.load_defaults(resources.config(spec.yaml_name))
    if spec.node in BRAKE_FILES and cluttered(world, brake):
        out.update(spec.load_defaults(resources.config(BRAKE_FILES[spec.node])))
    return out


def read(spec, get=None, world=None, brake='auto'):
    """Every parameter of `spec`: ``get(name)`` (params.MISSING when unset), else the defaults above.

    Raises:
        params.ParamError: naming the parameter.
    """
    return spec.read(get or (lambda name: params.MISSING), defaults(spec, world, brake))


def read_node(spec, get=None):
    """A node's parameters as the node reads them: ``get(name)`` (params.MISSING when unset) — a bool
    ``brake`` as roslaunch hands it over is read as 'true'/'false' — else its defaults, with its
    cluttered-world overlay when the node has ``~brake`` and its ``~world`` is cluttered.

    Raises:
        params.ParamError: naming the parameter; uav_explorer.core.world.WorldError: a bad ~world.
    """
    get = get or (lambda name: params.MISSING)

    def value(name):
        v = get(name)
        return brake_value(v) if name == 'brake' and v is not params.MISSING else v
    world, brake = None, 'auto'
    if 'brake' in spec.by_name:
        from uav_explorer.core.world import load_world
        base = spec.load_defaults(resources.config(spec.yaml_name))
        name = value('world')
        world = load_world(base.get('world') if name is params.MISSING else name)
        b = value('brake')
        brake = brake_value(base.get('brake', 'auto') if b is params.MISSING else b)
    return read(spec, value, world, brake)
