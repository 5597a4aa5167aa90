"""The two-level occupancy grid (uav_explorer.mapping.grid): Cell updates, Region rules, coverage, inflation."""
import math

import numpy as np
from scipy import ndimage
import pytest

from uav_explorer.mapping import frontier
from uav_explorer.mapping.grid import FREE, FRONTIER, INFLATED, OCCUPIED, UNKNOWN, OccupancyGrid

EMPTY = np.zeros((0, 3))


def small(**kw):
    """A 2 x 1 x 1 m map: 4 x 2 x 2 Regions of 0.5 m, 20 x 10 x 10 Cells of 0.1 m."""
    return OccupancyGrid([0, 0, 0], [2, 1, 1], **kw)


def cell(grid, p):
    return tuple(grid.cells.index([p])[0])


def test_shapes_and_bad_resolutions():
    g = OccupancyGrid([0, 0, 0], [10, 10, 5])
    assert g.regions.shape == (20, 20, 10) and g.cells.shape == (100, 100, 50) and g.ratio == 5
    # hi is rounded up to whole Regions, Cells cover the same extent.
    g = OccupancyGrid([0, 0, 0], [1.2, 1, 1])
    assert g.regions.shape == (3, 2, 2) and g.cells.shape == (15, 10, 10)
    np.testing.assert_allclose(g.cells.hi, g.regions.hi)
    with pytest.raises(ValueError):
        OccupancyGrid([0, 0, 0], [1, 1, 1], cell_res=0.15, region_res=0.5)
    with pytest.raises(ValueError):
        OccupancyGrid([0, 0, 0], [1, 1, 1], update='bayes')


def test_logodds_hand_values():
    g = small()
    o, p = [0.05, 0.55, 0.55], [1.55, 0.55, 0.55]
    assert g.integrate(o, [p], EMPTY) == 1
    prob = g.cell_probability()
    assert prob[cell(g, p)] == pytest.approx(0.7, abs=1e-6)         # one hit
    assert prob[cell(g, [0.85, 0.55, 0.55])] == pytest.approx(0.4, abs=1e-6)   # one pass-through
    assert prob[cell(g, o)] == pytest.approx(0.4, abs=1e-6)         # the origin's own cell is traversed
    assert prob[0, 0, 0] == 0.5 and g.cell_state()[0, 0, 0] == UNKNOWN
    state = g.cell_state()
    assert state[cell(g, p)] == OCCUPIED and state[cell(g, [0.85, 0.55, 0.55])] == FREE
    # A hit then a miss: logit(0.7) + logit(0.4) -> 0.28 / 0.46, still occupied.
    g.integrate(o, [[1.95, 0.55, 0.55]], EMPTY)
    assert g.cell_probability()[cell(g, p)] == pytest.approx(0.28 / 0.46, abs=1e-6)
    assert g.cell_state()[cell(g, p)] == OCCUPIED
    # Clamping: probabilities stop at 0.97 and 0.12.
    for _ in range(12):
        g.integrate(o, [p], EMPTY)
    assert g.cell_probability()[cell(g, p)] == pytest.approx(0.97, abs=1e-6)
    assert g.cell_probability()[cell(g, [0.85, 0.55, 0.55])] == pytest.approx(0.12, abs=1e-6)
    # One hit after clamping at 0.12 is 0.12 * 0.7 / (0.12 * 0.7 + 0.88 * 0.3) -> 0.241: free.
    q = [0.85, 0.55, 0.55]
    g.integrate(o, [q], EMPTY)
    assert g.cell_probability()[cell(g, q)] == pytest.approx(0.084 / (0.084 + 0.264), abs=1e-6)
    assert g.cell_state()[cell(g, q)] == FREE
    assert g.scans == 15


