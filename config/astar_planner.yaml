# astar_planner node. Its defaults: the node reads every key a launch file does not set from here.
allow_unknown: false
grid_timeout: 10.0           # [s] wall; generous, so a loaded machine cannot change a plan
frame_id: world
