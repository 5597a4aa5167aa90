# Loaded over config/nbv_planner.yaml by experiment.launch brake:=true (make sweep ... --brake), with
# controller_brake.yaml and occupancy_grid_brake.yaml: the setting for cluttered worlds.
# A goal counts as reached within arrival_tolerance, so a frontier can be arrived at from the Region
# beside it and never stood in, and stay a frontier for ever: office/frontier_random/2 flew between
# two such frontiers for its last 370 s (nbv.Frontier). With visit_radius = arrival_tolerance a
# frontier reached is a frontier visited.
frontier:
  visit_radius: 0.3          # [m]
frontier_random:
  visit_radius: 0.3          # [m]
