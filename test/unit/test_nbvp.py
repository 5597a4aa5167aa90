"""The receding-horizon NBV planner (nbvp) on hand-made Region and Cell maps: the best branch's first
edge, edges in free space only, the seed, the kept branch, no goal, its parameters and its worlds."""
import math

import numpy as np
import pytest

from uav_explorer.components.nbv_planner import from_config
from uav_explorer.core import lidar, params
from uav_explorer.core.status import FREE, UNKNOWN
from uav_explorer.core.world import load_world, world_names
from uav_explorer.planning import strategies
from uav_explorer.planning.strategies.nbvp import NBVP, segment_clear
from uav_explorer.planning.view import CellMap, Goal, make_view

CELL, REGION = 0.1, 0.5
SHAPE_R = (12, 12, 4)  # Regions: a 6 x 6 x 2 m room


def sensor():
    """The Hokuyo as mounted on the quadrotor (upside down, 0.097 m below the body)."""
    mount = np.eye(4)
    mount[:3, :3] = np.diag([1.0, -1.0, -1.0])  # roll pi
    mount[2, 3] = -0.097
    return lidar.Sensor(-2.3562, 2.3562, 1081, 0.2, 30.0, mount)


def room(fill=FREE):
    """A Cell map of the room, all `fill`."""
    return np.full(tuple(n * 5 for n in SHAPE_R), fill, dtype=np.uint8)


def view(cells, current, passable=None, yaw=0.0):
    passable = np.ones(SHAPE_R, bool) if passable is None else passable
    return make_view(np.full(SHAPE_R, FREE, np.uint8), np.zeros(SHAPE_R, bool), passable, current, np.zeros(3),
                     REGION, bounds=(np.zeros(3), np.array([6.0, 6.0, 2.0])), sensor=sensor(),
                     cells=CellMap(cells, np.zeros(3), CELL), pose=(None, yaw))


def planner(seed=0, **kw):
    args = dict(initial_iterations=15, cutoff_iterations=200, max_samples=4000, extension_range=1.0, horizon=6.0,
                lam=0.25, gain_range=8.0, rays=180, surface_weight=1.0, min_gain=5.0, fallback='frontier')
    args.update(kw)
    return NBVP(np.random.default_rng(seed), **args)


def corridor():
    """A corridor one Region wide along x at y 3-3.5 m, z 0.5-1 m; Unknown Cells from x = 5 m on."""
    passable = np.zeros(SHAPE_R, bool)
    passable[:, 6, 1] = True
    cells = room()
    cells[50:, :, :] = UNKNOWN
    return cells, passable


def regions_touched(a, b, step=0.002):
    """The Regions a fine walk along a -> b [m] passes, and those whose face, edge or corner it grazes."""
    n = max(int(np.linalg.norm(b - a) / step), 1)
    points = a + (b - a) * np.linspace(0.0, 1.0, n + 1)[:, None]
    out = set()
    for shift in np.array([(dx, dy, dz) for dx in (-1e-6, 1e-6) for dy in (-1e-6, 1e-6) for dz in (-1e-6, 1e-6)]):
        out |= {tuple(r) for r in np.floor((points + shift) / REGION).astype(int).tolist()}
    return out


def test_it_is_registered():
    assert 'nbvp' in strategies.names() and strategies.get('nbvp') is NBVP and NBVP.needs_cells


