"""A trial's parameters as experiment.launch sets them, read with roslaunch's own XML loader: the same
``<param>``, ``<rosparam>`` and ``$(eval ...)`` as ``roslaunch`` applies, without a master.

Each node of the engine reads its parameters from what this returns, exactly as the node in the graph
reads them from the parameter server: a value the launch file sets, else the node's defaults
(uav_explorer.components.config).
"""
import os

from uav_explorer.core import params, resources


class ParamTree:
    """The parameter server of one launch, for the engine: ``get(node, name)`` is ``rospy.get_param(
    '~' + name)`` of that node (a dict for a name with leaves under it, as the server answers)."""

    def __init__(self, values, ns='/'):
        self.values = dict(values)
        self.ns = ns if ns.endswith('/') else ns + '/'

    def get(self, node, name, default=params.MISSING):
        key = '%s%s/%s' % (self.ns, node, name)
        if key in self.values:
            return self.values[key]
        prefix = key + '/'
        under = {k[len(prefix):]: v for k, v in self.values.items() if k.startswith(prefix)}
        if not under:
            return default
        tree = {}
        for k, v in under.items():
            d = tree
            parts = k.split('/')
            for p in parts[:-1]:
                d = d.setdefault(p, {})
            d[parts[-1]] = v
        return tree

    def getter(self, node):
        """name -> value or params.MISSING, for components.config.read."""
        return lambda name: self.get(node, name)

    def relative(self):
        """(name, default) -> value with names relative to the launch's namespace ('controller/brake_speed')."""
        def get(name, default=None):
            node, _, rest = name.partition('/')
            return self.get(node, rest, default)
        return get


def load(args, launch='experiment.launch'):
    """The parameters experiment.launch sets for these ``name:=value`` arguments.

    Args:
        args (dict): launch arguments (strings), as the trial command checked them.

    Returns:
        ParamTree.

    Raises:
        roslaunch.core.RLException: the launch file refuses them.
    """
    import roslaunch.config
    import roslaunch.xmlloader
    config = roslaunch.config.ROSLaunchConfig()
    argv = ['engine'] + ['%s:=%s' % kv for kv in args.items()]
    roslaunch.xmlloader.XmlLoader().load(os.path.join(resources.package_dir(), 'launch', launch), config,
                                         argv=argv, verbose=False)
    ns = '/' + args['ns'].strip('/') + '/' if args.get('ns') else '/'
    return ParamTree({k: p.value for k, p in config.params.items()}, ns)
