# astar_planner node. Loaded inside <node>.
allow_unknown: false
grid_timeout: 2.0            # [s] wall
frame_id: world