def test_the_first_edge_of_the_best_branch_is_flown_not_the_best_node():
    """Along a corridor whose Unknown end only the far nodes see (gain_range 1 m), the best branch
    runs to the far end; the goal is its first node, 1 m from the quadrotor, which itself sees nothing."""
    cells, passable = corridor()
    p = planner(gain_range=1.0, lam=0.1, initial_iterations=30, cutoff_iterations=30, min_gain=1.0)
    goal = p.choose(view(cells, (0, 6, 1), passable))
    tree = p.last
    assert isinstance(goal, Goal) and tree.first > 0 and tree.parent[tree.first] == 0
    assert (goal.x, goal.y, goal.z) == tuple(tree.pos[tree.first]) and goal.yaw == tree.yaw[tree.first]
    assert np.linalg.norm(tree.pos[tree.first] - tree.pos[0]) <= 1.0 + 1e-9
    assert tree.gain[tree.first] == 0.0            # the first node sees nothing new ...
    best_node = int(np.argmax(tree.gain))
    assert tree.gain[best_node] > 10 and tree.pos[best_node][0] >= 4.0  # ... the best single node is far
    assert best_node in tree.branch(tree.best)     # and on the best branch, which the goal begins
    assert (goal.x, goal.y, goal.z) != tuple(tree.pos[best_node])
    # the branch value: the discounted gains summed along it
    branch = tree.branch(tree.best)
    assert tree.value[tree.best] == pytest.approx(sum(tree.gain[n] * math.exp(-0.1 * tree.cost[n]) for n in branch))


def test_edges_never_cross_an_unpassable_region():
    """A wall of unpassable Regions at x 3-3.5 m, open only at y > 5 m: every edge of a full tree
    touches passable Regions alone, and the tree gets round the wall through the gap."""
    passable = np.ones(SHAPE_R, bool)
    passable[6, :10, :] = False
    passable[2:4, 2:4, 1:3] = False  # and a pillar
    p = planner(min_gain=1e12, cutoff_iterations=200, max_samples=20000)
    assert p.choose(view(room(UNKNOWN), (5, 8, 1), passable)) is None  # nothing is worth 1e12 Cells
    tree = p.last
    assert tree.n == 201
    for n in range(1, tree.n):
        touched = regions_touched(tree.pos[tree.parent[n]], tree.pos[n])
        assert all(passable[r] for r in touched), (n, tree.pos[tree.parent[n]], tree.pos[n])
        assert tree.cost[n] == pytest.approx(tree.cost[tree.parent[n]]
                                             + np.linalg.norm(tree.pos[n] - tree.pos[tree.parent[n]]))
    assert (tree.pos[:, 0] > 3.5).any()  # beyond the wall
    # a diagonal past a blocked corner is refused (as A* refuses it); along a blocked side it is not
    free = np.ones((3, 3, 1), bool)
    free[1, 0, 0] = False
    c = np.array([0.5, 0.5, 0.5])
    assert not segment_clear(free, c, np.array([1.5, 1.5, 0.5]))
    assert segment_clear(free, c, np.array([0.5, 2.5, 0.5]))
    free[1, 0, 0] = True
    assert segment_clear(free, c, np.array([1.5, 1.5, 0.5]))


def test_the_same_seed_gives_the_same_goals():
    cells = room()
    cells[35:, 20:, :] = UNKNOWN
    starts = ((2, 6, 1), (3, 3, 1), (6, 2, 2))

    def run(seed):
        p = planner(seed)
        goals = [p.choose(view(cells, c)) for c in starts]
        return goals, p.last.pos.copy()

    (a, tree_a), (b, tree_b) = run(3), run(3)
    assert a == b and all(g is not None for g in a) and np.array_equal(tree_a, tree_b)
    _, tree_c = run(4)
    assert tree_c.shape != tree_a.shape or not np.array_equal(tree_a, tree_c)


