"""The lock-step barrier: the simulator never runs ahead of its consumers (docs/design.md, "The lock-step
contract").

ROS-free. Each node listed in the sim's ~wait_for acknowledges on `processed` (uav_explorer/Processed)
the newest sim-time input it has completely handled. At every sync point t the sim waits until,
for every listed node n:

1. n.stamp >= t - lag[n], if n is `clocked` (it reads inputs that come every scan or state, e.g. clouds or
   ground_truth/state) — it has handled everything up to t; a node with an ack `period` (the
   controller, which works only at its control ticks and acknowledges only those) needs to have
   reached the last multiple of its period at or before t - lag[n];
2. if n.upstream is set: n.consumed >= ack[n.upstream].produced — it has seen the newest message
   its upstream node published (the plan, say), so a message that raced its sender's ack on another
   connection is never missed;
3. the sim has received at least n.commands messages on cmd_vel, so the command computed for t
   is the one applied after t.

A node that joins after the start (it acknowledges without being listed) is due only at the sync
points after the sim time it joined at: the inputs published before it subscribed never reach it.

lag[n] is 0 unless the sim's ~lag gives a node some slack: a pure consumer whose output never
feeds back into the flight (octomap_server) may then work through its queue on the other core
while the sim goes on, at most lag[n] seconds behind — back-pressure still, and still exact,
because it handles every input in order whatever the timing.

Because each node handles its inputs in order and the sim only moves on when all of this holds,
the same world, strategy and seed give the same trajectory however fast or loaded the machine is.
"""


class Ack:
    """One node's newest acknowledgement (stamps in integer nanoseconds)."""

    __slots__ = ('stamp', 'produced', 'upstream', 'consumed', 'commands', 'clocked', 'period')

    def __init__(self, stamp=0, produced=0, upstream='', consumed=0, commands=0, clocked=True, period=0):
        self.stamp, self.produced, self.upstream, self.clocked = stamp, produced, upstream, clocked
        self.consumed, self.commands, self.period = consumed, commands, period


class Barrier:
    """Tracks the acknowledgements of the nodes the sim waits for.

    Args:
        nodes (iterable of str): node names (as they sign their acks) to wait for from the start.
        dynamic (bool): a node that acknowledges without being listed joins from then on (so
            `roslaunch sim.launch` and a later `roslaunch mapping.launch` still get back-pressure);
            listed nodes are what makes the first seconds of a trial reproducible.
        lag (dict or None): node -> slack [ns] in rule 1 (0 for nodes not in it).
    """

    def __init__(self, nodes, dynamic=False, lag=None):
        self.acks = {n: None for n in nodes}
        self.dynamic = dynamic
        self.lag = dict(lag or {})
        #: node -> the sim time [ns] it joined at (0 for the listed ones): a node that joins late can
        #: handle only the inputs published after it subscribed, so it is due only at later sync points
        self.joined = {n: 0 for n in nodes}

    @property
    def nodes(self):
        return list(self.acks)

    def update(self, node, ack, now=0):
        """Records an ack; ignores unlisted nodes unless dynamic. Acks never move backwards.

        Args:
            now (int): the sim's time [ns] as the ack arrives: an unlisted node joins then (its first
                ack says every input of it is connected, so whatever the sim publishes from now on
                reaches it; what went out before cannot).
        """
        if node not in self.acks:
            if not self.dynamic:
                return False
            self.acks[node] = None
            self.joined[node] = int(now)
        old = self.acks[node]
        if old is not None:
            ack.stamp = max(ack.stamp, old.stamp)
            ack.produced = max(ack.produced, old.produced)
            ack.consumed = max(ack.consumed, old.consumed)
            ack.commands = max(ack.commands, old.commands)
        self.acks[node] = ack
        return True

    def missing(self):
        """list of str: nodes that have not announced themselves yet."""
        return [n for n, a in self.acks.items() if a is None]

    def blocking(self, t, commands_received):
        """The nodes that keep the sim from passing sync point t.

        Args:
            t (int): sync time [ns].
            commands_received (int): cmd_vel messages the sim has received so far.

        Returns:
            list of (node, reason) — empty when the sim may go on.
        """
        out = []
        for n, a in self.acks.items():
            if a is None:
                out.append((n, 'not ready'))
            elif a.clocked and t > self.joined.get(n, 0) and a.stamp < _due(t - self.lag.get(n, 0), a.period):
                out.append((n, 'has handled up to %.3f s' % (a.stamp * 1e-9)))
            if a is not None and a.upstream:
                up = self.acks.get(a.upstream)
                if up is not None and a.consumed < up.produced:
                    out.append((n, 'has not yet seen %s\'s output of %.3f s' % (a.upstream, up.produced * 1e-9)))
            if a is not None and commands_received < a.commands:
                out.append((n, 'sent %d commands, %d arrived' % (a.commands, commands_received)))
        return out


def _due(t, period):
    """The newest stamp a node acknowledging at multiples of period [ns] (0: every input) owes at t."""
    return t - t % period if period > 0 else t
