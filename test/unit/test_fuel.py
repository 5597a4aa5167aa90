"""FUEL's frontier structure, viewpoints and tour on hand-made Cell maps where the answer is known."""
import itertools
import logging
import math

import numpy as np
import pytest

from uav_explorer.components.nbv_planner import from_config
from uav_explorer.core import lidar, params
from uav_explorer.core.status import FREE, OCCUPIED, UNKNOWN
from uav_explorer.core.world import load_world, world_names
from uav_explorer.planning.strategies import fuel
from uav_explorer.planning.strategies.fuel_frontiers import FrontierClusters, frontier_layers, split
from uav_explorer.planning.view import CellMap, Goal, make_view

CELL, REGION = 0.1, 0.5
SHAPE_R = (12, 12, 4)  # Regions: a 6 x 6 x 2 m room
LAYER = 6              # the scan layer of Region layer 1 (body at 0.75 m, laser 0.097 m under it)


def sensor():
    """The Hokuyo as mounted on the quadrotor (upside down, 0.097 m below the body)."""
    mount = np.eye(4)
    mount[:3, :3] = np.diag([1.0, -1.0, -1.0])
    mount[2, 3] = -0.097
    return lidar.Sensor(-2.3562, 2.3562, 1081, 0.2, 30.0, mount)


def room():
    return np.full(tuple(n * 5 for n in SHAPE_R), FREE, dtype=np.uint8)


def view(cells, current=(6, 6, 1), yaw=0.0, passable=None):
    status = np.full(SHAPE_R, FREE, dtype=np.uint8)
    passable = np.ones(SHAPE_R, bool) if passable is None else passable
    pos = (np.array(current) + 0.5) * REGION
    return make_view(status, np.zeros(SHAPE_R, bool), passable, current, np.zeros(3), REGION,
                     bounds=(np.zeros(3), np.array([6.0, 6.0, 2.0])), sensor=sensor(),
                     cells=CellMap(cells, np.zeros(3), CELL), pose=(pos, yaw))


def planner(seed=0, **kw):
    """Built as the node builds it: the fuel block of config/nbv_planner.yaml, with kw on top."""
    return from_config('fuel', np.random.default_rng(seed), None, **kw)


def patch(cells, x, y, z=(LAYER, LAYER + 1)):
    """Unknown Cells in the box x = (i0, i1), y = (j0, j1), z = (k0, k1) (Cell indices, half-open)."""
    cells[x[0]:x[1], y[0]:y[1], z[0]:z[1]] = UNKNOWN
    return cells


def three_patches():
    """Three unknown patches in the scan layer at 0.65 m round a quadrotor at (3.25, 3.25)."""
    cells = room()
    patch(cells, (8, 13), (45, 52))    # north-west, about (1.0, 4.8)
    patch(cells, (46, 52), (44, 50))   # north-east, about (4.9, 4.7)
    patch(cells, (44, 50), (8, 14))    # south-east, about (4.7, 1.1)
    return cells


# -- the frontier structure ----------------------------------------------------------------------------

def strip(length, start=10, gap=None):
    """(100, 40, 1) Free Cells with an Unknown strip on row j = 20 from i = start, `length` Cells long."""
    states = np.full((100, 40, 1), FREE, np.uint8)
    states[start:start + length, 20, 0] = UNKNOWN
    return states


def update(fc, states):
    fc.update(states, np.zeros(3), CELL, [0])
    return fc


def test_frontier_cells_are_free_cells_with_an_unknown_face_neighbour_in_their_layer():
    states = np.full((5, 5, 3), FREE, np.uint8)
    states[2, 2, :] = UNKNOWN
    states[2, 2, 1] = FREE
    states[0, 0, 1] = OCCUPIED
    f = frontier_layers(states)
    assert sorted(map(tuple, np.argwhere(f[:, :, 0]))) == [(1, 2), (2, 1), (2, 3), (3, 2)]
    # Unknown only above and below: a level scan at that height cannot resolve it, so no frontier
    assert not f[:, :, 1].any()


