"""The lock-step schedule of one trial: what happens after each physics step, and in which order.

ROS-free. The sim node steps physics on an integer clock and, after step k, publishes
:data:`CLOCK` (/clock and /tf world -> base_link) and :data:`SCAN` at every scan instant and
:data:`STATE` at every state instant, in the order below, and waits at every :data:`SYNC` point for
its consumers to acknowledge everything up to then (uav_explorer.sim.lockstep). Before the first step
it publishes the static transform, the clock and the state at 0. Because every consumer handles its
inputs in order and the barrier lets the sim go on only when they have, the graph's trial is the
deterministic sequence this module writes down: the sim node steps by it, and the in-process engine
(uav_explorer.engine) walks it directly.

What each published message sets off downstream (all before the next sync point):

- a collision: the monitor's collision series;
- a state: the controller (at its control ticks: a command), the monitor's path length;
- a scan: laser_to_cloud's cloud, which octomap_server inserts (and at its publish period hands its
  occupied voxels to the monitor's scoring) and occupancy_grid integrates; at the grid period
  occupancy_grid publishes the Cell grid (when a strategy reads Cells), the Region grid (to the
  path service, the controller's brake and the planner, whose plan goes to the controller) and the
  coverage (the monitor's row);
- the command computed at a control tick is applied from the next physics step on.
"""
#: the events after a physics step, in the sim node's order
COLLISIONS, CLOCK, STATE, SCAN, SYNC = 'collisions', 'clock', 'state', 'scan', 'sync'
#: what the sim publishes before its first step
START = ('tf_static', CLOCK, STATE)


def events(step, scan_every, state_every, sync_every):
    """The events after physics step `step` (the number of steps done, from 1), in order.

    Args:
        scan_every, state_every, sync_every (int): physics steps between scans, states, sync points.

    Returns:
        tuple of str.
    """
    out = [COLLISIONS]
    scan = step % scan_every == 0
    if scan:
        out.append(CLOCK)
    if step % state_every == 0:
        out.append(STATE)
    if scan:
        out.append(SCAN)
    if step % sync_every == 0:
        out.append(SYNC)
    return tuple(out)


def period(scan_every, state_every, sync_every, first=1):
    """The events of one sync period starting after step `first`: [(step, events), ...]."""
    return [(k, events(k, scan_every, state_every, sync_every)) for k in range(first, first + sync_every)]
