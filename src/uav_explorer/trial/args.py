"""The trial command's arguments: ``name:=value`` items, checked by the nodes' own rules before anything
runs, with the defaults of experiment.launch (uav_explorer.trial.interface). ROS-free."""
import math
import os
import re

import yaml

from uav_explorer.trial import interface


#: launch arguments that are booleans
BOOLEANS = ('overwrite', 'gui', 'rviz', 'record')
#: the trial command's own arguments, beside the ones experiment.launch declares: name -> (choices, default)
OWN = {'engine': (('ros', 'inproc'), 'ros'), 'master': (None, '')}
#: what only the ROS graph does: refused with engine:=inproc when set to anything but these
GRAPH_ONLY = {'gui': ('false', '0'), 'rviz': ('false', '0'), 'record': ('false', '0'), 'real_time_factor': ('0', '0.0')}
#: the five every trial states in its summary and folder name; their defaults are experiment.launch's
STATED = ('world', 'strategy', 'seed', 'duration', 'out')


class Refused(ValueError):
    """The trial was refused before anything ran; the message names the argument and why."""


def parse_args(items):
    """``name:=value`` items as an ordered dict; raises Refused on anything else."""
    out = {}
    for item in items:
        name, sep, value = item.partition(':=')
        if not sep or not name:
            raise Refused('%r: expected name:=value (as roslaunch takes them)' % item)
        out[name] = value
    return out


def check_args(args):
    """Checks the launch arguments of experiment.launch; returns them with defaults filled in.

    The checks are the nodes' own (their PARAMS), so a value refused here is one a node would refuse;
    an argument experiment.launch does not declare is refused with the nearest one it does.

    Raises:
        Refused: the first bad argument, named.
    """
    from uav_explorer.components import config
    from uav_explorer.components.experiment_monitor import PARAMS as MONITOR
    from uav_explorer.core.params import ParamError
    from uav_explorer.core.world import WorldError, load_world, world_names
    from uav_explorer.planning import strategies
    known = list(interface.declared()) + list(OWN)
    for name in args:
        if name not in known:
            near = interface.nearest(name, known)
            raise Refused('%s:=%s: experiment.launch declares no argument %r%s (its arguments: %s)'
                          % (name, args[name], name, '; did you mean %r?' % near if near else '', ', '.join(known)))
    a = dict(args)
    for name, (choices, default) in OWN.items():
        a.setdefault(name, default)
        if choices is not None and a[name] not in choices:
            raise Refused('%s:=%s: expected one of %s' % (name, a[name], ', '.join(choices)))
    if a['master'] and not re.match(r'^https?://[^/:]+:\d+/?$', a['master']):
        raise Refused('master:=%s: expected a ROS master URI, http://HOST:PORT' % a['master'])
    if a['engine'] == 'inproc':
        for name, off in GRAPH_ONLY.items():
            if name in a and a[name].strip().lower() not in off:
                raise Refused('%s:=%s: only the ROS graph does that (engine:=ros); the in-process engine runs '
                              'headless as fast as it can' % (name, a[name]))
    launch = interface.defaults()
    for name in STATED:
        a.setdefault(name, launch[name])
    for name in ('seed', 'duration'):
        raw = a[name]
        try:
            value = yaml.safe_load(raw) if raw.strip() else raw
        except yaml.YAMLError:
            value = raw
        try:
            MONITOR.by_name[name].convert(value)
        except ParamError as e:
            raise Refused('%s:=%s: %s' % (name, raw, str(e).split(': ', 1)[1]))
        if name == 'duration' and not math.isfinite(float(value)):
            raise Refused('duration:=%s: must be a finite number of sim seconds' % raw)
    for name in BOOLEANS:
        if name in a and a[name].strip().lower() not in ('true', 'false', '1', '0'):
            raise Refused('%s:=%s: expected true or false' % (name, a[name]))
    if 'brake' in a:
        try:
            config.brake_value(a['brake'])
        except ParamError:
            raise Refused('brake:=%s: expected auto, true or false' % a['brake'])
    if a.get('ns'):
        import rosgraph.names
        if not rosgraph.names.is_legal_name(a['ns']) or not a['ns'].strip('/'):
            raise Refused('ns:=%s: not a ROS namespace (letters, digits, _ and /, starting with a letter)' % a['ns'])
    try:
        load_world(a['world'])
    except WorldError as e:
        raise Refused('world:=%s: %s' % (a['world'], e))
    except (OSError, ValueError) as e:
        raise Refused('world:=%s: unknown world (%s); valid names: %s'
                      % (a['world'], e, ', '.join(world_names())))
    try:
        strategies.get(a['strategy'])
    except strategies.StrategyError as e:
        raise Refused('strategy:=%s: %s' % (a['strategy'], e))
    if a.get('nbv_params'):
        if not os.path.isfile(a['nbv_params']):
            raise Refused('nbv_params:=%s: no such file' % a['nbv_params'])
        from uav_explorer.components.nbv_planner import read_variant
        try:
            read_variant(a['nbv_params'], [a['world']], [a['strategy']])
        except ValueError as e:
            raise Refused('nbv_params:=%s' % e)
    return a
