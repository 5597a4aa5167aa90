# occupancy_grid node (the paper's two-level grid). Its defaults: the node reads every key a launch file does not set from here.
world: single_target         # mapping.launch passes its arg
brake: auto                  # cluttered-world settings: 'auto' (the world file says), true, false
cell_resolution: 0.1         # [m]
region_resolution: 0.5       # [m], the quadrotor's size
update: logodds              # or: counts (the paper's thresholds)
sensor_model: {hit: 0.7, miss: 0.4, min: 0.12, max: 0.97}
occupied_threshold: 0.5
counts: {hits: 1, misses: 1}
region: {occupied_min: 2, free_fraction: 0.25}
frontier_method: canny       # or: neighbour
quadrotor_radius: 0.25       # [m] the frame's half-width (its corners reach 0.354 m: see docs/worlds.md,
                             # "Cluttered worlds and brake"; 0.36 closed the office's 1.6 m doors to the planner)
inflation_margin: 0.15       # [m] tracking error allowance on top of the radius
keep_obstacles: true         # a Region once Occupied stays out of the planning mask (grid.py): a desk
                             # top hit by tilted beams, then cleared by beams over it in the same
                             # 0.1 m Cell, was flown into (office, frontier_random, seed 1, t = 292 s)
surface_reach: 0.0           # [m] 0: only Occupied Cells keep the planner away (the paper's rooms, as
                             # docs/reproduction was recorded); brake:=true loads occupancy_grid_brake.yaml
known_below: 0.0             # [m] 0: Regions are planned through with Unknown Cells in them (as docs/reproduction
                             # was recorded); brake:=true loads occupancy_grid_brake.yaml
clear_range: 10.0            # [m]
grid_period: 0.25            # [s] a multiple of the sim's sync period
marker_period: 1.0           # [s]
frame_id: world
sensor_frame: laser0_frame
tf_timeout: 5.0
lockstep: true