def test_a_cluster_that_grows_past_the_size_limit_splits():
    fc = update(FrontierClusters(2.0), strip(30))  # 3 m long: within 2 m of its mean
    assert len(fc.clusters) == 1
    (old,) = fc.clusters
    update(fc, strip(50))                          # 5 m: split across its principal axis
    assert fc.removed == [old] and old not in fc.clusters
    assert len(fc.clusters) == 2
    halves = sorted(fc.clusters.values(), key=lambda c: c.mean[0])
    for c in halves:
        assert np.max(np.linalg.norm(c.xy - c.mean, axis=1)) <= 2.0
    assert halves[0].xy[:, 0].max() < halves[1].xy[:, 0].min()  # cut across x, the principal axis
    assert sum(len(c) for c in halves) == 2 * 50 + 2  # both sides of the strip and its two ends


def test_two_clusters_joined_by_new_frontier_cells_merge_and_one_whose_cells_became_known_disappears():
    states = np.full((60, 40, 1), FREE, np.uint8)
    states[10:20, 20, 0] = UNKNOWN  # A
    states[24:34, 20, 0] = UNKNOWN  # B, 4 Cells further on: their frontiers do not touch
    fc = update(FrontierClusters(2.0), states)
    assert len(fc.clusters) == 2
    a, b = sorted(fc.clusters, key=lambda i: fc.clusters[i].mean[0])
    # two Unknown Cells between them: new frontier Cells join A's end to B's, no old Cell changed
    joined = states.copy()
    joined[21:23, 21, 0] = UNKNOWN
    update(fc, joined)
    assert sorted(fc.removed) == sorted([a, b])
    assert len(fc.clusters) == 1
    (merged,) = fc.clusters.values()
    assert merged.box[0] == 9 and merged.box[1] == 35
    # everything A and B were made of becomes known: the cluster disappears, no other is made
    update(fc, np.full_like(states, FREE))
    assert fc.removed == [merged.id] and fc.added == [] and fc.clusters == {}


def test_an_untouched_cluster_keeps_its_id_and_a_change_elsewhere_regrows_nothing_of_it():
    states = np.full((60, 40, 1), FREE, np.uint8)
    states[5:10, 5, 0] = UNKNOWN
    states[40:45, 30, 0] = UNKNOWN
    fc = update(FrontierClusters(2.0), states)
    far = next(c for c in fc.clusters.values() if c.mean[0] > 3)
    states = states.copy()
    states[5:10, 5, 0] = FREE  # the near one becomes known
    update(fc, states)
    assert list(fc.clusters.values()) == [far] and fc.added == []
    assert update(fc, states.copy()).added == [] and fc.removed == []  # nothing changed: nothing done


def test_split_cuts_along_the_principal_axis():
    xy = np.array([[x, 0.1 * x] for x in np.linspace(0, 10, 101)])  # 10 m: halves of 5, quarters of 2.5
    parts = split(xy, 2.0)
    assert len(parts) == 4 and sorted(np.concatenate(parts).tolist()) == list(range(101))
    for p in parts:
        assert np.max(np.linalg.norm(xy[p] - xy[p].mean(axis=0), axis=1)) <= 2.0


# -- viewpoints, tour, refinement ----------------------------------------------------------------------

def test_the_yaw_faces_the_cluster_and_the_goal_is_a_passable_region_centre_at_its_layer():
    cells = patch(room(), (40, 46), (26, 34))  # x 4.0-4.6, y 2.6-3.4
    p = planner()
    goal = p.choose(view(cells, current=(2, 6, 1)))
    assert isinstance(goal, Goal)
    (cl,) = [c for c in p.frontiers.clusters.values()]
    assert goal.z == 0.75  # the Region layer whose scan plane holds the cluster
    assert ((np.array([goal.x, goal.y]) / REGION) % 1 == 0.5).all()
    toward = math.atan2(cl.mean[1] - goal.y, cl.mean[0] - goal.x)
    assert abs((goal.yaw - toward + math.pi) % (2 * math.pi) - math.pi) < 0.1
    d = math.hypot(cl.mean[0] - goal.x, cl.mean[1] - goal.y)
    assert 1.5 - REGION <= d <= 2.5 + REGION  # on FUEL's circles, snapped to a Region
    assert p.last['tour'] == [cl.id] and p.last['matrix'] is None  # one cluster: no TSP to solve