def test_counts_rule():
    g = small(update='counts', count_hits=2, count_misses=1)
    o, p = [0.05, 0.55, 0.55], [1.55, 0.55, 0.55]
    g.integrate(o, [p], EMPTY)
    assert g.cell_state()[cell(g, p)] == UNKNOWN          # 1 hit < count_hits
    g.integrate(o, [p], EMPTY)
    assert g.cell_state()[cell(g, p)] == OCCUPIED         # 2 hits
    g.integrate(o, [[1.95, 0.55, 0.55]], EMPTY)
    g.integrate(o, [[1.95, 0.55, 0.55]], EMPTY)
    assert g.cell_state()[cell(g, p)] == OCCUPIED         # 2 hits, 2 misses: a tie stays occupied
    g.integrate(o, [[1.95, 0.55, 0.55]], EMPTY)
    assert g.cell_state()[cell(g, p)] == FREE             # 2 hits, 3 misses
    g2 = small(update='counts', count_misses=2)
    g2.integrate(o, [p], EMPTY)
    assert g2.cell_state()[cell(g2, [0.85, 0.55, 0.55])] == UNKNOWN   # 1 miss < count_misses
    g2.integrate(o, [p], EMPTY)
    assert g2.cell_state()[cell(g2, [0.85, 0.55, 0.55])] == FREE


def test_region_status_from_hand_made_cells():
    g = small()  # 125 Cells per Region: FREE needs ceil(0.25 * 125) = 32 free Cells
    s = np.zeros(g.cells.shape, np.uint8)

    def some_free(n):
        block = np.zeros(125, np.uint8)
        block[:n] = FREE
        return block.reshape(5, 5, 5)
    s[0:5, 0:5, 0:5] = some_free(32)                    # Region (0,0,0): 32 free -> FREE
    s[5:10, 0:5, 0:5] = some_free(31)                   # Region (1,0,0): 31 free -> UNKNOWN
    s[10:15, 0:5, 0:5] = FREE                           # Region (2,0,0): all free, 1 occupied -> FREE
    s[10, 0, 0] = OCCUPIED
    s[15:20, 0:5, 0:5] = FREE                           # Region (3,0,0): 2 occupied -> OCCUPIED
    s[15, 0, 0] = s[19, 4, 4] = OCCUPIED
    s[0, 5, 0] = s[1, 5, 0] = OCCUPIED                  # Region (0,1,0): 2 occupied, no free -> OCCUPIED
    g.set_cell_state(s)
    status = g.region_status()
    assert status[:, 0, 0].tolist() == [FREE, UNKNOWN, FREE, OCCUPIED]
    assert status[0, 1, 0] == OCCUPIED
    assert np.count_nonzero(status) == 4
    occ, free = g.region_counts()
    assert occ[3, 0, 0] == 2 and free[3, 0, 0] == 123 and free[0, 0, 0] == 32


def test_coverage_on_a_synthetic_grid():
    g = small()
    s = np.zeros(g.cells.shape, np.uint8)
    s[:10] = FREE            # the x < 1 m half known: Regions x = 0, 1 fully free
    s[10:15, :, :2] = OCCUPIED   # a 2-Cell slab at the bottom of Regions (2, y, 0): occupied
    g.set_cell_state(s)
    assert g.cell_coverage() == pytest.approx((1000 + 5 * 10 * 2) / 2000)
    assert g.mesh_coverage() == pytest.approx((8 + 2) / 16)
    assert g.region_status()[2, :, 0].tolist() == [OCCUPIED, OCCUPIED]
    assert g.region_status()[2, :, 1].tolist() == [UNKNOWN, UNKNOWN]
    assert OccupancyGrid([0, 0, 0], [1, 1, 1]).mesh_coverage() == 0.0


def test_incremental_tallies_equal_a_recount():
    rng = np.random.default_rng(0)
    for update in ('logodds', 'counts'):
        g = OccupancyGrid([0, 0, 0], [4, 3, 2], update=update)
        for _ in range(40):
            o = rng.uniform([0.5, 0.5, 0.5], [3.5, 2.5, 1.5])
            g.integrate(o, rng.uniform(-0.5, 4.5, (200, 3)), rng.uniform(-2, 6, (20, 3)))
            occ, free = g.recount()
            assert np.array_equal(occ, g.region_counts()[0]) and np.array_equal(free, g.region_counts()[1])
        assert 0 < g.cell_coverage() < 1


