"""The in-process trial engine: the lock-step schedule of a trial run by calling the components directly,
in one process, without messages or a master — the same trial as the ROS graph, at the cost of its work.

uav_explorer.sim.schedule says what happens at each physics step and in which order (the sim node
steps by it too, and the barrier makes the graph keep to it); ``launch`` reads a trial's parameters from experiment.launch
with roslaunch's own loader (no master), so the engine's nodes get exactly the values the graph's do;
``trial`` builds every component from those parameters with the components' factories and steps them.
"""
