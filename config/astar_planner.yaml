# astar_planner node. Loaded inside <node>.
allow_unknown: false
grid_timeout: 10.0           # [s] wall; generous, so a loaded machine cannot change a plan
frame_id: world