def test_points_outside_the_bounds_are_counted_and_skipped():
    g = small()
    o = [0.05, 0.55, 0.55]
    hits = [[1.55, 0.55, 0.55], [5.0, 0.55, 0.55], [1.0, -3.0, 0.5], [np.nan, 0, 0]]
    assert g.integrate(o, hits, [[np.inf, 1, 1]]) == 1
    assert g.outside_points == 2 and g.invalid_points == 2 and g.skipped_points == 4
    state = g.cell_state()
    assert np.count_nonzero(state == OCCUPIED) == 1
    # The out-of-bounds beam along x still cleared the map up to the box: cells beyond the hit
    # at x = 1.55 were passed by the second beam.
    assert state[cell(g, [1.95, 0.55, 0.55])] == FREE
    with pytest.raises(ValueError):
        state[0, 0, 0] = FREE   # a read-only view


def free_grid_with(occupied_points, lo=(0, 0, 0), hi=(4, 4, 2), **kw):
    g = OccupancyGrid(lo, hi, **kw)
    s = np.full(g.cells.shape, FREE, np.uint8)
    for p in occupied_points:
        s[cell(g, p)] = OCCUPIED
    g.set_cell_state(s)
    return g


def test_passable_next_to_and_away_from_an_occupied_cell():
    # One occupied Cell [2.0, 2.1] x [2.2, 2.3] x [1.2, 1.3], in Region (4, 4, 2), which stays FREE.
    g = free_grid_with([[2.05, 2.25, 1.25]])
    ok = g.passable(radius=0.25, margin=0.1)
    assert g.region_status()[4, 4, 2] == FREE and not ok[4, 4, 2]
    assert not ok[3, 4, 2]      # the next Region: centre (1.75, 2.25, 1.25), 0.25 m from the Cell
    assert ok[2, 4, 2]          # centre 0.75 m away
    assert ok[6, 4, 2]          # centre 1.15 m away
    assert g.inflated()[3, 4, 2] and not g.inflated()[6, 4, 2]
    assert np.count_nonzero(g.inflated()) + np.count_nonzero(ok) == np.count_nonzero(g.region_status() == FREE)
    # Exactly radius + margin counts as inflated; just beyond does not.
    assert not g.passable(radius=0.15, margin=0.1)[3, 4, 2]
    assert g.passable(radius=0.14, margin=0.1)[3, 4, 2]


@pytest.mark.parametrize('keep', [False, True])
def test_a_surface_hit_and_then_passed_over_in_its_cell_stays_an_obstacle_only_with_keep_obstacles(keep):
    # A table top at z = 0.75 m inside the Cells 0.7-0.8 m: beams tilted down hit it (two Cells: the
    # Region is Occupied), then beams over it, in the same Cells, make them FREE again.
    g = OccupancyGrid([0, 0, 0], [2.5, 2.5, 1.5], keep_obstacles=keep)
    g.integrate([0.05, 1.05, 0.77], [[1.15, 1.05, 0.74], [1.35, 1.05, 0.74]])
    region = (2, 2, 1)   # x, y 1.0-1.5, z 0.5-1.0: 0.75 m from every face of the map
    assert g.region_status()[region] == OCCUPIED and not g.passable(radius=0.25, margin=0.15)[region]

    def pass_over():   # level beams through the whole Region, the top's Cells among them
        for _ in range(3):
            for y in (1.05, 1.15, 1.25, 1.35, 1.45):
                for z in (0.55, 0.65, 0.78, 0.85, 0.95):
                    g.integrate([0.05, y, z], EMPTY, clear_ends=[[2.45, y, z]])
    pass_over()
    assert g.region_status()[region] == FREE and not (g.cell_state() == OCCUPIED).any()   # the map forgot it
    assert g.passable(radius=0.25, margin=0.15)[region] == (not keep)                     # the planner does not
    assert g.inflated(radius=0.25, margin=0.15)[region] == keep
    # One stray hit (range noise one Cell beyond a surface) does not make a Region Occupied, so it is
    # not kept: surfaces are not thickened for the planner.
    g = OccupancyGrid([0, 0, 0], [2.5, 2.5, 1.5], keep_obstacles=keep)
    g.integrate([0.05, 1.05, 0.77], [[1.15, 1.05, 0.74]])
    pass_over()
    assert g.passable(radius=0.25, margin=0.15)[region]
    g.set_cell_state(np.zeros(g.cells.shape, np.uint8))   # a replayed map starts without memory
    assert g.region_status()[region] == UNKNOWN and not g.inflated()[region]


