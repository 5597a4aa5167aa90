# view_gain_low_plane_5m.yaml's variant for pillar_hall (4 m high), a study of its own:
#   make sweep ARGS='--worlds pillar_hall --strategies view_gain --seeds 5 --duration 570 --jobs 2
#                    --brake --nbv-params config/variants/view_gain_low_plane_4m.yaml --out DIR'
# The default planes there are 1, 2, 3 m, and its three ducks stand on the floor among the pillars:
# `breakdown` of pillar_hall/view_gain/1 at 120 s has 50 % of the target samples under 0.2 m seen,
# random_walk/1 (which flies at any height) 58 %, and those samples are most of what either missed.
# The same planes and one at 0.5 m.
view_gain:
  heights: [0.5, 1.0, 2.0, 3.0]        # [m] above the floor
