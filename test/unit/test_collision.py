"""`rosrun uav_explorer collision TRIAL_DIR` (uav_explorer.trial.collision): a recorded collision flown
again in the engine, with the grid the planner had at the contact; a record the replay does not meet is
said so; bad input exits 2 naming what was wrong."""
import hashlib
import json
import os

import pytest

from uav_explorer.engine import launch
from uav_explorer.engine.trial import Engine
from uav_explorer.trial import collision

#: a room whose slab's corner is over the take-off point's frame corners: the climb touches it at 1 m
SLAB_ROOM = """name: slab_room
bounds: {min: [0, 0, 0], max: [6, 6, 3]}
start: [1.5, 1.5, 0]
cluttered: false
takeoff_height: 2.0
room: {height: 3.0, thickness: 0.15}
objects:
  - {name: slab, box: {size: [1.5, 1.5, 0.2]}, position: [2.5, 2.5, 1.0]}
  - {name: duck, mesh: duck.obj, position: [4, 4, 0], rpy: [1.5708, 0, 0], size: [1.65, 1.15, 1.54], target: true}
"""


@pytest.fixture(scope='module')
def record(tmp_path_factory):
    """A 3 s trial of the slab room that touched the slab: its folder."""
    tmp = tmp_path_factory.mktemp('collision')
    world = tmp / 'slab_room.yaml'
    world.write_text(SLAB_ROOM)
    out = tmp / 'trial'
    args = {'world': str(world), 'strategy': 'random_walk', 'seed': '0', 'duration': '3', 'out': str(out)}
    assert Engine(launch.load(args), say=lambda text: None).run() == ('ok', '')
    return out


def digests(folder):
    return {os.path.relpath(os.path.join(d, n), folder): hashlib.sha256(open(os.path.join(d, n), 'rb').read()).hexdigest()
            for d, _, names in os.walk(folder) for n in names}


def copy_with(record, tmp_path, **change):
    """The record's summary.json in a folder of its own, with its first collision event changed."""
    s = json.load(open(record / 'summary.json'))
    s['collision_events'][0].update(change)
    (tmp_path / 'summary.json').write_text(json.dumps(s))
    return tmp_path


@pytest.mark.integration
def test_a_recorded_collision_is_replayed_with_the_region_grid_round_the_body_and_the_contact(record, capsys):
    s = json.load(open(record / 'summary.json'))
    assert s['collisions'] >= 1 and s['collision_events'][0]['other'] == 'slab'
    before = digests(record)
    assert collision.main([str(record), '--json']) == 0
    report = json.loads(capsys.readouterr().out)
    assert report['reproduced'] and report['replayed'] == s['collision_events'][0]
    assert report['other'] == 'slab' and report['t'] == s['collision_events'][0]['t']
    assert report['plan']['points'][-1] == [1.5, 1.5, 2.0]          # the take-off climb it was flying
    held = ', '.join(r['holds'] for r in report['regions'])
    assert 'body' in held and 'contact' in held
    for r in report['regions']:                                        # each Region's 5 x 5 x 5 Cells, by layer
        assert r['status'] in ('Free', 'Occupied', 'Unknown') and len(r['cell_layers']) == 5
        assert all(c['free'] + c['occupied'] + c['unknown'] == 25 for c in r['cell_layers'])
        assert r['box_lo'][2] <= r['cell_layers'][0]['z'][0] < r['cell_layers'][-1]['z'][1] <= r['box_hi'][2]
    assert digests(record) == before                                   # the trial's folder is only read
    assert collision.main([str(record)]) == 0
    shown = capsys.readouterr().out
    assert 'replayed: the same contact, with slab' in shown and 'Cells z 0.90-1.00' in shown


