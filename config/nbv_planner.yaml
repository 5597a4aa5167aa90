# nbv_planner node. Loaded inside <node>; planning.launch passes its args for strategy, seed and world.
strategy: frontier_random    # a registered name (a block below) or module:Class from outside the package
fallback: random_walk        # when the strategy has no reachable goal ('': hover instead)
seed: 0
world: single_target
allow_unknown: false
arrival_tolerance: 0.3       # [m]
stall_timeout: 8.0           # [s] sim
goal_timeout: 40.0           # [s] sim
takeoff_tolerance: 0.2       # [m]
base_frame: base_link
frame_id: world
tf_timeout: 5.0              # [s] wall
service_timeout: 30.0        # [s] wall, for plan_path at start and for each answer (astar_planner
                             # waits up to its grid_timeout, 10 s, for the grid a request names)
lockstep: true
# Each strategy's own block, ~<name>/... (uav_explorer.registry): what its class's PARAMS read.
predefined:
  pattern: circle            # or seed_code (the seed code's 28 waypoints); radius, altitudes, n_points:
                             # unset, chosen from the world's targets and bounds
# random_walk: no parameters
frontier:
  min_distance: 1.5          # [m] frontier distance preference (A* path cost)
frontier_random:
  min_distance: 1.5          # [m] as frontier's
  sigma: 1.0                 # [m] Gaussian noise on the scores
  mode: gaussian             # gaussian (the paper's text) or seed_code
  p_random: 0.3              # seed_code mode: probability of a random-walk step
