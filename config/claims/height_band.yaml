# The confirmatory test of view_gain's height band, pre-registered: written and committed with the new
# default (a 0.5 m plane below view_gain's other candidate heights, ViewGain.LOW_PLANE) BEFORE any of
# its trials ran. The plane was chosen after the view_gain study and tested on the seeds it was chosen
# on (paper rooms 0-9, pillar_hall and office 0-4: docs/studies.md); this test runs fresh seeds 10-14
# of view_gain in all five worlds, against the paper strategies' kept trials (seeds 0-9):
#
#   make sweep ARGS='--worlds single_target multiple_targets office warehouse pillar_hall
#                    --strategies view_gain --first-seed 10 --seeds 5 --duration 570 --jobs 2
#                    --out results/height_band_confirmatory'
#   python -m uav_explorer.study.report results/height_band_confirmatory --with <paper strategies' records>
#       --with-strategies predefined random_walk frontier frontier_random --claims config/claims/height_band.yaml
#
# Each claim is judged one-sided at alpha 0.05 after a Holm-Bonferroni correction over every claim of
# this file (family: this file), and reported with its effect and 95 % interval. Decision rule, fixed
# here: the 0.5 m plane stays view_gain's default if claims 1-4 (the reasons it was chosen) all hold
# after the correction; otherwise the default goes back to the planes of before and the README says so.
# Claims 5-6 are reported, not part of the rule.
family: height_band
claims:
  # 1. the stalls that motivated the plane: the paper rooms reach 90 % recall sooner than the frontier
  #    strategies and predefined (the variant study: holds in both rooms on seeds 0-9)
  - text: "view_gain reaches 90 % target recall sooner than frontier, frontier_random and predefined (single_target)"
    kind: best
    metric: target_recall_10cm
    time_to: 90
    worlds: [single_target]
    a: view_gain
    against: [predefined, frontier, frontier_random]
  - text: "view_gain reaches 90 % target recall sooner than every paper strategy (multiple_targets)"
    kind: best
    metric: target_recall_10cm
    time_to: 90
    worlds: [multiple_targets]
    a: view_gain
    against: [predefined, random_walk, frontier, frontier_random]
  # 2. the new-world study's one miss: random_walk in pillar_hall at 120 s
  - text: "view_gain beats random_walk and frontier_random on target recall at 120 s (pillar_hall)"
    kind: best
    metric: target_recall_10cm
    at: 120
    worlds: [pillar_hall]
    a: view_gain
    against: [random_walk, frontier_random]
  # 3. the office, where no strategy reached 90 % before the plane
  - text: "view_gain reaches 90 % target recall sooner than every paper strategy (office)"
    kind: best
    metric: target_recall_10cm
    time_to: 90
    worlds: [office]
    a: view_gain
    against: [predefined, random_walk, frontier, frontier_random]
  # 4. what the plane must not cost: the warehouse, where the default held every comparison
  - text: "view_gain reaches 90 % target recall sooner than every paper strategy (warehouse)"
    kind: best
    metric: target_recall_10cm
    time_to: 90
    worlds: [warehouse]
    a: view_gain
    against: [predefined, random_walk, frontier, frontier_random]
  # 5-6. reported, not part of the decision
  - text: "view_gain has the highest target F-score@0.05 at 120 s (every world)"
    kind: best
    metric: target_fscore_5cm
    at: 120
    worlds: [single_target, multiple_targets, office, warehouse, pillar_hall]
    a: view_gain
    against: [predefined, random_walk, frontier, frontier_random]
  - text: "view_gain reaches 90 % target recall sooner than random_walk (single_target)"
    kind: beats
    metric: target_recall_10cm
    time_to: 90
    world: single_target
    a: view_gain
    b: random_walk
