"""The §III-E path follower (uav_explorer.control.controller): scaling law, densify, limits, goal, frames."""
import math

import numpy as np
import pytest

from uav_explorer.control import controller
from uav_explorer.control.controller import PathFollower, densify, sigmoid_scale


def test_scaling_law_hand_values():
    assert sigmoid_scale(0.0) == pytest.approx(2 / (1 + math.exp(-1.125)))
    assert sigmoid_scale(0.0) == pytest.approx(1.50983, abs=1e-5)
    assert sigmoid_scale(0.9) == pytest.approx(1.0)
    assert sigmoid_scale(1.7) == pytest.approx(2 / (1 + math.e))
    assert sigmoid_scale(20.0) < 1e-9
    assert np.all(np.diff(sigmoid_scale(np.linspace(0, 5, 50))) < 0)


def test_densify_spacing_and_endpoints():
    pts = np.array([[0, 0, 0], [1, 0, 0], [1, 0.33, 2], [1, 0.33, 2], [0, 0, 0]], dtype=float)
    d = densify(pts, step=0.05)
    gaps = np.linalg.norm(np.diff(d, axis=0), axis=1)
    assert gaps.max() <= 0.05 + 1e-12
    np.testing.assert_allclose(d[0], pts[0])
    np.testing.assert_allclose(d[-1], pts[-1])
    for p in pts:  # every original point is kept
        assert np.min(np.linalg.norm(d - p, axis=1)) < 1e-12
    assert len(densify(np.array([[1, 2, 3.0]]))) == 1
    assert densify(np.zeros((0, 3))).shape == (0, 3)
    with pytest.raises(ValueError):
        densify(pts, step=0)
    np.testing.assert_allclose(densify([[0, 0, 0], [0.1, 0, 0]], step=0.05), [[0, 0, 0], [0.05, 0, 0], [0.1, 0, 0]])


def straight(length=5.0):
    return densify(np.array([[0, 0, 1], [length, 0, 1]], dtype=float), 0.05)


def test_command_on_the_path_aims_lookahead_ahead():
    f = PathFollower(v_max=10.0, lookahead=1.0, gain=1.0)
    v, done = f.command(straight(), np.array([0.0, 0.0, 1.0]))
    assert not done
    np.testing.assert_allclose(v, [1.0 * sigmoid_scale(0.0), 0, 0], atol=1e-9)


def test_literal_paper_law_is_very_slow():
    f = PathFollower(lookahead=0.05, gain=1.0)
    v, _ = f.command(straight(), np.array([1.0, 0.0, 1.0]))
    assert np.linalg.norm(v) == pytest.approx(0.05 * sigmoid_scale(0.0), rel=1e-6)


def test_off_the_path_uses_the_scaled_error():
    f = PathFollower(v_max=10.0, lookahead=1.0, gain=2.0)
    p = np.array([2.0, 0.9, 1.0])
    v, _ = f.command(straight(), p)
    np.testing.assert_allclose(v, (np.array([3.0, 0, 1]) - p) * 1.0 * 2.0, atol=1e-9)


def test_velocity_is_clamped_to_v_max():
    f = PathFollower(v_max=0.5, lookahead=3.0, gain=5.0)
    v, _ = f.command(straight(), np.array([0.0, 0.0, 1.0]))
    assert np.linalg.norm(v) == pytest.approx(0.5)
    assert v[0] > 0 and abs(v[1]) < 1e-12


def test_done_at_the_goal_and_a_simulated_flight_reaches_it():
    path = densify(np.array([[0, 0, 1], [3, 0, 1], [3, 3, 2]], dtype=float))
    f = PathFollower()
    p, dt = path[0].copy(), 0.025
    for step in range(2000):
        v, done = f.command(path, p)
        if done:
            break
        assert np.linalg.norm(v) <= 2.0 + 1e-9
        p = p + v * dt
    assert done and np.linalg.norm(p - path[-1]) <= 0.15
    assert step * dt < 20.0  # ~7.2 m of path: the default lookahead flies, the paper's law would crawl
    v, done = f.command(path, path[-1] + [0.1, 0, 0])
    assert done and np.all(v == 0)


