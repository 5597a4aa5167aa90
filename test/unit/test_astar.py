"""A* and Dijkstra on the Region grid (uav_explorer.planning.astar): optimality, validity, clear refusals."""
import math

import numpy as np
import pytest
from scipy.sparse.csgraph import dijkstra

from uav_explorer.planning import astar
def reference_costs(mask, start, res):
    """Dijkstra by scipy on a graph built here with plain loops (independent of region_graph)."""
    shape = mask.shape
    idx = {tuple(p): n for n, p in enumerate(np.argwhere(mask))}
    from scipy.sparse import lil_matrix
    g = lil_matrix((len(idx), len(idx)))
    for p, n in idx.items():
        for d in astar.OFFSETS:
            q = tuple(np.add(p, d))
            # a diagonal needs the Regions it passes beside (no corner cutting)
            corners = [tuple(np.add(p, e)) for e in _corner_offsets(d)]
            if q in idx and all(c in idx for c in corners):
                g[n, idx[q]] = math.sqrt(float(np.dot(d, d))) * res
    d = dijkstra(g.tocsr(), indices=idx[tuple(start)])
    out = np.full(shape, np.inf)
    for p, n in idx.items():
        out[p] = d[n]
    return out


def _corner_offsets(d):
    """Every offset between 0 and d on the unit cube (plain loops, independent of astar.BETWEEN)."""
    out = []
    for e in np.ndindex(2, 2, 2):
        e = np.array(e) * np.array(d)
        if e.any() and not np.array_equal(e, d) and all(e[a] == 0 or e[a] == d[a] for a in range(3)):
            out.append(e)
    return {tuple(x) for x in out}


def check_path(path, mask, start, goal):
    assert tuple(path[0]) == tuple(start) and tuple(path[-1]) == tuple(goal)
    steps = np.diff(np.array(path), axis=0)
    assert np.all(np.abs(steps) <= 1) and np.all(np.abs(steps).sum(axis=1) >= 1), '26-connected'
    assert all(mask[p] for p in path), 'a path never enters a non-passable Region'


def path_length(path, res):
    return float(np.linalg.norm(np.diff(np.array(path, dtype=float), axis=0), axis=1).sum()) * res


