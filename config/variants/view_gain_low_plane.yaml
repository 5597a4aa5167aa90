# A parameter variant of view_gain for the paper rooms, a study of its own:
#   make sweep ARGS='--worlds single_target multiple_targets --strategies view_gain --seeds 10
#                    --duration 570 --jobs 2 --nbv-params config/variants/view_gain_low_plane.yaml --out DIR'
# In the paper rooms (5 m bounds) the default planes are every metre from 1 m: 1, 2, 3, 4 m. The
# duck stands on the floor, and a 2-D scan plane at 1 m or above never sees its base: `breakdown` of
# single_target/view_gain/0 has 57 % of the samples under 0.2 m seen and every band from 0.4 m up
# 100 %, and four of ten seeds stall below 90 % target completeness (README, "view_gain in the paper
# rooms"). A 0.5 m plane is the test of that explanation: the same planes and one below them.
# Not the default: it would change view_gain's choices in every world, whose studies ran without it.
view_gain:
  heights: [0.5, 1.0, 2.0, 3.0, 4.0]   # [m] above the floor
