"""The information-gain view planner on hand-made Cell maps where the best pose and yaw are known."""
import math

import numpy as np
import pytest

from uav_explorer.core import lidar, params

from uav_explorer.planning.view import CellMap, make_view

from uav_explorer.components.nbv_planner import from_config
from uav_explorer.planning import strategies
from uav_explorer.planning.explorer import Goal
from uav_explorer.core.status import FREE, OCCUPIED, UNKNOWN
from uav_explorer.planning.strategies.view_gain import ViewGain, ray_gains

CELL, REGION = 0.1, 0.5
SHAPE_R = (12, 12, 4)  # Regions: a 6 x 6 x 2 m room


def sensor():
    """The Hokuyo as mounted on the quadrotor (upside down, 0.097 m below the body)."""
    mount = np.eye(4)
    mount[:3, :3] = np.diag([1.0, -1.0, -1.0])  # roll pi
    mount[2, 3] = -0.097
    return lidar.Sensor(-2.3562, 2.3562, 1081, 0.2, 30.0, mount)


def room(fill=FREE):
    """A Cell map of the room, all `fill`, and its Region grid (every Region passable)."""
    cells = np.full(tuple(n * 5 for n in SHAPE_R), fill, dtype=np.uint8)
    return cells


def view(cells, current=(2, 6, 1), yaw=0.0, passable=None):
    status = np.full(SHAPE_R, FREE, dtype=np.uint8)
    passable = np.ones(SHAPE_R, bool) if passable is None else passable
    v = make_view(status, np.zeros(SHAPE_R, bool), passable, current, np.zeros(3), REGION,
                      bounds=(np.zeros(3), np.array([6.0, 6.0, 2.0])), sensor=sensor(),
                      cells=CellMap(cells, np.zeros(3), CELL), pose=(None, yaw))
    return v


def _joined(allowed):
    """The allowed Regions plus a straight passable corridor between them (so both are reachable)."""
    out = allowed.copy()
    out[2:6, 6, 1] = True
    out[5, 6:12, 1] = True
    return out


def planner(**kw):
    args = dict(heights=[0.75], yaws=8, candidates=1000, max_cost=100.0, lam=0.0, yaw_cost=0.0,
                surface_weight=4.0, rays=180, gain_range=8.0, min_gain=1.0)
    args.update(kw)
    return ViewGain(np.random.default_rng(0), **args)


def test_the_yaw_faces_what_is_unknown_the_blind_sector_sees_nothing():
    """Unknown only in a band east of x = 5 m: from a fixed position, the chosen heading is east (0),
    and a heading whose blind sector points east gains nothing from there."""
    cells = room()
    cells[50:, :, :] = UNKNOWN
    only_here = np.zeros(SHAPE_R, bool)
    only_here[2, 6, 1] = True  # one candidate: (1.25, 3.25, 0.75)
    p = planner()
    goal = p.choose(view(cells, passable=only_here))
    assert isinstance(goal, Goal)
    assert (goal.x, goal.y, goal.z) == (1.25, 3.25, 0.75)
    assert goal.yaw == 0.0
    _, utility = p.last
    assert utility[0, 4] == 0.0  # heading west: east is in the 90 deg blind sector behind


def test_occlusion_a_wall_hides_what_is_behind_it():
    """Unknown behind a wall at x = 3 m (y 1-5 m) and in the open north strip: from the west of the
    wall the planner picks the pose that sees round it, not the one facing the wall."""
    cells = room()
    cells[31:, :, :] = UNKNOWN          # behind the wall
    cells[30, 10:50, :] = OCCUPIED      # the wall, leaving y < 1 m and y > 5 m open
    # from behind the wall's middle (x 1.25, y 3.25) only the wall is in view; from its north end
    # (x 2.75, y 5.75) the rays pass the open end into the unknown
    allowed = np.zeros(SHAPE_R, bool)
    allowed[2, 6, 1] = allowed[5, 11, 1] = True
    allowed[2, 6, 1] = True
    p = planner()
    goal = p.choose(view(cells, passable=_joined(allowed)))
    assert (goal.x, goal.y) == (2.75, 5.75)
    centres, utility = p.last
    hidden = utility[[i for i, c in enumerate(centres) if tuple(c[:2]) == (1.25, 3.25)][0]]
    # what the wall's middle sees of the unknown: only the wall's surface Cells (weighted), a little
    assert hidden.max() < 0.1 * utility.max()


