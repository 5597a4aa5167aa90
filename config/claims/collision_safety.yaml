# The collision-safety test, pre-registered: written and committed with the setting it tests as the
# cluttered worlds' default (config/occupancy_grid_brake.yaml: known_below 0.2) BEFORE any of its trials ran.
#
# Why: the held-out worlds' study (docs/state_of_the_art_held_out/STUDY.md) had 8 contacts in 7 of its 140
# trials, where the five worlds' 350 had none. In every one the body flew into a Region held Free with
# Unknown Cells in it and none Occupied: five came down onto a horizontal top that no level scan had met
# (a gallery floor, a deck, a car roof, a duck's head), two came down fast into a layer not scanned yet
# beside a car and a column. known_below keeps a Region out of the planning mask while a Cell of its
# footprint from its centre down to 0.2 m under it (where the legs end, urdf/quadrotor.urdf) is Unknown:
# NBVP's and FUEL's rule of known free space, cut down to the body's own box. The 0.2 m is the legs'
# reach, not a value tried against the trials. It was chosen after seeing the held-out worlds, so it is
# tested here on seeds none of the studies flew (10-14), in every cluttered world, the held-out ones
# among them:
#
#   make sweep ARGS='--worlds held_out/atrium held_out/car_park office warehouse pillar_hall
#                    --strategies predefined random_walk frontier frontier_random view_gain nbvp fuel
#                    --first-seed 10 --seeds 5 --duration 570 --jobs 2 --out results/collision_safety'
#   python -m uav_explorer.study.report results/collision_safety
#
# (175 trials; the held-out worlds first.) The paper's two rooms are not cluttered: the setting is off
# there, and docs/reproduction stays what it was.
#
# Decision rule, fixed here. known_below stays the cluttered worlds' default if both hold:
#   1. no collision: collisions (summary.json's collision_events) are 0 in every one of the 175 trials,
#      as the report's "Trials, collisions and real-time factor" table sums them;
#   2. no real cost: over the 35 cells (world x strategy), the mean of (this test's mean
#      target_recall_10cm at 570 s, seeds 10-14) minus (the kept records' mean for that cell, seeds 0-9,
#      flown without it) is -3 pp or more. Both means are read from generated reports: this test's
#      table.md, and docs/state_of_the_art_held_out/table.md and docs/state_of_the_art/table.md for the
#      kept ones (their "Over time" target_recall_10cm tables).
# Otherwise known_below goes back to 0 in the overlay, and the README and the study's page say so.
# Reported, not part of the rule: each cell's difference (recall and mesh coverage at 570 s), the time to
# 90 % target recall, and every contact that does happen, replayed (rosrun uav_explorer collision).
# The verdict is written only when all 175 trials are in; no other setting changes while they run.
family: collision_safety
setting: {node: occupancy_grid, name: known_below, value: 0.2, file: config/occupancy_grid_brake.yaml}
worlds: [held_out/atrium, held_out/car_park, office, warehouse, pillar_hall]
strategies: [predefined, random_walk, frontier, frontier_random, view_gain, nbvp, fuel]
seeds: [10, 11, 12, 13, 14]
duration: 570
decision:
  - {name: no collision, measure: collisions, rule: "== 0 in every trial"}
  - {name: no real cost, measure: target_recall_10cm at 570 s, rule: "mean over cells of (test mean - kept mean) >= -3 pp"}
claims: []
