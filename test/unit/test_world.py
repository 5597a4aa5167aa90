"""World files: the shipped ones load; each kind of bad file is refused with file, key and reason."""
import textwrap

import numpy as np
import pytest

from uav_explorer.core import world
GOOD = """\
name: t
bounds: {min: [0, 0, 0], max: [10, 10, 5]}
start: [2, 2, 0]
takeoff_height: 2.0
room: {height: 2.5, thickness: 0.15}
objects:
  - {name: duck, mesh: duck.obj, position: [5, 5, 0], rpy: [1.5708, 0, 0], size: [1.65, 1.15, 1.54], target: true}
  - {name: pillar, cylinder: {radius: 0.3, height: 2.5}, position: [3, 7, 0]}
  - {name: crate, box: {size: [1.0, 1.0, 1.0]}, position: [7, 2, 0], rpy: [0, 0, 0.4]}
  - {name: ball, sphere: {radius: 0.4}, position: [8, 8, 0]}
"""


def write(tmp_path, text, name='w.yaml'):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return str(p)


def test_every_shipped_world_is_named_and_loads_the_held_out_ones_too():
    names = world.world_names()
    assert {'single_target', 'multiple_targets', 'office', 'warehouse', 'pillar_hall', 'held_out/atrium',
            'held_out/car_park'} <= set(names)
    for name in names:
        w = world.load_world(name)
        assert w.name == name.split('/')[-1]
        assert w.targets


def test_seed_geometry_of_single_target():
    w = world.load_world('single_target')
    duck = [s for s in w.surfaces() if s.name == 'duck'][0]
    lo, hi = duck.aabb()
    np.testing.assert_allclose(hi - lo, [1.65, 1.15, 1.54], atol=2e-3)
    np.testing.assert_allclose([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2]], [5, 5, 0], atol=1e-9)
    walls = {s.name: s.aabb() for s in w.surfaces() if s.kind == 'wall'}
    assert len(walls) == 4
    lo, hi = walls['wall_x0']
    np.testing.assert_allclose([lo[0], hi[0], lo[2], hi[2]], [-0.075, 0.075, 0.0, 2.5])


def test_all_shapes_of_the_design_example(tmp_path):
    w = world.load_world(write(tmp_path, GOOD))
    kinds = {s.name: s.kind for s in w.surfaces()}
    assert kinds['pillar'] == 'cylinder' and kinds['crate'] == 'box' and kinds['ball'] == 'sphere'
    ball = [s for s in w.surfaces() if s.name == 'ball'][0]
    np.testing.assert_allclose(ball.aabb()[0][2], 0.0, atol=1e-9)


def test_unknown_world_name_lists_the_valid_ones():
    with pytest.raises(world.WorldError) as e:
        world.load_world('no_such_world')
    assert 'single_target' in str(e.value) and 'held_out/atrium' in str(e.value)


BAD = [
    ('name: t\nbounds: {min: [0,0,0], max: [10,10,5]}\nstart: [2,2,0]\ncolour: red\n', 'colour', 'unknown key'),
    ('name: t\nstart: [2,2,0]\n', 'bounds', 'missing'),
    ('name: t\nbounds: {min: [0,0,0], max: [10,10]}\nstart: [2,2,0]\n', 'bounds.max', 'list of 3'),
    ('name: t\nbounds: {min: [0,0,0], max: [10,10,5]}\nstart: [2,2,0]\n'
     'objects:\n  - {name: d, mesh: nothere.obj, position: [5,5,0]}\n', 'mesh', 'neither a file'),
    ('name: t\nbounds: {min: [0,0,0], max: [10,10,5]}\nstart: [2,2,0]\n'
     'objects:\n  - {name: b, box: {size: [1,1,1]}, position: [9.8,5,0]}\n', 'position', 'outside the bounds'),
    ('name: t\nbounds: {min: [0,0,0], max: [10,10,5]}\nstart: [5,5,0]\n'
     'objects:\n  - {name: b, box: {size: [1,1,1]}, position: [5,5,0]}\n', 'start', 'inside'),
    ('name: t\nbounds: {min: [0,0,0], max: [10,10,5]}\nstart: [2,2,0]\n'
     'objects:\n  - {name: b, box: {size: [1,1]}, position: [5,5,0]}\n', 'box.size', 'list of 3'),
    ('name: t\nbounds: {min: [0,0,0], max: [10,10,5]}\nstart: [2,2,0]\n'
     'objects:\n  - {name: b, position: [5,5,0]}\n', 'objects[0]', 'exactly one of'),
    ('name: t\nbounds: {min: [0,0,0], max: [10,10,5]}\nstart: [2,2,0]\n'
     'objects:\n  - {name: b, sphere: {radius: -1}, position: [5,5,0]}\n', 'radius', 'positive'),
    ('name: t\nbounds: {min: [0,0,0], max: [10,10,5]}\nstart: [0.1,2,0]\nroom: {height: 2.5, thickness: 0.15}\n',
     'start', 'no room'),
    ('name: [unclosed\n', '(file)', 'not valid YAML'),
    ('- just\n- a list\n', '(file)', 'mapping'),
    ('name: t\nbounds: {min: [0,0,0], max: [10,10,5]}\nstart: [2,2,0]\nroom: {height: 2.5}\n', 'room.thickness',
     'missing'),
]