def random_case(rng):
    shape = tuple(int(v) for v in rng.integers(3, 9, size=3))
    mask = rng.random(shape) > rng.uniform(0.1, 0.6)
    if rng.random() < 0.25:
        mask[shape[0] // 2] = False  # a solid slab: some pairs are disconnected
    free = np.argwhere(mask)
    if len(free) < 2:
        return None
    a, b = free[rng.choice(len(free), 2, replace=False)]
    return mask, tuple(a), tuple(b), float(rng.choice([0.5, 1.0, 0.25]))


def test_astar_cost_equals_dijkstra_on_random_grids():
    rng = np.random.default_rng(42)
    found = unreachable = 0
    for _ in range(80):
        case = random_case(rng)
        if case is None:
            continue
        mask, s, g, res = case
        ref = reference_costs(mask, s, res)
        fast = astar.costs_from(mask, s, res)
        np.testing.assert_allclose(fast, ref, rtol=1e-9)
        result = astar.astar(mask, s, g, res)
        path, cost = result
        if np.isfinite(ref[g]):
            assert result.ok and result.reason == ''
            assert cost == pytest.approx(ref[g], rel=1e-9)
            assert path_length(path, res) == pytest.approx(cost, rel=1e-9)
            check_path(path, mask, s, g)
            found += 1
        else:
            assert path is None and math.isinf(cost) and 'not connected' in result.reason
            unreachable += 1
    assert found >= 30 and unreachable >= 3, (found, unreachable)


def test_step_cost_is_euclidean_not_search_depth():
    mask = np.ones((5, 5, 5), dtype=bool)
    path, cost = astar.astar(mask, (0, 0, 0), (4, 4, 4), res=0.5)
    assert len(path) == 5  # the straight diagonal
    assert cost == pytest.approx(4 * math.sqrt(3) * 0.5)
    path, cost = astar.astar(mask, (0, 0, 0), (4, 2, 0), res=1.0)
    assert cost == pytest.approx(2 * math.sqrt(2) + 2)


def test_path_goes_around_a_wall_and_never_through_it():
    mask = np.ones((9, 9, 3), dtype=bool)
    mask[4, 0:8, :] = False  # a wall with a gap at j = 8
    path, cost = astar.astar(mask, (1, 1, 1), (7, 1, 1), res=0.5)
    check_path(path, mask, (1, 1, 1), (7, 1, 1))
    assert any(p[1] == 8 for p in path)
    assert cost == pytest.approx(astar.costs_from(mask, (1, 1, 1), 0.5)[7, 1, 1])


def test_walled_off_goal_gives_a_clear_answer():
    mask = np.ones((7, 7, 7), dtype=bool)
    mask[2:5, 2:5, 2:5] = False
    mask[3, 3, 3] = True  # a free Region sealed inside a shell
    result = astar.astar(mask, (0, 0, 0), (3, 3, 3), res=0.5)
    assert result.path is None and not result.ok and math.isinf(result.cost)
    assert 'not connected' in result.reason
    assert math.isinf(astar.costs_from(mask, (0, 0, 0), 0.5)[3, 3, 3])


@pytest.mark.parametrize('start, goal, words', [
    ((-1, 0, 0), (2, 2, 2), 'start Region (-1, 0, 0) is outside'),
    ((0, 0, 0), (2, 2, 5), 'goal Region (2, 2, 5) is outside'),
    ((0, 0, 0), (1, 1, 1), 'goal Region (1, 1, 1) is not passable'),
    ((1, 1, 1), (0, 0, 0), 'start Region (1, 1, 1) is not passable'),
])
def test_refused_ends_give_a_clear_answer(start, goal, words):
    mask = np.ones((4, 4, 4), dtype=bool)
    mask[1, 1, 1] = False
    path, cost = result = astar.astar(mask, start, goal, res=0.5)
    assert path is None and math.isinf(cost) and words in result.reason
    assert 'PathResult' in repr(result)


def test_allow_lets_the_path_cross_unknown_regions():
    passable = np.zeros((6, 1, 1), dtype=bool)
    passable[[0, 5]] = True
    unknown = ~passable
    assert astar.astar(passable, (0, 0, 0), (5, 0, 0)).path is None
    path, cost = astar.astar(passable, (0, 0, 0), (5, 0, 0), res=0.5, allow=unknown)
    assert len(path) == 6 and cost == pytest.approx(2.5)
    assert astar.costs_from(passable, (0, 0, 0), 0.5, allow=unknown)[5, 0, 0] == pytest.approx(2.5)


def test_start_equals_goal_and_costs_from_refused_start():
    mask = np.ones((3, 3, 3), dtype=bool)
    assert astar.astar(mask, (1, 1, 1), (1, 1, 1)) == ([(1, 1, 1)], 0.0)
    mask[0, 0, 0] = False
    assert np.all(np.isinf(astar.costs_from(mask, (0, 0, 0))))
    assert np.all(np.isinf(astar.costs_from(mask, (9, 0, 0))))


def test_path_to_points_gives_region_centres():
    pts = astar.path_to_points([(0, 0, 0), (1, 2, 3)], origin=np.array([-1.0, 0.0, 0.0]), res=0.5)
    np.testing.assert_allclose(pts, [[-0.75, 0.25, 0.25], [-0.25, 1.25, 1.75]])
    assert astar.path_to_points([], (0, 0, 0), 0.5).shape == (0, 3)
    assert astar.point_to_region((1.26, 0.1, -0.1), np.zeros(3), 0.5) == (2, 0, -1)


def test_nearest_passable_snaps_a_start():
    mask = np.zeros((5, 5, 5), dtype=bool)
    mask[3, 3, 2] = True
    assert astar.nearest_passable(mask, (3, 3, 2)) == (3, 3, 2)
    assert astar.nearest_passable(mask, (2, 3, 2)) == (3, 3, 2)
    assert astar.nearest_passable(mask, (0, 0, 0), max_radius=1) is None


def test_a_diagonal_never_cuts_the_corner_of_a_blocked_region():
    mask = np.ones((3, 3, 1), dtype=bool)
    mask[1, 0, 0] = False                      # the corner both diagonals (0,0)-(1,1) and (1,1)-(2,0) pass
    result = astar.astar(mask, (0, 0, 0), (2, 0, 0), 1.0)
    assert result.ok
    for a, b in zip(result.path, result.path[1:]):
        d = np.subtract(b, a)
        if np.abs(d).sum() > 1:
            for e in _corner_offsets(d):
                assert mask[tuple(np.add(a, e))], 'the step %s -> %s passes a blocked Region' % (a, b)
    costs = astar.costs_from(mask, (0, 0, 0), 1.0)
    assert costs[1, 1, 0] == pytest.approx(2.0)   # around the corner, not the sqrt(2) diagonal
    assert result.cost == pytest.approx(4.0)      # (0,0)-(0,1)-(1,1)-(2,1)-(2,0)