def test_the_rest_of_the_best_branch_seeds_the_next_tree():
    """After a decision the best branch but its first node is kept; once the quadrotor stands at that
    first node, the next tree starts with exactly those nodes (gains recomputed on the new map); a kept
    node whose Region is no longer passable is dropped."""
    cells, passable = corridor()
    p = planner(gain_range=1.0, lam=0.1, initial_iterations=30, cutoff_iterations=30, min_gain=1.0)
    goal = p.choose(view(cells, (0, 6, 1), passable))
    first = p.last
    kept = [tuple(first.pos[n]) + (first.yaw[n],) for n in first.branch(first.best)[1:]]
    assert len(kept) >= 3 and p.memory == kept
    here = tuple(int(v) for v in np.floor(np.array([goal.x, goal.y, goal.z]) / REGION))
    cells = cells.copy()
    cells[50:55] = FREE  # the map moved on: the kept nodes' gains are worked out again
    p.choose(view(cells, here, passable))
    second = p.last
    assert second.seeded == len(kept)
    assert [tuple(second.pos[n]) + (second.yaw[n],) for n in range(1, 1 + len(kept))] == kept
    for n in range(1, 1 + len(kept)):
        assert second.gain[n] == p.gain(second.pos[n], second.yaw[n])
    assert sum(second.gain[1:1 + len(kept)]) != sum(first.gain[first.branch(first.best)[1:]])
    # block the Region of the third kept node: it is not planted again, the ones before it are
    p2 = planner(gain_range=1.0, lam=0.1, initial_iterations=30, cutoff_iterations=30, min_gain=1.0)
    p2.choose(view(cells, (0, 6, 1), passable))
    kept = list(p2.memory)
    here = tuple(int(v) for v in np.floor(p2.last.pos[p2.last.first] / REGION))
    blocked = passable.copy()
    blocked[tuple(int(v) for v in np.floor(np.array(kept[2][:3]) / REGION))] = False
    p2.choose(view(cells, here, blocked))
    third = p2.last
    assert [tuple(third.pos[n]) for n in (1, 2)] == [k[:3] for k in kept[:2]]
    assert not any(np.allclose(third.pos[n], kept[2][:3]) for n in range(third.n))


def test_no_goal_when_nothing_is_worth_seeing():
    p = planner()
    assert p.choose(view(room(), (2, 6, 1))) is None and p.memory == []
    assert p.last.n == 201  # it grew to the cutoff looking
    few = room()
    few[40, 30, 7] = UNKNOWN  # one Unknown Cell: not worth min_gain
    assert planner().choose(view(few, (2, 6, 1))) is None
    v = view(room(UNKNOWN), (2, 6, 1))
    v.cells = None
    assert planner().choose(v) is None  # before the Cell map
    assert planner().choose(view(room(UNKNOWN), (2, 6, 1))) is not None


def test_the_gain_counts_only_the_rays_in_the_fan_turned_by_the_yaw():
    """Unknown only east of x = 5 m: facing east the node sees it, facing west (east in the blind
    sector) it sees nothing."""
    cells = room()
    cells[50:, :, :] = UNKNOWN
    p = planner()
    p.choose(view(cells, (2, 6, 1)))
    at = np.array([1.25, 3.25, 0.75])
    assert p.gain(at, 0.0) > 100 and p.gain(at, math.pi) == 0.0


def test_bad_parameters_are_refused_naming_the_key(single):
    rng = np.random.default_rng(0)
    with pytest.raises(params.ParamError, match='~nbvp/lam: must be >= 0'):
        from_config('nbvp', rng, single, lam=-1.0)
    with pytest.raises(params.ParamError, match='~nbvp/extension_range: must be > 0'):
        from_config('nbvp', rng, single, extension_range=0.0)
    with pytest.raises(params.ParamError, match='~nbvp/initial_iterations: must be >= 1'):
        from_config('nbvp', rng, single, initial_iterations=0)
    with pytest.raises(ValueError, match=r'~nbvp/cutoff_iterations: must be >= initial_iterations \(15\)'):
        from_config('nbvp', rng, single, cutoff_iterations=10)
    with pytest.raises(ValueError, match=r'~nbvp/max_samples: must be >= cutoff_iterations \(200\)'):
        from_config('nbvp', rng, single, max_samples=100)
    with pytest.raises(params.ParamError, match='~nbvp: no parameter lamda'):
        from_config('nbvp', rng, single, lamda=0.5)


@pytest.mark.parametrize('world', world_names())
def test_it_builds_from_config_in_every_shipped_world(world):
    p = from_config('nbvp', np.random.default_rng(0), load_world(world))
    assert isinstance(p, NBVP) and p.fallback_name == 'frontier'
    assert p.cutoff >= p.initial >= 1 and p.max_samples >= p.cutoff
