# nbv_planner node. Its defaults (the node reads every key a launch file does not set from here); planning.launch passes its args for strategy, seed and world.
strategy: frontier_random    # a registered name (a block below) or module:Class from outside the package
fallback: random_walk        # when the strategy has no reachable goal ('': hover instead)
seed: 0
world: single_target
brake: auto                  # cluttered-world settings: 'auto' (the world file says), true, false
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
  visit_radius: 0.0          # [m] 0: a frontier is visited when stood in (as docs/reproduction was
                             # recorded); nbv_planner_brake.yaml: the arrival tolerance
frontier_random:
  min_distance: 1.5          # [m] as frontier's
  visit_radius: 0.0          # [m] as frontier's
  sigma: 1.0                 # [m] Gaussian noise on the scores
  mode: gaussian             # gaussian (the paper's text) or seed_code
  p_random: 0.3              # seed_code mode: probability of a random-walk step
view_gain:                   # the information-gain view planner (uav_explorer.view_gain); fallback: frontier fits
  # heights: unset            # [m] above the floor; unset: every metre from 1 m to 1 m under the top
                             # (office 1, 2; pillar_hall 1-3; warehouse and the paper rooms 1-4). A 2-D
                             # scan plane sees a band, so height is a decision: a 1.54 m duck on the
                             # floor needs the 1 m plane, the warehouse's duck on a 3 m shelf the 3-4 m
                             # ones. The candidates are drawn among all layers, so more layers cost
                             # no decision time.
  yaws: 8                    # 45 deg apart: the 90 deg blind sector means the heading matters
  candidates: 40             # drawn per decision among the reachable Regions (cost grows linearly)
  max_cost: 12.0             # [m] of path: beyond, exp(-lam * cost) < 5 % anyway
  lam: 0.25                  # [1/m]: 4 m of path divide the gain by e (NBVP uses 0.25-0.5)
  yaw_cost: 0.5              # [m/rad]: a half turn costs like 1.6 m of path (at 1 rad/s vs ~1.5 m/s)
  surface_weight: 4.0        # an Unknown Cell touching an Occupied one: the surface still to reconstruct
  rays: 180                  # 2 deg bins round the circle; the Hokuyo's 0.25 deg are wasted on gain
  gain_range: 8.0            # [m]: the rooms are 10-25 m; far Cells are seen at a grazing density
  min_gain: 5.0              # Cells; below, nothing worth a flight: the fallback takes over
  fallback: frontier         # in place of ~fallback when view_gain has no goal: nothing within max_cost
                             # is news, so fly to the frontier (the edge of the known), not at random
nbvp:                        # the receding-horizon NBV planner (Bircher et al. 2016, docs/nbvp.md)
  initial_iterations: 15     # NBVP's: nodes before the tree may stop; 15 edges of 1 m reach 3-4 m from
                             # the quadrotor, where its scan sees what is new
  cutoff_iterations: 200     # NBVP's: 200 nodes fill the horizon's disc over the layers; no branch worth
                             # min_gain by then means nothing near is news
  max_samples: 2000          # 10 per cutoff node (a refused sample counts): open rooms reach the cutoff in
                             # 500-1200; in the office's small rooms the tree has 2/3 of the Regions in
                             # reach when they run out. A count bounds the work the same on any machine
  extension_range: 1.0       # [m] NBVP's; 2 Regions. Nodes are Region centres, so it must exceed half a
                             # Region (0.25 m), else the tree never leaves the root
  horizon: 6.0               # [m] samples round the quadrotor (NBVP: the whole world's diagonal): with
                             # lam 0.25 a gain 6 m of path away still counts 22 %, and 200 nodes at 1 m
                             # edges get no farther
  lam: 0.25                  # [1/m] NBVP's default degressive_coeff (its example uses 0.5); view_gain's
                             # too, so the two discount alike
  gain_range: 8.0            # [m] view_gain's, not NBVP's 1.5 m (a depth camera's): a 2-D scan sees
                             # across the 10-25 m rooms
  rays: 180                  # 2 deg bins, as view_gain's
  surface_weight: 1.0        # NBVP counts every unmapped voxel alike (occupied and free gain 0); view_gain
                             # uses 4 for the surfaces still to reconstruct
  min_gain: 5.0              # Cells; NBVP's zero_gain is 0, but then a few stray Unknown Cells would keep
                             # it from ever handing over to the fallback
  fallback: frontier         # in place of ~fallback when nbvp has no goal: nothing within the horizon is
                             # news (NBVP stops there), so fly to the frontier, the edge of the known map
fuel:                        # FUEL's frontier structure and hierarchical tour (Zhou et al. 2021, docs/fuel.md)
  cluster_min: 10            # Cells (FUEL: 100 voxels of a 3-D map); here a cluster is a line of 0.1 m Cells
                             # in one scan layer, so 10 is 1 m of frontier edge, less is noise
  cluster_size_xy: 2.0       # [m] FUEL's: at most 4 m across, so the 270 deg fan takes in all of it from
                             # its circles
  candidate_rmin: 1.5        # [m] FUEL's: 1.5 m off, a 4 m cluster spans about 110 deg of the fan
  candidate_rmax: 2.5        # [m] FUEL's: 2.5 m off, rays 2 deg apart are still under a Cell (9 cm) apart
  candidate_rnum: 3          # FUEL's: circles at 1.5, 1.83, 2.17 and 2.5 m
  candidate_dphi: 15.0       # [deg] FUEL's: 24 per circle, 96 samples, fewer Regions (0.5 m) once merged
  min_coverage: 10.0         # Cells (FUEL: 15 of its 0.3 m down-sampled voxels): 1 m of the edge in view
  top_views: 15              # FUEL's top_view_num
  max_decay: 0.8             # FUEL's: refinement weighs viewpoints within 80 % of the best's coverage
  refined_num: 7             # FUEL's
  refined_radius: 5.0        # [m] FUEL's
  min_candidate_dist: 0.75   # [m] FUEL's: a viewpoint within 1.5 Regions is where the quadrotor already is
  v_max: 2.0                 # [m/s] the controller's v_max (FUEL: its max_vel)
  yaw_rate: 1.0              # [rad/s] the controller's max_yaw_rate (FUEL: 60 deg/s)
  rays: 180                  # 2 deg, as view_gain's: 5 cm apart at 1.5 m, 9 cm at 2.5 m, so about a ray per Cell
  max_tour: 20               # clusters (FUEL: all of them): the nearest 20 bound the scoring, the legs'
                             # searches and the TSP by size, not by a clock; 30 cost a fifth more time on
                             # the warehouse, and only the tour's first few clusters are flown before
                             # the next decision plans it again
  tsp_runs: 1                # FUEL's RUNS; LKH's trials per run are bounded by the cluster count
  path_limit: 5.0            # [m] the Dijkstra search between viewpoints reaches as far as FUEL's refined
                             # radius, so most of the refinement's legs are exact; a longer leg of the
                             # tour is costed by its lower bound (straight line, difference of the
                             # costs from here). 8 m made the searches 2.4 times as long on the warehouse
  fallback: frontier         # in place of ~fallback when fuel has no goal: no cluster in a scan layer has
                             # a viewpoint, but Region frontiers (Unknown above or below) may remain
