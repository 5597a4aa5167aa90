"""The lock-step barrier's rules (uav_explorer.sim.lockstep)."""
from uav_explorer.sim.lockstep import Ack, Barrier

MS = 1000000


def test_no_nodes_never_blocks():
    assert Barrier([]).blocking(50 * MS, 0) == []


def test_waits_until_every_clocked_node_has_handled_t():
    b = Barrier(['octomap_server', 'occupancy_grid'])
    assert [n for n, _ in b.blocking(0, 0)] == ['octomap_server', 'occupancy_grid']
    b.update('octomap_server', Ack(stamp=50 * MS))
    b.update('occupancy_grid', Ack(stamp=25 * MS))
    assert [n for n, _ in b.blocking(50 * MS, 0)] == ['occupancy_grid']
    b.update('occupancy_grid', Ack(stamp=50 * MS))
    assert b.blocking(50 * MS, 0) == []


def test_acks_of_unlisted_nodes_are_ignored_and_acks_never_go_back():
    b = Barrier(['a'])
    assert not b.update('stranger', Ack(stamp=10))
    b.update('a', Ack(stamp=100))
    b.update('a', Ack(stamp=50))     # a late, older ack on another connection
    assert b.acks['a'].stamp == 100


def test_an_unclocked_node_must_have_seen_its_upstreams_newest_output():
    b = Barrier(['occupancy_grid', 'nbv_planner'])
    b.update('occupancy_grid', Ack(stamp=250 * MS, produced=250 * MS))
    b.update('nbv_planner', Ack(stamp=0, upstream='occupancy_grid', consumed=200 * MS, clocked=False))
    assert [n for n, _ in b.blocking(250 * MS, 0)] == ['nbv_planner']
    b.update('nbv_planner', Ack(stamp=0, upstream='occupancy_grid', consumed=250 * MS, clocked=False))
    assert b.blocking(250 * MS, 0) == []


def test_the_commands_a_node_sent_must_have_arrived():
    b = Barrier(['controller'])
    b.update('controller', Ack(stamp=50 * MS, commands=3))
    assert b.blocking(50 * MS, 2) and not b.blocking(50 * MS, 3)


def test_a_dynamic_barrier_takes_in_nodes_that_announce_themselves():
    b = Barrier([], dynamic=True)
    assert b.update('octomap_server', Ack(stamp=0))
    assert [n for n, _ in b.blocking(50 * MS, 0)] == ['octomap_server']


def test_a_node_given_lag_may_fall_behind_by_that_much_only():
    b = Barrier(['octomap_server'], lag={'octomap_server': 2000 * MS})
    b.update('octomap_server', Ack(stamp=1000 * MS))
    assert b.blocking(3000 * MS, 0) == []
    assert b.blocking(3050 * MS, 0)


def test_a_node_acknowledging_at_its_ticks_owes_the_last_tick_only():
    """The controller works only every 100 ms and acknowledges only those states: at a sync point
    between its ticks the sim waits for the tick before, never for a state it will not ack."""
    b = Barrier(['controller'])
    b.update('controller', Ack(stamp=100 * MS, period=100 * MS))
    assert b.blocking(150 * MS, 0) == []        # owes the 100 ms tick, which it acked
    assert b.blocking(200 * MS, 0)              # owes the 200 ms tick
    b.update('controller', Ack(stamp=200 * MS, period=100 * MS))
    assert b.blocking(200 * MS, 0) == [] and b.blocking(250 * MS, 0) == []


def test_a_node_that_joins_late_is_due_only_after_it_joined():
    b = Barrier([], dynamic=True)
    b.update('laser_to_cloud', Ack(stamp=0), now=350_000_000)   # ready, at t = 0.35 s of a sim running free
    assert b.blocking(350_000_000, 0) == []                       # the scans before 0.35 never reached it
    assert b.blocking(400_000_000, 0) == [('laser_to_cloud', 'has handled up to 0.000 s')]
    b.update('laser_to_cloud', Ack(stamp=400_000_000))
    assert b.blocking(400_000_000, 0) == []


def test_a_listed_node_is_due_from_the_first_sync_point():
    b = Barrier(['occupancy_grid'])
    b.update('occupancy_grid', Ack(stamp=0), now=350_000_000)
    assert b.blocking(50_000_000, 0) == [('occupancy_grid', 'has handled up to 0.000 s')]
