# The state-of-the-art study's claims, pre-registered: written and committed BEFORE any trial of nbvp or
# fuel ran, and before any strategy flew the held-out worlds. Every registered strategy (the paper's
# four, view_gain with its default planes, nbvp, fuel) x the five worlds x seeds 0-9 x 570 s, plus the two
# held-out worlds (config/worlds/held_out/), whose claims are the test of whether a planner's lead
# generalises to worlds nobody tuned on:
#
#   make sweep ARGS='--worlds single_target multiple_targets office warehouse pillar_hall
#                    held_out/atrium held_out/car_park --seeds 10 --duration 570 --jobs 2 --out results/sota'
#   python -m uav_explorer.study.report results/sota --claims config/claims/state_of_the_art.yaml [--with ...]
#
# Trials kept for strategies whose code did not change (the paper's four in the paper rooms and, seeds
# 0-4, in the new worlds; view_gain's of the paper rooms and the new-world study) are reused,
# not run again: the regression oracle shows they would be byte-identical.
#
# Each claim is one-sided, judged at alpha 0.05 after a Holm-Bonferroni correction over every claim of
# this file, and reported as an effect (the difference of means, or of medians of right-censored times)
# with its 95 % interval. Measures: time to 90 % target recall@10cm [s] (right-censored at 570 s), target
# F-score@5cm at 120 s [pp], mesh coverage at 570 s [pp], path length [m], planning time (the median
# over a trial's decisions of the planner thread's CPU time [ms]).
family: state_of_the_art
claims:
  # -- the state of the art against each other (FUEL's paper: faster exploration than NBVP-class planners)
  - text: "fuel reaches 90 % target recall sooner than nbvp (new worlds)"
    kind: best
    metric: target_recall_10cm
    time_to: 90
    worlds: [office, warehouse, pillar_hall]
    a: fuel
    against: [nbvp]
  - text: "fuel covers more of the world than nbvp at the end (mesh coverage, new worlds)"
    kind: best
    metric: mesh_coverage
    worlds: [office, warehouse, pillar_hall]
    a: fuel
    against: [nbvp]
  - text: "fuel flies a shorter path than nbvp (new worlds)"
    kind: best
    direction: lower
    metric: path_length_m
    worlds: [office, warehouse, pillar_hall]
    a: fuel
    against: [nbvp]
  - text: "nbvp decides faster than fuel (median planning time, every world)"
    kind: best
    direction: lower
    metric: planning_time_ms.median
    worlds: [single_target, multiple_targets, office, warehouse, pillar_hall]
    a: nbvp
    against: [fuel]
  # -- the state of the art against the paper's strategies
  - text: "fuel reaches 90 % target recall sooner than every paper strategy (new worlds)"
    kind: best
    metric: target_recall_10cm
    time_to: 90
    worlds: [office, warehouse, pillar_hall]
    a: fuel
    against: [predefined, random_walk, frontier, frontier_random]
  - text: "nbvp reaches 90 % target recall sooner than every paper strategy (new worlds)"
    kind: best
    metric: target_recall_10cm
    time_to: 90
    worlds: [office, warehouse, pillar_hall]
    a: nbvp
    against: [predefined, random_walk, frontier, frontier_random]
  - text: "fuel reaches 90 % target recall sooner than every paper strategy (paper rooms)"
    kind: best
    metric: target_recall_10cm
    time_to: 90
    worlds: [single_target, multiple_targets]
    a: fuel
    against: [predefined, random_walk, frontier, frontier_random]
  # -- view_gain against the state of the art
  - text: "view_gain reaches 90 % target recall sooner than nbvp and fuel (new worlds)"
    kind: best
    metric: target_recall_10cm
    time_to: 90
    worlds: [office, warehouse, pillar_hall]
    a: view_gain
    against: [nbvp, fuel]
  - text: "view_gain has the highest target F-score@0.05 at 120 s of every strategy (new worlds)"
    kind: best
    metric: target_fscore_5cm
    at: 120
    worlds: [office, warehouse, pillar_hall]
    a: view_gain
    against: [predefined, random_walk, frontier, frontier_random, nbvp, fuel]
  - text: "view_gain reaches 90 % target recall sooner than nbvp and fuel (paper rooms)"
    kind: best
    metric: target_recall_10cm
    time_to: 90
    worlds: [single_target, multiple_targets]
    a: view_gain
    against: [nbvp, fuel]
  # -- the paper's hypotheses
  - text: "predefined falls behind in complex worlds: the lowest mesh coverage at the end (new worlds)"
    kind: best
    direction: lower
    metric: mesh_coverage
    worlds: [office, warehouse, pillar_hall]
    a: predefined
    against: [random_walk, frontier, frontier_random]
  - text: "randomness helps in an open room: frontier_random beats frontier on mesh coverage at 120 s (single_target)"
    kind: beats
    metric: mesh_coverage
    at: 120
    world: single_target
    a: frontier_random
    b: frontier
  # -- held-out worlds: does a lead generalise? (the same claims, in worlds nobody tuned on)
  - text: "fuel reaches 90 % target recall sooner than nbvp (held-out worlds)"
    kind: best
    metric: target_recall_10cm
    time_to: 90
    worlds: [atrium, car_park]
    a: fuel
    against: [nbvp]
  - text: "fuel reaches 90 % target recall sooner than every paper strategy (held-out worlds)"
    kind: best
    metric: target_recall_10cm
    time_to: 90
    worlds: [atrium, car_park]
    a: fuel
    against: [predefined, random_walk, frontier, frontier_random]
  - text: "view_gain reaches 90 % target recall sooner than nbvp and fuel (held-out worlds)"
    kind: best
    metric: target_recall_10cm
    time_to: 90
    worlds: [atrium, car_park]
    a: view_gain
    against: [nbvp, fuel]
  - text: "view_gain has the highest target F-score@0.05 at 120 s of every strategy (held-out worlds)"
    kind: best
    metric: target_fscore_5cm
    at: 120
    worlds: [atrium, car_park]
    a: view_gain
    against: [predefined, random_walk, frontier, frontier_random, nbvp, fuel]
  - text: "predefined falls behind in complex worlds: the lowest mesh coverage at the end (held-out worlds)"
    kind: best
    direction: lower
    metric: mesh_coverage
    worlds: [atrium, car_park]
    a: predefined
    against: [random_walk, frontier, frontier_random]
