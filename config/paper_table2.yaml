# What the sweep report (uav_explorer.report) compares a sweep with: Table II and the claims of
# "Autonomous 3D Reconstruction with UAVs".
#
# The paper's absolute Table II cell values are NOT available to us, so every cell below is null
# (shown as "n/a" in table.md, left empty in table.csv). Only the paper's three claims are known,
# with the differences it states. If you have the paper, fill the cells in and the report prints
# them next to the measured means; a cell may stay null.
#
# Units: cells are mean mesh coverage in percent (e.g. 87.5, not 0.875); differences are percentage
# points of mesh coverage. Metric, world and strategy names are those of summary.json.
table2:
  mesh_coverage:
    single_target:
      predefined: null
      random_walk: null
      frontier: null
      frontier_random: null
    multiple_targets:
      predefined: null
      random_walk: null
      frontier: null
      frontier_random: null

# Each claim is tested with a one-sided Welch t-test in the direction the paper states (p < 0.05).
#   kind: beats  -> mean(a) > mean(b) in `world`; difference_pp is the paper's mean(a) - mean(b).
#   kind: best   -> mean(a) > mean(s) for every s in `against`, in every one of `worlds`.
claims:
  - text: "frontier_random beats random_walk on mesh coverage (single_target)"
    kind: beats
    metric: mesh_coverage
    world: single_target
    a: frontier_random
    b: random_walk
    difference_pp: 11.13
  - text: "frontier beats random_walk on mesh coverage (multiple_targets)"
    kind: beats
    metric: mesh_coverage
    world: multiple_targets
    a: frontier
    b: random_walk
    difference_pp: 3.77
  - text: "predefined has the highest mean mesh coverage in both worlds"
    kind: best
    metric: mesh_coverage
    worlds: [single_target, multiple_targets]
    a: predefined
    against: [random_walk, frontier, frontier_random]
    difference_pp: null
