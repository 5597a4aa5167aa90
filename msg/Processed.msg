# Lock-step acknowledgement (back-pressure, docs/design.md), published on `processed` by every
# node listed in the sim's ~wait_for. The sim stops at each sync point t until, for every such
# node n: n.stamp >= t (or the last multiple of n.period <= t) if n.clocked;
# n.consumed >= ack[n.upstream].produced if n.upstream is set; and it has received at least
# n.commands messages on cmd_vel (see uav_explorer/lockstep.py). A first ack with stamp 0 means
# "ready": every input the node depends on is connected.
string node        # the acknowledging node (its entry in the sim's ~wait_for)
time stamp         # newest sim-time input (scan, cloud, grid or state) this node has completely handled
bool clocked       # its inputs come every scan or state, so `stamp` must reach every sync point
time produced      # stamp of the newest message it published to a lock-stepped consumer (0: none yet)
string upstream    # the node whose `produced` it consumes ('' if none)
time consumed      # stamp of the newest message it has handled from `upstream`
uint32 commands    # cmd_vel messages it has published so far (0 if it publishes none)
duration period    # it acknowledges only inputs stamped at multiples of this (0: every input), as the
                   # controller, which does work only at its control ticks