def test_unknown_cells_beside_a_seen_surface_keep_the_planner_away_only_with_surface_reach():
    # The office collision in miniature: Region (4, 4, 2), centre (2.25, 2.25, 1.25); the nearest
    # mapped Cell of a surface, [2.7, 2.8] in x, is 0.45 m away, beyond radius + margin = 0.4 m; the
    # surface goes on, unseen, in the Unknown Cells [2.5, 2.7] between them.
    def grid(unknown, occupied, reach):
        g = OccupancyGrid((0, 0, 0), (4, 4, 2), surface_reach=reach)
        s = np.full(g.cells.shape, FREE, np.uint8)
        for x in unknown:
            s[cell(g, [x, 2.25, 1.25])] = UNKNOWN
        s[cell(g, [occupied, 2.25, 1.25])] = OCCUPIED
        g.set_cell_state(s)
        assert g.region_status()[4, 4, 2] == FREE
        return g.passable(radius=0.25, margin=0.15)[4, 4, 2]
    assert grid([2.55, 2.65], 2.75, reach=0)        # only Occupied Cells count: the goal looks clear
    assert not grid([2.55, 2.65], 2.75, reach=1)    # the Unknown Cell beside the surface, 0.35 m away
    assert not grid([2.55, 2.65], 2.75, reach=2)
    assert grid([], 2.75, reach=2)                  # seen free, they do not count
    # Unknown Cells farther than surface_reach Cells from every Occupied one do not count either.
    assert grid([2.55, 2.65], 2.95, reach=2) and not grid([2.55, 2.65], 2.95, reach=3)
    with pytest.raises(ValueError, match='surface_reach'):
        OccupancyGrid((0, 0, 0), (4, 4, 2), surface_reach=1.5)


@pytest.mark.parametrize('cell_res, region_res, radius, margin, reach', [
    (0.1, 0.5, 0.25, 0.1, 0), (0.25, 0.5, 0.25, 0.1, 0), (0.1, 0.3, 0.4, 0.05, 0), (0.2, 0.2, 0.25, 0.0, 0),
    (0.1, 0.5, 0.25, 0.15, 2), (0.2, 0.2, 0.25, 0.0, 1)])
def test_inflation_matches_brute_force_box_distance(cell_res, region_res, radius, margin, reach):
    rng = np.random.default_rng(7)
    g = OccupancyGrid([0.3, -1.0, 0.0], [4.3, 2.0, 2.4], cell_res=cell_res, region_res=region_res,
                      surface_reach=reach)
    s = rng.choice([UNKNOWN, FREE, OCCUPIED], size=g.cells.shape, p=[0.1, 0.88, 0.02]).astype(np.uint8)
    g.set_cell_state(s)
    # with surface_reach, Unknown Cells that many Cells (Chebyshev) from an Occupied one are obstacles
    grown = ndimage.maximum_filter(s == OCCUPIED, size=2 * reach + 1, mode='constant') if reach else False
    occ = np.argwhere((s == OCCUPIED) | (grown & (s == UNKNOWN)))
    lo = g.cells.lo + occ * g.cells.res
    hi = lo + g.cells.res
    c = g.region_centers().reshape(-1, 1, 3)
    gap = np.maximum(np.maximum(lo - c, c - hi), 0.0)
    near = (np.sqrt((gap ** 2).sum(-1)).min(axis=1) <= radius + margin + 1e-9).reshape(g.regions.shape)
    # the faces of the map volume (the floor among them) count as obstacles too
    cc = g.region_centers()
    near |= (np.minimum(cc - g.regions.lo, g.regions.hi - cc) <= radius + margin).any(axis=-1)
    free = g.region_status() == FREE
    assert np.array_equal(g.passable(radius, margin), free & ~near)
    assert np.array_equal(g.inflated(radius, margin), free & near)