def test_the_tour_visits_every_cluster_once_and_starts_with_the_goal():
    p = planner()
    goal = p.choose(view(three_patches()))
    with_views = [c.id for c in p.frontiers.clusters.values() if len(c) >= p.cluster_min and c.views is not None
                  and np.isfinite(c.views['coverage']).any() and (c.views['coverage'] >= p.min_coverage).any()]
    tour = p.last['tour']
    assert len(with_views) == 3
    assert sorted(tour) == sorted(with_views) and len(set(tour)) == len(tour)
    assert p.last['matrix'].shape == (4, 4) and (p.last['matrix'][:, 0] == 0).all()  # open: no way back
    assert p.last['refined'][0][0] == tour[0]
    cl = p.frontiers.clusters[tour[0]]
    assert (goal.x, goal.y, goal.z) == tuple(cl.views['centres'][p.last['refined'][0][1]])


def test_an_untouched_cluster_keeps_its_identity_and_viewpoints():
    cells = three_patches()
    p = planner()
    p.choose(view(cells))
    before = {cid: (c, c.views) for cid, c in p.frontiers.clusters.items()}
    coverage = {cid: v['coverage'].copy() for cid, (_, v) in before.items()}
    cells = cells.copy()
    cells[8:13, 45:52, LAYER] = FREE  # the north-west patch becomes known
    p.choose(view(cells))
    gone = set(before) - set(p.frontiers.clusters)
    assert len(gone) == 1 and p.frontiers.added == []
    for cid, c in p.frontiers.clusters.items():
        assert before[cid][0] is c and c.views is before[cid][1]
        np.testing.assert_array_equal(c.views['coverage'], coverage[cid])


def test_a_viewpoint_stood_in_facing_its_way_is_spent():
    cells = patch(room(), (40, 46), (26, 34))
    p = planner()
    g1 = p.choose(view(cells, current=(2, 6, 1)))
    at = tuple(int(v) for v in np.floor(np.array([g1.x, g1.y, g1.z]) / REGION))
    g2 = p.choose(view(cells, current=at, yaw=g1.yaw))  # arrived, scan done, the cluster unchanged
    assert g2 is not None and (g2.x, g2.y) != (g1.x, g1.y)


def test_a_failing_solver_falls_back_to_the_nearest_viewpoint_and_says_so_once(monkeypatch, caplog):
    cells = three_patches()
    normal = planner()
    normal.choose(view(cells))
    assert normal.last['why'] == ''

    def boom(weights, runs):
        raise RuntimeError('no tour today')

    monkeypatch.setattr(fuel, 'solve_tour', boom)
    p = planner()
    with caplog.at_level(logging.WARNING, logger=fuel.__name__):
        goals = [p.choose(view(cells)) for _ in range(2)]
    warnings = [r for r in caplog.records if r.name == fuel.__name__]
    assert len(warnings) == 1 and 'no tour today' in warnings[0].getMessage()
    assert 'RuntimeError' in p.last['why']
    # the nearest: the representative viewpoint of lowest path cost
    v = view(cells)
    reps = []
    for c in p.frontiers.clusters.values():
        if c.views is None:
            continue
        ok = np.flatnonzero(np.nan_to_num(c.views['coverage'], nan=-1) >= p.min_coverage)
        best = ok[np.lexsort((c.views['flat'][ok], -c.views['coverage'][ok]))][0]
        reps.append((v.costs.flat[c.views['flat'][best]], tuple(c.views['centres'][best])))
    assert reps and all((g.x, g.y, g.z) == min(reps)[1] for g in goals)
    # a degenerate answer falls back the same way, and the warning is not said again
    monkeypatch.setattr(fuel, 'solve_tour', lambda weights, runs: [0, 0, 1])
    with caplog.at_level(logging.WARNING, logger=fuel.__name__):
        assert p.choose(view(cells)) == goals[0]
    assert len([r for r in caplog.records if r.name == fuel.__name__]) == 1
    assert 'not a tour' in p.last['why']


