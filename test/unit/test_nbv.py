"""Next-best-view strategies (uav_explorer.planning.strategies.paper) on hand-made Region grids."""
import logging

import numpy as np
import pytest
from scipy import stats

from uav_explorer.planning.strategies import waypoints
from uav_explorer.planning.strategies.frontier import Frontier, FrontierRandom
from uav_explorer.planning.strategies.predefined import Predefined
from uav_explorer.planning.strategies.random_walk import RandomWalk
from uav_explorer.planning.view import make_view

from uav_explorer.core import params

from uav_explorer.components.nbv_planner import from_config
from uav_explorer.planning import strategies
from uav_explorer.core.world import load_world
from uav_explorer.core.status import FREE, OCCUPIED, UNKNOWN


def corridor(n=10, frontier_at=(), res=1.0, current=(0, 0, 0), blocked=()):
    """A (n, 1, 1) row of Free Regions with frontier flags; blocked Regions are Occupied."""
    status = np.full((n, 1, 1), FREE, dtype=np.uint8)
    for i in blocked:
        status[i] = OCCUPIED
    frontier = np.zeros(status.shape, dtype=bool)
    for i in frontier_at:
        frontier[i] = True
    return make_view(status, frontier, status == FREE, current, np.zeros(3), res)


def room(current=(1, 1, 0)):
    """A 6 x 6 x 1 room, a wall at i = 3 with a pocket behind it unreachable; frontier on its rim."""
    status = np.full((6, 6, 1), FREE, dtype=np.uint8)
    status[3, :, 0] = OCCUPIED
    frontier = np.zeros(status.shape, dtype=bool)
    frontier[0, :, 0] = frontier[:3, 5, 0] = True
    frontier[5, :, 0] = True  # behind the wall: never reachable
    return make_view(status, frontier, status == FREE, current, np.zeros(3), 0.5)


def test_frontier_prefers_the_band_beyond_min_distance():
    view = corridor(frontier_at=(1, 4, 7))
    assert Frontier(min_distance=1.5).choose(view) == (4, 0, 0)
    assert Frontier(min_distance=5.0).choose(view) == (7, 0, 0)
    assert Frontier(min_distance=0.0).choose(view) == (1, 0, 0)


def test_frontier_falls_back_to_the_nearest_when_the_band_is_empty():
    view = corridor(frontier_at=(2, 1))
    assert Frontier(min_distance=5.0).choose(view) == (1, 0, 0)


def test_frontier_uses_path_cost_and_reachability():
    # Frontier at 3 is straight-line near but behind an obstacle: not reachable in a corridor.
    view = corridor(frontier_at=(3, 8), blocked=(2,))
    assert Frontier().choose(view) is None
    view = room()
    goal = Frontier(min_distance=0.0).choose(view)
    assert goal[0] < 3 and view.frontier[goal]
    assert Frontier().choose(corridor()) is None  # no frontier at all


def test_frontier_skips_visited_frontiers_and_gives_up_when_only_those_are_left():
    f = Frontier(min_distance=0.0)
    assert f.choose(corridor(frontier_at=(2, 5))) == (2, 0, 0)
    assert f.choose(corridor(frontier_at=(2, 5), current=(2, 0, 0))) == (5, 0, 0)
    # Back at 0: 2 was visited and did not clear, so 5 — unless skip_visited is off (the paper).
    assert f.choose(corridor(frontier_at=(2, 5))) == (5, 0, 0)
    literal = Frontier(min_distance=0.0, skip_visited=False)
    literal.choose(corridor(frontier_at=(2, 5), current=(2, 0, 0)))
    assert literal.choose(corridor(frontier_at=(2, 5))) == (2, 0, 0)
    assert f.choose(corridor(frontier_at=(2,), current=(5, 0, 0))) is None  # only a visited one: random walk


