"""One place for the launch interface's defaults: experiment.launch. The trial command, the sweep, the
other launch files, the nodes' YAMLs and the Makefile follow it; this fails when one of them disagrees."""
import os

import pytest
import yaml

from uav_explorer.core import resources
from uav_explorer.study.sweep import args as sweep_args
from uav_explorer.trial import args as trial_args
from uav_explorer.trial import interface

LAUNCH = interface.defaults()


def test_experiment_launch_declares_the_five_a_trial_states():
    for name in trial_args.STATED:
        assert LAUNCH.get(name), name


def test_the_trial_command_fills_in_experiment_launchs_defaults():
    filled = trial_args.check_args({})
    assert {k: filled[k] for k in trial_args.STATED} == {k: LAUNCH[k] for k in trial_args.STATED}


@pytest.mark.parametrize('launch', ['sim.launch', 'mapping.launch', 'planning.launch'])
def test_the_other_launch_files_share_the_defaults_of_the_arguments_they_share(launch):
    theirs = interface.defaults(launch)
    # sim.launch's duration is 0 (the sim alone runs until stopped): not the same argument
    for name in set(theirs) & set(LAUNCH) - {'duration', 'wait_for'}:
        assert theirs[name] == LAUNCH[name], '%s: %s=%s, experiment.launch says %s' % (
            launch, name, theirs[name], LAUNCH[name])


@pytest.mark.parametrize('node, keys', [('experiment_monitor', ('world', 'strategy', 'seed', 'duration', 'out', 'brake')),
                                        ('nbv_planner', ('world', 'strategy', 'seed', 'brake')),
                                        ('sim', ('world', 'seed')), ('occupancy_grid', ('world', 'brake')),
                                        ('controller', ('world', 'brake'))])
def test_each_nodes_yaml_has_the_launch_defaults_for_rosrun_without_a_launch_file(node, keys):
    with open(resources.config(node + '.yaml')) as f:
        values = yaml.safe_load(f)
    for k in keys:
        assert str(values[k]) == LAUNCH[k] or float(values[k]) == float(LAUNCH[k]), (node, k, values[k], LAUNCH[k])


def test_the_sweep_runs_trials_of_the_launch_files_duration_by_default():
    a = sweep_args.parser().parse_args(['--out', 'x'])
    assert a.duration == float(LAUNCH['duration'])


def test_the_makefile_restates_none_of_the_defaults():
    with open(os.path.join(resources.package_dir(), 'Makefile')) as f:
        text = f.read()
    for name in ('world', 'strategy', 'duration'):
        assert LAUNCH[name] not in text, 'the Makefile says %s (%s) itself' % (LAUNCH[name], name)


def test_an_argument_the_launch_file_does_not_declare_is_refused_with_the_nearest():
    with pytest.raises(trial_args.Refused, match="duraton:=20: experiment.launch declares no argument 'duraton'; "
                                                 "did you mean 'duration'"):
        trial_args.check_args({'duraton': '20'})
    with pytest.raises(trial_args.Refused, match="declares no argument 'zzz'"):
        trial_args.check_args({'zzz': '1'})