def test_a_closed_loop_is_not_done_at_its_start_and_never_jumps_back():
    ring = np.array([[math.cos(a), math.sin(a), 1.0] for a in np.linspace(0, 2 * math.pi, 33)])
    ring[-1] = ring[0]
    path = densify(ring, 0.05)
    f = PathFollower(lookahead=0.3)
    v, done = f.command(path, path[0])
    assert not done and v[1] > 0  # sets off along the loop
    p, last = path[0].copy(), 0
    for _ in range(4000):
        v, done = f.command(path, p)
        assert f.index >= last
        last = f.index
        if done:
            break
        p = p + v * 0.025
    assert done and f.index > len(path) - 20


def test_a_new_path_restarts_the_search():
    f = PathFollower()
    f.command(straight(5.0), np.array([4.0, 0, 1]))
    assert f.index > 0
    f.command(straight(5.0)[::-1].copy(), np.array([4.0, 0, 1]))
    assert f.index <= 20  # the new path starts at x = 5
    assert f.command(np.zeros((0, 3)), np.zeros(3))[1]


def test_world_to_yaw_frame_rotation():
    np.testing.assert_allclose(controller.world_to_yaw_frame([1, 0, 0.5], math.pi / 2), [0, -1, 0.5], atol=1e-12)
    np.testing.assert_allclose(controller.world_to_yaw_frame([1, 1, 0], math.pi / 4), [math.sqrt(2), 0, 0],
                               atol=1e-12)
    np.testing.assert_allclose(controller.world_to_yaw_frame([0.3, -2, 1], 0.0), [0.3, -2, 1])


def test_yaw_rate_hold_and_travel():
    assert controller.yaw_rate(0.0, [0, 0, 0], 'hold', hold_yaw=0.5) == pytest.approx(0.5)
    assert controller.yaw_rate(0.0, [0, 0, 0], 'hold', hold_yaw=3.0, max_rate=1.0) == pytest.approx(1.0)
    # The shorter way round: from 3.0 rad to -3.0 rad is +0.28 rad, not -6.
    assert controller.yaw_rate(3.0, [0, 0, 0], 'hold', hold_yaw=-3.0) == pytest.approx(2 * math.pi - 6.0)
    assert controller.yaw_rate(0.0, [0, 1, 0], 'travel', k=0.5, max_rate=2.0) == pytest.approx(math.pi / 4)
    assert controller.yaw_rate(1.0, [0.01, 0, 0], 'travel') == 0.0
    with pytest.raises(ValueError):
        controller.yaw_rate(0.0, [1, 0, 0], 'spin')


def fly_new_plan(brake, pillar, points, v0, a_max=2.0, dt=0.05, steps=200):
    """A new plan taken in flight, as the controller node does it, on a vehicle that accelerates at
    most a_max: the follower's command through the brake, whose near test asks the pillar's Occupied
    Regions (0.5 m) along the way the quadrotor stops; once stopped, back to the plan's start
    (after_brake). Returns the smallest gap [m] from the quadrotor's centre to the pillar's surface."""
    pillar, radius, res = np.asarray(pillar, dtype=float), 0.3, 0.5
    occupied = np.zeros((40, 40, 10), dtype=bool)
    lo, hi = np.floor((pillar - radius) / res).astype(int), np.floor((pillar + radius) / res).astype(int)
    occupied[lo[0]:hi[0] + 1, lo[1]:hi[1] + 1, :] = True
    points = np.asarray(points, dtype=float)
    path = densify(points)
    f = PathFollower(lookahead=0.6, gain=1.6)
    brake.new_path()
    p, v, gap = points[0].copy(), np.asarray(v0, dtype=float), np.inf
    for _ in range(steps):
        c, _ = f.command(path, p)
        was_braking = brake.braking
        c, braking = brake.filter(c, v, near=lambda: controller.obstacle_ahead(occupied, (0, 0, 0), res, p, v,
                                                                              2.0, 0.3))
        if braking:
            f.reset()
        if was_braking and not braking:
            path = controller.after_brake(points, p)
            f.reset()
            c, _ = f.command(path, p)
        dv = c - v
        n = np.linalg.norm(dv)
        if n > a_max * dt:
            dv *= a_max * dt / n
        v = v + dv
        p = p + v * dt
        gap = min(gap, np.linalg.norm(p[:2] - pillar) - radius)
    return gap


#: pillar_hall/random_walk/0 at t = 133.25 s (without surface_reach): flying +y at 1.15 m/s 0.45 m
#: beside pillar_9, a new plan turns back and west, round the pillar's side.
TURN_133 = dict(pillar=[5.0, 7.0], v0=[0.0, 1.15, 0.0],
                points=[[5.72, 6.59, 3.25], [5.75, 6.25, 3.25], [5.25, 6.25, 3.25], [4.75, 6.25, 3.25],
                        [4.25, 6.25, 3.25], [4.25, 6.75, 3.25]])