def test_height_is_a_decision_a_band_only_the_low_plane_cuts():
    """Unknown only at 0.6-0.9 m: the candidate at 0.75 m sees it, the one at 1.75 m does not."""
    cells = room()
    cells[40:, :, 6:9] = UNKNOWN
    p = planner(heights=[0.75, 1.75])
    goal = p.choose(view(cells))
    assert goal.z == 0.75
    centres, utility = p.last
    high = [i for i, c in enumerate(centres) if c[2] == 1.75]
    assert high and utility[high].max() == 0.0


def test_a_surface_being_reconstructed_is_worth_more():
    """Two equal unknown patches, north and south of the quadrotor, the northern one against an
    occupied surface: facing north (the south patch in the blind sector) is worth more than facing
    south, by the surface weight."""
    cells = room()
    cells[28:38, 45:55, :] = UNKNOWN     # north patch ...
    cells[28:38, 55, :] = OCCUPIED       # ... against a surface
    cells[28:38, 10:20, :] = UNKNOWN     # south patch, in the open
    only = np.zeros(SHAPE_R, bool)
    only[6, 6, 1] = True                 # (3.25, 3.25): both patches 1.75-2.75 m away
    p = planner(yaws=4)
    p.choose(view(cells, current=(6, 6, 1), passable=only))
    _, utility = p.last
    north, south = utility[0, 1], utility[0, 3]
    assert north > 1.2 * south > 0
    assert planner(yaws=4, surface_weight=1.0).choose(view(cells, current=(6, 6, 1), passable=only)) is not None


def test_nothing_unknown_no_goal_and_before_the_map_no_goal():
    assert planner().choose(view(room())) is None
    v = view(room(UNKNOWN))
    v.cells = None
    assert planner().choose(v) is None


def test_the_same_seed_gives_the_same_choices():
    cells = room()
    cells[35:, 20:, :] = UNKNOWN
    a = [planner(candidates=5).choose(view(cells, current=c)) for c in ((2, 6, 1), (3, 3, 1), (6, 2, 1))]
    b = [planner(candidates=5).choose(view(cells, current=c)) for c in ((2, 6, 1), (3, 3, 1), (6, 2, 1))]
    assert a == b and all(g is not None for g in a)


def test_ray_gains_stop_at_occupied_and_count_each_cell_once():
    states = np.full((10, 1, 1), UNKNOWN, np.uint8)
    states[6] = OCCUPIED
    g = ray_gains(states, 4.0, np.zeros(3), 1.0, np.array([[0.5, 0.5, 0.5]]), np.array([[1.0, 0, 0], [-1.0, 0, 0]]),
                  20.0, 0.25)
    assert g[0, 0] == 4 * 1.0 + 4.0  # Cells 1..5 (5 touches the Occupied 6, so it weighs 4); 6 blocks;
    assert g[0, 1] == 0.0            # the origin's own Cell 0 is no news; west leaves the map at once


def test_bad_parameters_are_refused_naming_the_key(single):
    rng = np.random.default_rng(0)
    with pytest.raises(params.ParamError, match='~view_gain/lam: must be >= 0'):
        from_config('view_gain', rng, single, lam=-1.0)
    with pytest.raises(params.ParamError, match='~view_gain/yaws: must be >= 1'):
        from_config('view_gain', rng, single, yaws=0)
    with pytest.raises(ValueError, match='~view_gain/heights: 6 m is outside the world single_target'):
        from_config('view_gain', rng, single, heights=[1.0, 6.0])
    assert from_config('view_gain', rng, single, heights=[1.0, 2.5]).heights == [1.0, 2.5]


def test_unset_heights_are_every_metre_under_the_top(single):
    # the default: from 1 m to 1 m under the top, so a duck on the warehouse's 3 m shelf has its layers
    # (the 0.5 m plane is a variant again: its confirmatory test did not hold in the office)
    assert from_config('view_gain', np.random.default_rng(0), single).heights == [1.0, 2.0, 3.0, 4.0]
    for (floor, top), heights in (((0, 3), [1.0, 2.0]), ((0, 4), [1.0, 2.0, 3.0]), ((1, 6), [1.0, 2.0, 3.0, 4.0]),
                                  ((0, 1.5), [1.0])):
        assert ViewGain.world_heights(floor, top) == heights


def test_its_fallback_is_named_in_its_own_block(single):
    # nbv_planner builds this one in place of ~fallback when view_gain has no goal
    assert from_config('view_gain', np.random.default_rng(0), single).fallback_name == 'frontier'
    assert from_config('view_gain', np.random.default_rng(0), single,
                                fallback='random_walk').fallback_name == 'random_walk'