def test_region_geometry():
    g = OccupancyGrid([1, 2, 0], [3, 3, 1])
    c = g.region_centers()
    assert c.shape == (4, 2, 2, 3)
    np.testing.assert_allclose(c[0, 0, 0], [1.25, 2.25, 0.25])
    np.testing.assert_allclose(c[3, 1, 1], [2.75, 2.75, 0.75])
    assert g.region_index([[1.0, 2.0, 0.0], [2.99, 2.6, 0.7], [0.9, 2, 0]]).tolist() == \
        [[0, 0, 0], [3, 1, 1], [-1, 0, 0]]


def test_message_arrays_bits():
    g = free_grid_with([[2.05, 2.25, 1.25]])
    s = g.cell_state().copy()
    s[:, :, 15:] = UNKNOWN      # z >= 1.5 unknown: the Regions at z 1.0-1.5 are frontiers
    g.set_cell_state(s)
    data, shape = g.to_message_arrays()
    assert shape == (8, 8, 4) and data.dtype == np.uint8 and data.shape == (8 * 8 * 4,)
    grid = data.reshape(shape)
    status = grid & 3
    assert np.array_equal(status, g.region_status())
    assert np.array_equal((grid & FRONTIER) > 0, frontier.frontiers(g.region_status(), 'canny'))
    assert np.array_equal((grid & INFLATED) > 0, g.inflated())
    assert np.all((grid[:, :, 2] & FRONTIER) > 0) and not np.any(grid[:, :, :2] & FRONTIER)
    assert grid[4, 4, 2] & INFLATED and not grid[1, 1, 1] & INFLATED
    assert grid[0, 0, 0] & INFLATED     # on the floor and at the bounds' edge
    assert not np.any(grid[status != FREE] & (FRONTIER | INFLATED))


def test_reset_and_parameters():
    g = small(hit=0.8)
    g.integrate([0.05, 0.55, 0.55], [[1.55, 0.55, 0.55]], EMPTY)
    g.reset()
    assert g.scans == 0 and g.cell_coverage() == 0.0
    g.integrate([0.05, 0.55, 0.55], [[1.55, 0.55, 0.55]], EMPTY)
    assert g.cell_probability()[cell(g, [1.55, 0.55, 0.55])] == pytest.approx(0.8, abs=1e-6)
    assert math.isclose(g.l_hit, math.log(4.0))


@pytest.mark.parametrize('threshold', [0.5, 0.6])
def test_compiled_log_odds_update_is_the_numpy_update(threshold):
    """raycast.JIT runs the Cell update compiled: the same float32 log-odds, states and Region
    tallies as numpy's, scan after scan."""
    from uav_explorer.mapping import raycast
    rng = np.random.default_rng(3)
    scans = []
    for _ in range(25):
        o = rng.uniform([1, 1, 0.5], [9, 9, 3])
        d = rng.normal(size=(600, 3))
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        scans.append((o, o + d * rng.uniform(0.3, 6.0, (600, 1))))
    grids = []
    for jit in (True, False):
        raycast.JIT = jit
        try:
            g = OccupancyGrid([0, 0, 0], [10, 10, 4], occupied_threshold=threshold)
            for o, pts in scans:
                g.integrate(o, pts[:500], pts[500:])
        finally:
            raycast.JIT = True
        grids.append(g)
    a, b = grids
    assert np.array_equal(a._logodds, b._logodds) and np.array_equal(a._state, b._state)
    assert np.array_equal(a._region_occ, b._region_occ) and np.array_equal(a._region_free, b._region_free)