@pytest.mark.integration
def test_a_record_the_replay_does_not_meet_is_said_not_reproduced_with_what_it_met(record, tmp_path, capsys):
    folder = copy_with(record, tmp_path, t=2.5)
    assert collision.main([str(folder)]) == 1
    out = capsys.readouterr().out
    t = json.load(open(record / 'summary.json'))['collision_events'][0]['t']
    assert 'not reproduced: the replay met slab at t=%.3f s, the record slab at t=2.500 s' % t in out


@pytest.mark.integration
def test_the_replay_flies_the_known_below_its_summary_states_whatever_the_overlay_says(record, tmp_path, capsys):
    # The slab room is not cluttered, so its overlay has no known_below; a summary that states one (as a
    # cluttered world's trial does since the setting came in) is flown with it, and one that states none
    # (the held-out records, flown before it) without it.
    s = json.load(open(record / 'summary.json'))
    assert 'known_below' not in s
    s['known_below'] = 0.2
    (tmp_path / 'summary.json').write_text(json.dumps(s))
    assert collision.main([str(tmp_path), '--json']) == 0     # the take-off climb meets the slab either way
    report = json.loads(capsys.readouterr().out)
    assert report['reproduced'] and report['settings'] == {}
    # the kept record replays without it (the fixture's own test), so the setting was the summary's


#: a summary as a trial writes it, cut to what a replay reads
SUMMARY = {'world': 'single_target', 'world_file': 'config/worlds/single_target.yaml', 'strategy': 'random_walk',
           'seed': 0, 'collisions': 1, 'collision_events': [{'t': 1.255, 'other': 'wall_x0', 'position': [0, 1, 1]}]}


def test_a_folder_without_a_summary_or_a_collision_or_that_event_exits_2_naming_it(tmp_path, capsys):
    assert collision.main([str(tmp_path)]) == 2
    assert 'summary.json: cannot read it' in capsys.readouterr().err
    (tmp_path / 'summary.json').write_text(json.dumps(dict(SUMMARY, collisions=0, collision_events=[])))
    assert collision.main([str(tmp_path)]) == 2
    assert 'no collision recorded (collisions: 0): nothing to replay' in capsys.readouterr().err
    (tmp_path / 'summary.json').write_text(json.dumps(SUMMARY))
    assert collision.main([str(tmp_path), '--event', '2']) == 2
    assert '--event 2: it records 1 collision event(s), 1 to 1' in capsys.readouterr().err


def test_a_world_that_is_neither_here_nor_shipped_exits_2_naming_it(tmp_path, capsys):
    (tmp_path / 'summary.json').write_text(json.dumps(dict(SUMMARY, world='nowhere', world_file='/gone/nowhere.yaml')))
    assert collision.main([str(tmp_path)]) == 2
    assert "world 'nowhere' (world_file '/gone/nowhere.yaml') is neither a file here nor a shipped world" \
        in capsys.readouterr().err


def test_a_kept_record_names_its_world_by_the_package_and_its_settings_become_the_trial_arguments(tmp_path):
    summary = {'world': 'car_park', 'world_file': 'config/worlds/held_out/car_park.yaml', 'strategy': 'fuel',
               'seed': 3, 'brake_speed': 0.8, 'nbv_params': {'fuel': {'top_views': 5}}}
    items = collision.replay_args(summary, {'t': 30.11}, 'OUT', 'here', str(tmp_path / 'p.yaml'))
    assert items[:4] == ['world:=held_out/car_park', 'strategy:=fuel', 'seed:=3', 'duration:=32']
    assert 'brake:=true' in items and 'nbv_params:=%s' % (tmp_path / 'p.yaml') in items
    assert 'fuel:\n  top_views: 5' in (tmp_path / 'p.yaml').read_text()
    plain = collision.replay_args(SUMMARY, {'t': 0.2}, 'OUT', 'here', str(tmp_path / 'unused.yaml'))
    assert plain[0] == 'world:=single_target' and 'brake:=false' in plain
    assert not any(i.startswith('nbv_params:=') for i in plain) and not (tmp_path / 'unused.yaml').exists()
