# A parameter variant of view_gain for the worlds 5 m high (the paper rooms; the warehouse), a study
# of its own (view_gain_low_plane_4m.yaml: the same for pillar_hall):
#   make sweep ARGS='--worlds single_target multiple_targets --strategies view_gain --seeds 10
#                    --duration 570 --jobs 2 --nbv-params config/variants/view_gain_low_plane_5m.yaml --out DIR'
# In a 5 m world the default planes are every metre from 1 m: 1, 2, 3, 4 m. In the paper rooms the
# duck stands on the floor, and a 2-D scan plane at 1 m or above never sees its base: `breakdown` of
# single_target/view_gain/0 has 57 % of the samples under 0.2 m seen and every band from 0.4 m up
# 100 %, and four of ten seeds stall below 90 % target completeness (docs/paper_rooms_view_gain/STUDY.md).
# A 0.5 m plane is the test of that explanation: the same planes and one below them.
# It was the default while its pre-registered confirmatory test ran (config/claims/height_band.yaml);
# the office claim did not hold on fresh seeds, so by the test's rule it is a variant again
# (docs/height_band_confirmatory/STUDY.md). Not the default.
view_gain:
  heights: [0.5, 1.0, 2.0, 3.0, 4.0]   # [m] above the floor