#: the same trial at t = 89.5 s (with surface_reach): flying -y at 1.42 m/s towards pillar_2's side,
#: 0.33 m from its nearest Occupied Region, a new plan turns it west and up, 92 degrees off its motion.
TURN_89 = dict(pillar=[3.0, 5.0], v0=[0.15, -1.42, 0.06],
               points=[[3.71, 5.75, 1.22], [3.75, 5.75, 1.25], [3.25, 5.75, 1.75], [2.75, 5.75, 1.75],
                       [2.25, 5.75, 1.75]])


#: pillar_hall/predefined/3 at t = 401.0 s (with the brake): flying north-west and up at 1.23 m/s
#: 0.47 m beside pillar_14's face, a new plan turns the command 75 degrees, west along y = 6.25: not a
#: reversal, but 0.35 m of momentum across the new way (1.19^2 / (2 * 2)).
TURN_401 = dict(pillar=[7.0, 7.0], v0=[-0.48, 1.04, 0.45],
                points=[[7.78, 6.34, 2.24], [7.75, 6.25, 2.25], [7.25, 6.25, 2.25], [6.75, 6.25, 2.25],
                        [6.25, 6.25, 2.25], [6.25, 5.75, 2.25]])
CORNER = 0.354  # a 0.5 x 0.5 m frame's corner from its centre


@pytest.mark.parametrize('case', [TURN_133, TURN_89], ids=['t133', 't89'])
def test_the_reversal_brake_keeps_the_frame_corner_off_the_pillar(case):
    off = controller.ReversalBrake(speed=0.0)
    assert fly_new_plan(off, **case) < CORNER and off.brakes == 0        # the cut that touched
    on = controller.ReversalBrake(speed=0.8, release=0.2)
    assert fly_new_plan(on, **case) > CORNER + 0.05 and on.brakes == 1
    sideways = controller.ReversalBrake(speed=0.8, release=0.2, sideways=0.1)
    assert fly_new_plan(sideways, **case) > CORNER + 0.05 and sideways.brakes == 1   # the same brake


def test_a_sharp_turn_short_of_a_reversal_brakes_with_sideways():
    reversals = controller.ReversalBrake(speed=0.8, release=0.2)
    assert fly_new_plan(reversals, **TURN_401) < CORNER and reversals.brakes == 0   # 75 degrees: not braked
    on = controller.ReversalBrake(speed=0.8, release=0.2, sideways=0.1)
    assert fly_new_plan(on, **TURN_401) > CORNER + 0.05 and on.brakes == 1


def test_sideways_brakes_by_the_motion_across_the_new_way():
    v = np.array([1.2, 0.0, 0.0])
    for degrees, brakes in ((10, False), (20, True), (75, True), (0, False)):
        b = controller.ReversalBrake(speed=0.8, release=0.2, sideways=0.03)   # 0.03 m: 16.8 deg at 1.2 m/s
        b.new_path()
        a = math.radians(degrees)
        assert b.filter(np.array([math.cos(a), math.sin(a), 0.0]), v)[1] == brakes, degrees
    b = controller.ReversalBrake(speed=0.8, release=0.2, sideways=0.1)
    b.new_path()
    assert not b.filter(np.array([math.cos(1.3), math.sin(1.3), 0.0]), [0.7, 0, 0])[1]   # slow: never
    b.new_path()
    assert not b.filter(np.zeros(3), v)[1]                                    # no direction to turn to
    with pytest.raises(ValueError, match='sideways'):
        controller.ReversalBrake(speed=0.8, release=0.2, sideways=-0.1)


def test_the_way_the_quadrotor_stops_is_what_the_brake_asks_about():
    # TURN_89: the nearest Occupied Region is 0.33 m from the position, beyond brake_near 0.3 m, but
    # 0.21 m from where the quadrotor comes to a stop, 0.50 m on (1.42^2 / (2 * 2)).
    occupied = np.zeros((10, 14, 8), dtype=bool)
    occupied[6, 10, :] = True                # [3.0, 3.5] x [5.0, 5.5]: pillar_2's Region
    p, v = np.array([3.71, 5.75, 1.22]), np.array([0.15, -1.42, 0.06])
    assert not controller.obstacle_near(occupied, (0, 0, 0), 0.5, p, 0.3)
    assert controller.obstacle_ahead(occupied, (0, 0, 0), 0.5, p, v, 2.0, 0.3)
    assert not controller.obstacle_ahead(occupied, (0, 0, 0), 0.5, p, v, 100.0, 0.3)  # stops within 1 cm
    assert not controller.obstacle_ahead(occupied, (0, 0, 0), 0.5, p, -v, 2.0, 0.3)   # flying away from it
    assert not controller.obstacle_ahead(occupied, (0, 0, 0), 0.5, p, np.zeros(3), 2.0, 0.3)
    assert controller.obstacle_ahead(occupied, (0, 0, 0), 0.5, p, np.zeros(3), 2.0, 0.34)  # hovering: the position


