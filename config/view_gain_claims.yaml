# Claims of the view_gain study (issue 14), tested by the sweep report beside the paper's:
#
#   python -m uav_explorer.report DIR --claims config/view_gain_claims.yaml
#
# The format is that of config/paper_table2.yaml (kinds beats and best, a one-sided test, p < 0.05),
# with these keys besides:
#   at: T        the metric's coverage.csv value at sim time T [s] (linear between rows; a trial that
#                ends sooner has none), instead of summary.json's value at the end;
#   time_to: L   the sim time [s] at which the metric first reaches L [%]; a trial that never does is
#                censored at its end (a lower bound), and the cells are compared with the log-rank test;
#   direction:   higher (the default) or lower for values, sooner (the default) or later for time_to:
#                the way a is claimed to differ;
#   kind: gap    a's lead over b is larger in `world` than in `than_world` (a difference of the two
#                differences of means, Welch-Satterthwaite t-test).
#
# A claim across two sweeps (the new worlds, and the paper's rooms in docs/reproduction) reads the
# other with --with: python -m uav_explorer.report DIR --with docs/reproduction --claims FILE. The
# records of the paper's rooms predate the target_recall/target_fscore columns, so the claims on those
# rooms are "not testable" until the paper strategies are run there again.
claims:
  # The gain planner's claims (issue 14, "the study").
  - text: "view_gain reaches 90 % target recall sooner than every paper strategy (new worlds)"
    kind: best
    metric: target_recall_10cm
    time_to: 90
    worlds: [office, warehouse, pillar_hall]
    a: view_gain
    against: [predefined, random_walk, frontier, frontier_random]
  # The restatement the office needs: at 570 s no strategy reaches 90 % there (the best seed ends at
  # 0.83; what is left is low on the floor-standing ducks, under the lowest candidate plane), so the
  # claim above has no event in the office and cannot hold. 75 % is reached by most strategies' seeds.
  - text: "view_gain reaches 75 % target recall sooner than every paper strategy (office)"
    kind: best
    metric: target_recall_10cm
    time_to: 75
    worlds: [office]
    a: view_gain
    against: [predefined, random_walk, frontier, frontier_random]
  - text: "view_gain reaches 90 % target recall sooner than every paper strategy (warehouse, pillar_hall)"
    kind: best
    metric: target_recall_10cm
    time_to: 90
    worlds: [warehouse, pillar_hall]
    a: view_gain
    against: [predefined, random_walk, frontier, frontier_random]
  - text: "view_gain reaches 90 % target recall sooner than every paper strategy (paper rooms)"
    kind: best
    metric: target_recall_10cm
    time_to: 90
    worlds: [single_target, multiple_targets]
    a: view_gain
    against: [predefined, random_walk, frontier, frontier_random]
  # The same on the metric the paper rooms' records have (every 5 s since the reproduction), so view_gain's
  # trials there can be put beside the 80 records without running the paper strategies again.
  - text: "view_gain reaches 90 % target completeness sooner than every paper strategy (paper rooms)"
    kind: best
    metric: target_completeness
    time_to: 90
    worlds: [single_target, multiple_targets]
    a: view_gain
    against: [predefined, random_walk, frontier, frontier_random]
  - text: "view_gain has the highest target F-score@0.05 at 120 s (new worlds)"
    kind: best
    metric: target_fscore_5cm
    at: 120
    worlds: [office, warehouse, pillar_hall]
    a: view_gain
    against: [predefined, random_walk, frontier, frontier_random]
  - text: "view_gain has the highest target F-score@0.05 at 120 s (paper rooms)"
    kind: best
    metric: target_fscore_5cm
    at: 120
    worlds: [single_target, multiple_targets]
    a: view_gain
    against: [predefined, random_walk, frontier, frontier_random]
  # The issue's quality bar: ahead of the random strategies early, in every new world.
  - text: "view_gain beats random_walk and frontier_random on target recall at 60 s (new worlds)"
    kind: best
    metric: target_recall_10cm
    at: 60
    worlds: [office, warehouse, pillar_hall]
    a: view_gain
    against: [random_walk, frontier_random]
  - text: "view_gain beats random_walk and frontier_random on target recall at 120 s (new worlds)"
    kind: best
    metric: target_recall_10cm
    at: 120
    worlds: [office, warehouse, pillar_hall]
    a: view_gain
    against: [random_walk, frontier_random]
  # The paper's hypotheses. Its Table II has predefined with the highest mesh coverage in its two open
  # rooms; its discussion expects predefined paths to fall behind where the world is complex.
  - text: "predefined falls behind in complex worlds: the lowest mesh coverage at the end (new worlds)"
    kind: best
    direction: lower
    metric: mesh_coverage
    worlds: [office, warehouse, pillar_hall]
    a: predefined
    against: [random_walk, frontier, frontier_random]
  # Randomness (frontier_random against frontier) helps in an open room (the paper's single_target)
  # more than among walls (office) or pillars (pillar_hall), at 120 s, before both saturate.
  - text: "randomness helps more in an open room than in the office (mesh coverage at 120 s)"
    kind: gap
    metric: mesh_coverage
    at: 120
    world: single_target
    than_world: office
    a: frontier_random
    b: frontier
  - text: "randomness helps more in an open room than among pillars (mesh coverage at 120 s)"
    kind: gap
    metric: mesh_coverage
    at: 120
    world: single_target
    than_world: pillar_hall
    a: frontier_random
    b: frontier
