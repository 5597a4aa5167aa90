# view_gain_low_plane_5m.yaml's variant for the office (3 m high), a study of its own:
#   make sweep ARGS='--worlds office --strategies view_gain --seeds 5 --duration 570 --jobs 2
#                    --brake --nbv-params config/variants/view_gain_low_plane_3m.yaml --out DIR'
# The default planes there are 1 and 2 m, and its ducks stand on the floor: `breakdown` of the first
# run's office/view_gain/0 had 38 % of the target samples under 0.2 m seen, 88-100 % above 0.8 m.
# With a 0.5 m plane every view_gain comparison in pillar_hall held (docs/pillar_hall_view_gain_low/STUDY.md);
# this runs the same test in the office before the default changes. The same planes and one at 0.5 m.
view_gain:
  heights: [0.5, 1.0, 2.0]             # [m] above the floor