def test_after_a_brake_the_path_goes_back_to_the_plan_start_first():
    plan = np.array([[0.0, 0, 1], [1.0, 0, 1]])
    path = controller.after_brake(plan, [0.0, -0.5, 1.0], step=0.05)
    np.testing.assert_allclose(path[0], [0.0, -0.5, 1.0])
    assert np.any(np.all(np.isclose(path, [0.0, 0, 1]), axis=1))       # through the plan's start
    np.testing.assert_allclose(path[-1], [1.0, 0, 1])
    assert len(path) == 31                                              # 0.5 m + 1 m at 0.05 m


def test_the_reversal_brake_only_acts_on_a_new_path_that_turns_back_at_speed():
    b = controller.ReversalBrake(speed=0.8, release=0.2)
    ahead, back = np.array([1.0, 0, 0]), np.array([-1.0, 0, 0])
    b.new_path()
    v, braking = b.filter(ahead, [1.5, 0, 0])                     # same way: follows
    assert not braking and v is ahead
    b.new_path()
    assert not b.filter(back, [0.7, 0, 0])[1]                     # turns back, but slowly
    assert not b.filter(back, [1.5, 0, 0])[1]                     # fast, but not the first command
    b.new_path()
    v, braking = b.filter(back, [1.5, 0, 0])
    assert braking and np.all(v == 0) and b.brakes == 1
    assert b.filter(back, [0.5, 0, 0])[1]                         # hovers until below release
    v, braking = b.filter(back, [0.1, 0, 0])
    assert not braking and v is back
    assert not b.filter(back, [1.5, 0, 0])[1]                     # and the path is followed from then on


def test_the_reversal_brake_refuses_a_release_not_below_its_speed():
    with pytest.raises(ValueError, match='release'):
        controller.ReversalBrake(speed=0.5, release=0.5)
    controller.ReversalBrake(speed=0.0, release=0.2)              # off


def test_obstacle_near_measures_to_the_occupied_region_boxes():
    occupied = np.zeros((4, 4, 2), dtype=bool)
    occupied[2, 1, 0] = True                 # the box [1.0, 1.5] x [0.5, 1.0] x [0, 0.5] at res 0.5
    near = controller.obstacle_near
    assert near(occupied, (0, 0, 0), 0.5, (1.25, 0.75, 0.25), 0.0)          # inside
    assert near(occupied, (0, 0, 0), 0.5, (1.25, 1.39, 0.25), 0.4)          # 0.39 m off a face
    assert not near(occupied, (0, 0, 0), 0.5, (1.25, 1.41, 0.25), 0.4)
    assert near(occupied, (0, 0, 0), 0.5, (1.78, 1.28, 0.25), 0.4)          # 0.28 * sqrt 2 = 0.396 m off an edge
    assert not near(occupied, (0, 0, 0), 0.5, (1.8, 1.3, 0.25), 0.4)        # 0.424 m
    assert not near(occupied, (0, 0, 0), 0.5, (9.0, 9.0, 9.0), 0.4)          # outside the grid
    assert not near(np.zeros_like(occupied), (0, 0, 0), 0.5, (1.25, 0.75, 0.25), 1.0)


def test_the_reversal_brake_does_not_act_far_from_obstacles():
    b = controller.ReversalBrake(speed=0.8, release=0.2)
    b.new_path()
    asked = []
    v, braking = b.filter(np.array([-1.0, 0, 0]), [1.5, 0, 0], near=lambda: asked.append(1) or False)
    assert not braking and asked == [1] and b.brakes == 0
    b.new_path()
    b.filter(np.array([1.0, 0, 0]), [1.5, 0, 0], near=lambda: asked.append(2) or True)
    assert asked == [1]                      # not asked when the rest of the rule does not hold
