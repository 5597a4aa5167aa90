# Loaded over config/nbv_planner.yaml in a cluttered world: one whose file says `cluttered: true` (or brake:=true).
# A goal counts as reached within arrival_tolerance, so a frontier can be arrived at from the Region
# beside it and never stood in, and stay a frontier for ever: office/frontier_random/2 flew between
# two such frontiers for its last 370 s (strategies/frontier.py). With visit_radius = arrival_tolerance a
# frontier reached is a frontier visited.
frontier:
  visit_radius: 0.3          # [m]
frontier_random:
  visit_radius: 0.3          # [m]