def test_a_frontier_arrived_at_from_the_region_beside_it_is_visited_only_with_visit_radius():
    # office/frontier_random/2 in miniature: 0.5 m Regions, frontiers at 1 (centre x = 0.75) and 9;
    # from x = 2.25 the nearest is 1, and the quadrotor arrives at it within the 0.3 m arrival
    # tolerance from x = 1.02, still in Region 2.
    def at(x):
        status = np.full((10, 1, 1), FREE, dtype=np.uint8)
        frontier = np.zeros(status.shape, dtype=bool)
        frontier[[1, 9]] = True
        return make_view(status, frontier, status == FREE, (int(x // 0.5), 0, 0), np.zeros(3), 0.5,
                             pose=(np.array([x, 0.25, 0.25]), 0.0))
    literal = Frontier(min_distance=0.0)
    near = Frontier(min_distance=0.0, visit_radius=0.3)
    short = Frontier(min_distance=0.0, visit_radius=0.26)
    noisy = FrontierRandom(np.random.default_rng(0), min_distance=0.0, sigma=0.0, visit_radius=0.3)
    for f in (literal, near, short, noisy):
        assert f.choose(at(2.25)) == (1, 0, 0)
    assert literal.choose(at(1.02)) == (1, 0, 0) and (1, 0, 0) not in literal.visited   # back to it, for ever
    assert near.choose(at(1.02)) == (9, 0, 0) and (1, 0, 0) in near.visited         # reached, so visited
    assert noisy.choose(at(1.02)) == (9, 0, 0)
    assert short.choose(at(1.02)) == (1, 0, 0)                                       # 0.27 m is beyond 0.26


def test_random_walk_picks_only_reachable_free_regions_uniformly():
    view = room()
    walk = RandomWalk(np.random.default_rng(0))
    reachable = {tuple(p) for p in np.argwhere(np.isfinite(view.costs) & view.passable)} - {view.current}
    assert len(reachable) == 17
    draws = [walk.choose(view) for _ in range(3400)]
    assert set(draws) == reachable
    counts = np.array([draws.count(r) for r in sorted(reachable)])
    assert stats.chisquare(counts).pvalue > 1e-3
    status = np.full((2, 1, 1), OCCUPIED, dtype=np.uint8)
    status[0] = FREE
    lonely = make_view(status, status == 9, status == FREE, (0, 0, 0), np.zeros(3), 0.5)
    assert walk.choose(lonely) is None


def many_frontiers(current=(4, 4, 1)):
    rng = np.random.default_rng(7)
    status = np.full((9, 9, 3), FREE, dtype=np.uint8)
    frontier = rng.random(status.shape) < 0.3
    return make_view(status, frontier, status == FREE, current, np.zeros(3), 0.5)


def goals(strategy, currents):
    return [strategy.choose(many_frontiers(c)) for c in currents]


CURRENTS = [(4, 4, 1), (1, 1, 0), (7, 2, 2), (3, 6, 1), (8, 8, 0), (0, 5, 2)] * 2


def test_frontier_random_noise_depends_only_on_the_seed():
    def run(seed):
        return goals(FrontierRandom(np.random.default_rng(seed), sigma=1.0), CURRENTS)
    assert run(3) == run(3)
    assert any(run(3) != run(s) for s in (4, 5, 6))


def test_frontier_random_with_sigma_zero_is_frontier():
    noisy = FrontierRandom(np.random.default_rng(1), sigma=0.0)
    assert goals(noisy, CURRENTS) == goals(Frontier(), CURRENTS)


def test_frontier_random_gaussian_noise_changes_the_choice_sometimes():
    plain = goals(Frontier(skip_visited=False), CURRENTS)
    noisy = goals(FrontierRandom(np.random.default_rng(2), sigma=1.0, skip_visited=False), CURRENTS)
    assert plain != noisy
    view = many_frontiers()
    for g in noisy[:1]:
        assert view.frontier[g] and view.costs[g] >= 1.5  # still a frontier in the band


def test_seed_code_mode_takes_random_steps_at_rate_p_random():
    view = room()
    s = FrontierRandom(np.random.default_rng(11), mode='seed_code', p_random=0.3, skip_visited=False)
    n = 3000
    frontier_goal = Frontier(skip_visited=False).choose(view)
    chosen = [s.choose(view) for _ in range(n)]
    assert s.random_steps / n == pytest.approx(0.3, abs=0.03)
    off = sum(g != frontier_goal for g in chosen)
    assert off <= s.random_steps  # every other goal is the frontier goal


def test_predefined_skips_blocked_waypoints_and_loops(caplog):
    caplog.set_level(logging.INFO, logger='uav_explorer.planning.strategies.predefined')
    status = np.full((8, 1, 1), FREE, dtype=np.uint8)
    status[5] = OCCUPIED
    waypoints = [(2.2, 0.2, 0.2), (5.5, 0.5, 0.5), (20.0, 0.5, 0.5), (6.4, 0.1, 0.3)]
    p = Predefined(waypoints)

    def at(i):
        return make_view(status, status == 9, status == FREE, (i, 0, 0), np.zeros(3), 1.0)

    assert p.choose(at(0)) == (2, 0, 0)
    assert p.choose(at(1)) == (2, 0, 0)  # not there yet: same waypoint
    # Region 6 lies behind the obstacle at 5 and is unreachable from 2: everything else is skipped.
    assert p.choose(at(2)) is None
    assert p.choose(at(7)) == (6, 0, 0)
    reasons = ' '.join(r.getMessage() for r in caplog.records if 'skipping waypoint' in r.getMessage())
    assert 'not passable' in reasons and 'outside the grid' in reasons and 'not reachable' in reasons
    assert p.choose(at(6)) is None and p.laps >= 1  # 2 is behind the obstacle from 6


def test_predefined_loops_over_reachable_waypoints():
    status = np.full((6, 1, 1), FREE, dtype=np.uint8)
    p = Predefined([(1.5, 0.5, 0.5), (4.5, 0.5, 0.5)])

    def at(i):
        return make_view(status, status == 9, status == FREE, (i, 0, 0), np.zeros(3), 1.0)
    seq = []
    here = 0
    for _ in range(5):
        goal = p.choose(at(here))
        seq.append(goal[0])
        here = goal[0]
    assert seq == [1, 4, 1, 4, 1] and p.laps == 2


def test_the_registry_builds_each_from_its_block_and_lists_names_on_error(single):
    rng = np.random.default_rng(0)
    assert strategies.names()[:4] == ('predefined', 'random_walk', 'frontier', 'frontier_random')
    for name in strategies.names():
        assert hasattr(from_config(name, rng, single), 'choose')
    assert from_config('frontier_random', rng, mode='seed_code', p_random=0.5).p_random == 0.5
    assert len(from_config('predefined', rng, single, pattern='seed_code').waypoints) == 28
    with pytest.raises(strategies.StrategyError) as err:
        strategies.get('frontier_random_walk')
    for name in strategies.names():
        assert name in str(err.value)
    with pytest.raises(params.ParamError, match='~frontier: no parameter sigma'):
        from_config('frontier', rng, sigma=1.0)
    with pytest.raises(params.ParamError, match="~frontier_random/mode: must be one of 'gaussian', 'seed_code'"):
        from_config('frontier_random', rng, mode='uniform')


def footprint_distance(points, box):
    lo, hi = box
    gap = np.maximum(np.maximum(lo[:2] - points[:, :2], points[:, :2] - hi[:2]), 0)
    return np.hypot(gap[:, 0], gap[:, 1])


def targets(world):
    return [s.aabb() for s in world.surfaces() if s.target]


def test_circle_single_duck_keeps_clear_of_walls_and_duck(single):
    w = waypoints.circle_waypoints(single.bounds_min, single.bounds_max, targets(single))
    assert w.shape == (32, 3) and set(w[:, 2]) == {1.0, 2.0}
    r = np.hypot(w[:, 0] - 5, w[:, 1] - 5)
    np.testing.assert_allclose(r, r[0])
    assert 1.75 < r[0] < 4.0
    assert np.all(w[:, :2] >= 1.0) and np.all(w[:, :2] <= 9.0)
    assert footprint_distance(w, targets(single)[0]).min() >= 0.75


def test_circle_three_ducks_flies_the_low_ring_only_where_clear():
    multiple = load_world('multiple_targets')
    w = waypoints.circle_waypoints(multiple.bounds_min, multiple.bounds_max, targets(multiple))
    low, high = w[w[:, 2] == 1.0], w[w[:, 2] == 2.0]
    assert len(high) == 16 and 0 < len(low) < 16
    for box in targets(multiple):
        assert footprint_distance(low, box).min() >= 0.75
    assert np.all(w[:, :2] >= 1.0 - 1e-9) and np.all(w[:, :2] <= 9.0 + 1e-9)
    np.testing.assert_allclose(np.hypot(w[:, 0] - 6, w[:, 1] - 6), 3.0)
    with pytest.raises(ValueError, match='wall_clearance'):
        waypoints.circle_waypoints(multiple.bounds_min, multiple.bounds_max, centre_xy=(0.5, 5))


def test_seed_code_waypoints_are_a_square_low_and_an_inner_pattern_high():
    w = waypoints.seed_code_waypoints()
    assert w.shape == (28, 3)
    assert np.all(w[:14, 2] == 1.0) and np.all(w[14:, 2] == 2.0)
    low = w[:14, :2]
    assert np.all((np.isclose(low, 1.5) | np.isclose(low, 8.5)).any(axis=1))  # on the square
    assert np.all((w[14:, :2] >= 3) & (w[14:, :2] <= 7))  # inside it
