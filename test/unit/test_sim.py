"""The simulator without ROS: velocity tracking, collisions, determinism, the LIDAR."""
import numpy as np
import pytest

from uav_explorer.sim.simulator import Simulator
from uav_explorer.core.world import load_world


@pytest.fixture(scope='module')
def room():
    return load_world('single_target')


def fly(sim, seconds, linear, yaw_rate=0.0):
    for _ in range(int(round(seconds * sim.physics_rate))):
        sim.command(linear, yaw_rate)
        sim.step()


def test_rests_on_the_floor_without_a_collision(room):
    sim = Simulator(room)
    fly(sim, 1.0, [0, 0, 0])
    assert abs(sim.state()[0][2] - 0.2) < 0.01
    assert sim.collisions == 0


def test_climb_and_a_1_m_per_s_step_is_reached_within_1_s(room):
    sim = Simulator(room)
    fly(sim, 2.0, [0, 0, 0.8])
    z = sim.state()[0][2]
    assert 1.2 < z < 2.0
    fly(sim, 1.0, [0, 0, 0])
    t_reach = None
    for k in range(int(3 * sim.physics_rate)):
        sim.command([1.0, 0, 0], 0.0)
        sim.step()
        v = sim.state()[2]
        if t_reach is None and abs(v[0] - 1.0) < 0.1:
            t_reach = (k + 1) / sim.physics_rate
    assert t_reach is not None and t_reach <= 1.0, t_reach
    v = sim.state()[2]
    assert abs(v[0] - 1.0) < 0.03 and abs(v[1]) < 0.03 and abs(v[2]) < 0.03
    assert sim.collisions == 0


def test_linear_command_is_in_the_yaw_aligned_frame(room):
    sim = Simulator(room)
    fly(sim, 2.0, [0, 0, 0.8])
    fly(sim, np.pi / 2 / 1.0, [0, 0, 0], 1.0)   # yaw +90 degrees at 1 rad/s
    fly(sim, 0.5, [0, 0, 0])
    fly(sim, 2.0, [1.0, 0, 0])                 # body x now points along world +y
    v = sim.state()[2]
    assert v[1] > 0.9 and abs(v[0]) < 0.15, v


def test_no_command_for_half_a_second_hovers_in_place(room):
    sim = Simulator(room)
    fly(sim, 2.0, [0, 0, 0.8])
    fly(sim, 1.0, [0.5, 0, 0])
    for _ in range(int(4 * sim.physics_rate)):
        sim.step()                              # no commands at all
    p0 = sim.state()[0]
    for _ in range(int(2 * sim.physics_rate)):
        sim.step()
    assert np.linalg.norm(sim.state()[0] - p0) < 0.02
    assert np.linalg.norm(sim.state()[2]) < 0.02


def test_nan_command_is_refused_and_the_last_one_kept(room):
    sim = Simulator(room)
    assert sim.command([0, 0, 0.5], 0.0)
    assert not sim.command([np.nan, 0, 0], 0.0)
    assert not sim.command([0, 0, 0], np.inf)
    np.testing.assert_allclose(sim.flight.command.linear, [0, 0, 0.5])


def test_driving_into_a_wall_counts_one_collision(room):
    sim = Simulator(room)
    fly(sim, 2.0, [0, 0, 0.6])
    assert sim.collisions == 0
    events = []
    for _ in range(int(4 * sim.physics_rate)):
        sim.command([-1.0, 0, 0], 0.0)         # toward the wall at x = 0
        events += sim.step()
    assert sim.collisions >= 1
    assert events[0].other == 'wall_x0'
    assert sim.state()[0][0] < 0.5


def run_trajectory(room, seed):
    sim = Simulator(room, seed=seed)
    out, scans = [], []
    for k in range(int(6 * sim.physics_rate)):
        t = k / sim.physics_rate
        sim.command([0.6 * np.sin(t), 0.4, 0.5 if t < 3 else -0.2], 0.3)
        sim.step()
        out.append(sim.state()[0])
        if sim.scan_due():
            scans.append(sim.scan().ranges)
    return np.array(out), np.array(scans)


def test_same_seed_and_commands_give_the_same_trajectory(room):
    a, sa = run_trajectory(room, 3)
    b, sb = run_trajectory(room, 3)
    assert np.max(np.abs(a - b)) < 1e-6
    np.testing.assert_array_equal(sa, sb)
    _, sc = run_trajectory(room, 4)
    assert not np.array_equal(sa, sc)           # the seed drives the range noise


def test_scan_of_a_hovering_quadrotor_sees_the_room(room):
    sim = Simulator(room)
    fly(sim, 2.0, [0, 0, 0.6])
    fly(sim, 1.0, [0, 0, 0])
    scan = sim.scan()
    assert scan.ranges.shape == (1081,)
    finite = np.isfinite(scan.ranges)
    assert finite.mean() > 0.95                # walls all around at ~1.3 m height
    assert scan.ranges[finite].min() >= 0.2 and scan.ranges[finite].max() <= 15.0
