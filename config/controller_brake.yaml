# Loaded over config/controller.yaml in a cluttered world: one whose file says `cluttered: true` (or brake:=true).
# The controller hovers before a plan that turns it round at speed near an obstacle
# (controller.ReversalBrake). Without it, a turn-back beside a pillar carried the frame's corner
# into pillar_9 on pillar_hall/random_walk/0 (docs/new_worlds/STUDY.md).
brake_speed: 0.8             # [m/s]
# A sharp turn short of a reversal carries the frame sideways the same way: pillar_hall/predefined/3
# at t = 401 s turned 75 degrees at 1.23 m/s and slid 0.35 m across its new way into pillar_14's
# reach. The planner keeps Region centres 0.40 m from the boxes of occupied Cells (0.45-0.49 m from
# the pillars' faces in pillar_hall's gaps) and the frame's corner reaches 0.354 m, so a turn near
# an obstacle can take 0.05-0.1 m of sideways travel before the corner can touch; the larger brakes
# less often.
brake_sideways: 0.1          # [m]