@pytest.mark.parametrize('text,key,reason', BAD)
def test_bad_files_name_the_file_the_key_and_the_reason(tmp_path, text, key, reason):
    path = write(tmp_path, text)
    with pytest.raises(world.WorldError) as e:
        world.load_world(path)
    message = str(e.value)
    assert message.startswith(path), message
    assert key in message, message
    assert reason in message, message


def test_a_broken_mesh_file_is_refused(tmp_path):
    (tmp_path / 'broken.obj').write_text('this is not an obj\n')
    path = write(tmp_path, 'name: t\nbounds: {min: [0,0,0], max: [10,10,5]}\nstart: [2,2,0]\n'
                           'objects:\n  - {name: m, mesh: broken.obj, position: [5,5,0]}\n')
    with pytest.raises(world.WorldError) as e:
        world.load_world(path)
    assert 'cannot load' in str(e.value) and 'broken.obj' in str(e.value)


def test_a_mesh_next_to_the_world_file_is_found(tmp_path):
    (tmp_path / 'tet.obj').write_text('v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n')
    path = write(tmp_path, 'name: t\nbounds: {min: [0,0,0], max: [10,10,5]}\nstart: [2,2,0]\n'
                           'objects:\n  - {name: m, mesh: tet.obj, position: [5,5,0], scale: 2.0}\n')
    w = world.load_world(path)
    lo, hi = [s for s in w.surfaces() if s.name == 'm'][0].aabb()
    np.testing.assert_allclose(hi - lo, [2, 2, 2])


def test_a_sized_mesh_may_be_yawed_and_size_is_its_own_extent(tmp_path):
    """size is the upright object's extent along its heading, across it and up; the yaw turns it
    about its footprint's centre, which stays at position. A tilt that is not a right angle is refused."""
    obj = '{name: duck, mesh: duck.obj, position: [5, 5, 0], rpy: [1.5708, 0, %s], size: [1.65, 1.15, 1.54]}'
    base = 'name: t\nbounds: {min: [0,0,0], max: [10,10,5]}\nstart: [2,2,0]\nobjects:\n  - '
    straight = world.load_world(write(tmp_path, base + obj % 0))
    yaw = 0.7
    turned = world.load_world(write(tmp_path, base + obj % yaw))
    a = [s for s in straight.surfaces() if s.name == 'duck'][0].vertices
    b = [s for s in turned.surfaces() if s.name == 'duck'][0].vertices
    c, s = np.cos(yaw), np.sin(yaw)
    expect = (a - [5, 5, 0]) @ np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]).T + [5, 5, 0]
    np.testing.assert_allclose(b, expect, atol=1e-9)  # the same duck, turned about its footprint's centre
    lo, hi = a.min(0), a.max(0)
    np.testing.assert_allclose(hi - lo, [1.65, 1.15, 1.54], atol=1e-6)
    with pytest.raises(world.WorldError, match='roll and pitch in multiples of pi/2'):
        world.load_world(write(tmp_path, base + '{name: duck, mesh: duck.obj, position: [5, 5, 0], '
                                                'rpy: [1.2, 0, 0.3], size: [1.65, 1.15, 1.54]}'))


def test_a_world_says_whether_it_is_cluttered_and_without_the_key_its_obstacles_say_it(tmp_path):
    from uav_explorer.core.world import WorldError, load_world
    assert not load_world('single_target').cluttered and not load_world('multiple_targets').cluttered
    assert all(load_world(w).cluttered for w in ('office', 'warehouse', 'pillar_hall', 'pillars_and_boxes'))
    base = 'name: t\nbounds: {min: [0, 0, 0], max: [6, 6, 3]}\nstart: [1, 1, 0]\n'
    crate = 'objects:\n  - {name: crate, box: {size: [1, 1, 1]}, position: [4, 4, 0]}\n'
    duck = 'objects:\n  - {name: duck, box: {size: [1, 1, 1]}, position: [4, 4, 0], target: true}\n'
    for text, want in ((base + crate, True), (base + duck, False), (base + 'cluttered: false\n' + crate, False),
                       (base + 'cluttered: true\n' + duck, True)):
        (tmp_path / 'w.yaml').write_text(text)
        assert load_world(str(tmp_path / 'w.yaml')).cluttered is want, text
    (tmp_path / 'w.yaml').write_text(base + 'cluttered: yes please\n')
    with pytest.raises(WorldError, match='cluttered.*true or false'):
        load_world(str(tmp_path / 'w.yaml'))