def test_the_same_seed_gives_the_same_goals():
    cells = three_patches()
    starts = ((6, 6, 1), (3, 3, 1), (8, 2, 1))
    a = [planner(seed=3).choose(view(cells, current=c)) for c in starts]
    b = [planner(seed=3).choose(view(cells, current=c)) for c in starts]
    assert a == b and all(g is not None for g in a)
    one = planner(seed=3)
    assert [one.choose(view(cells, current=c)) for c in starts] == [one.choose(view(cells, current=c)) for c in starts]


def test_the_solver_is_exact_on_small_asymmetric_problems_and_deterministic():
    rng = np.random.default_rng(7)
    for n in (3, 5, 7):
        w = rng.integers(1, 1000, (n, n))
        np.fill_diagonal(w, 0)
        w[:, 0] = 0  # FUEL's open tour from node 0
        tour = fuel.solve_tour(w, 1)
        assert sorted(tour) == list(range(n))
        start = tour.index(0)
        tour = tour[start:] + tour[:start]
        cost = sum(w[a, b] for a, b in zip(tour, tour[1:]))
        best = min(sum(w[a, b] for a, b in zip((0,) + p, p)) for p in itertools.permutations(range(1, n)))
        assert cost == best
        assert all(fuel.solve_tour(w, 1) == fuel.solve_tour(w, 1) for _ in range(3))


def test_no_frontier_no_goal_and_before_the_map_no_goal():
    p = planner()
    assert p.choose(view(room())) is None and p.last['why'] == 'no cluster has a viewpoint'
    v = view(patch(room(), (40, 46), (26, 34)))
    v.cells = None
    assert p.choose(v) is None
    # Unknown only between the scan layers: a level scan from a Region centre never sees it
    assert planner().choose(view(patch(room(), (40, 46), (26, 34), z=(8, 10)))) is None


def test_a_cluster_without_a_passable_reachable_viewpoint_gets_no_goal():
    cells = patch(room(), (40, 46), (26, 34))
    only = np.zeros(SHAPE_R, bool)
    only[2:4, 6, 1] = True  # 2-3 m west of the patch's circles: no candidate Region is passable
    assert planner().choose(view(cells, current=(2, 6, 1), passable=only)) is None


# -- parameters ----------------------------------------------------------------------------------------

def test_bad_parameters_are_refused_naming_the_key(single):
    rng = np.random.default_rng(0)
    with pytest.raises(params.ParamError, match='~fuel/v_max: must be > 0'):
        from_config('fuel', rng, single, v_max=0.0)
    with pytest.raises(params.ParamError, match='~fuel/max_decay: must be between 0 and 1'):
        from_config('fuel', rng, single, max_decay=1.5)
    with pytest.raises(params.ParamError, match='~fuel/max_tour: must be >= 2'):
        from_config('fuel', rng, single, max_tour=1)
    with pytest.raises(params.ParamError, match='~fuel/tsp_runs: expected an integer'):
        from_config('fuel', rng, single, tsp_runs=1.5)
    with pytest.raises(ValueError, match='~fuel/candidate_rmax: 1 m is under candidate_rmin'):
        from_config('fuel', rng, single, candidate_rmax=1.0)


@pytest.mark.parametrize('world', world_names())
def test_it_builds_from_config_in_every_shipped_world(world):
    p = from_config('fuel', np.random.default_rng(0), load_world(world))
    assert p.fallback_name == 'frontier' and p.needs_cells