def test_status_constants_match_the_message():
    from uav_explorer.core import status
    from uav_explorer.msg import RegionGrid
    assert (status.UNKNOWN, status.FREE, status.OCCUPIED, status.STATUS_MASK, status.FRONTIER, status.INFLATED) == \
        (RegionGrid.UNKNOWN, RegionGrid.FREE, RegionGrid.OCCUPIED, RegionGrid.STATUS_MASK, RegionGrid.FRONTIER,
         RegionGrid.INFLATED)


def test_a_region_over_an_unseen_top_is_planned_through_only_without_known_below():
    # The held-out worlds' descents in miniature: Region (4, 4, 2), z 1.0-1.5 m, centre 1.25 m, over a
    # deck whose top (1.2 m) lies in Cells no level scan met. The Region is Free (its upper Cells
    # seen), no Cell is Occupied, so only the unseen Cells under its centre can keep the body out.
    def grid(unknown_z, below):
        g = OccupancyGrid((0, 0, 0), (4, 4, 3), known_below=below)
        s = np.full(g.cells.shape, FREE, np.uint8)
        for z in unknown_z:
            s[cell(g, [2.25, 2.25, z])] = UNKNOWN
        g.set_cell_state(s)
        assert g.region_status()[4, 4, 2] == FREE
        return g.passable(radius=0.25, margin=0.15)[4, 4, 2]
    deck = [1.05, 1.15]                           # the deck's Cells, 1.0-1.2 m: never seen
    assert grid(deck, below=0.0)                  # today's rule: the body is sent down onto the deck
    assert not grid(deck, below=0.2)              # the legs reach 0.2 m under the centre: 1.05-1.25 m
    assert grid([1.45], below=0.2)                # an Unknown Cell above the frame does not count
    assert grid([0.95], below=0.2)                # nor one under the Region, beyond the legs' reach
    assert not grid([0.95], below=0.3)            # a longer reach goes into the Region under it
    assert grid([], below=0.2)                    # seen, the Region is planned through
    # one Unknown Cell anywhere in the footprint at the legs' height is enough (the car's end)
    g = OccupancyGrid((0, 0, 0), (4, 4, 3), known_below=0.2)
    s = np.full(g.cells.shape, FREE, np.uint8)
    s[cell(g, [2.45, 2.05, 1.15])] = UNKNOWN
    g.set_cell_state(s)
    assert not g.passable()[4, 4, 2] and g.passable()[4, 4, 3] and g.passable()[3, 4, 2]
    assert g.inflated()[4, 4, 2]                 # and the RegionGrid message says so (INFLATED)
    assert g.body_layers() == (0, 2)
    for bad in (-0.1, float('nan'), 'low'):
        with pytest.raises(ValueError, match='known_below'):
            OccupancyGrid((0, 0, 0), (4, 4, 3), known_below=bad)


def test_known_below_matches_a_brute_force_window():
    rng = np.random.default_rng(3)
    for below in (0.1, 0.2, 0.35, 0.6):
        g = OccupancyGrid([0.0, 0.0, 0.0], [3.0, 2.0, 3.0], known_below=below)
        s = rng.choice([UNKNOWN, FREE], size=g.cells.shape, p=[0.02, 0.98]).astype(np.uint8)
        g.set_cell_state(s)
        want = np.zeros(g.regions.shape, bool)
        zc = g.cells.lo[2] + (np.arange(g.cells.shape[2]) + 0.5) * g.cells.res
        for i, j, k in np.ndindex(*g.regions.shape):
            centre = g.regions.lo[2] + (k + 0.5) * g.regions.res
            # Cells whose z extent overlaps (centre - below, centre)
            layers = (zc + 0.5 * g.cells.res > centre - below + 1e-9) & (zc - 0.5 * g.cells.res < centre - 1e-9)
            foot = s[i * 5:(i + 1) * 5, j * 5:(j + 1) * 5][:, :, layers]
            want[i, j, k] = (foot == UNKNOWN).any()
        assert np.array_equal(g.unseen_body(), want), below
