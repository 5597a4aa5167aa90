# Loaded over config/occupancy_grid.yaml in a cluttered world: one whose file says `cluttered: true` (or brake:=true).
# Unknown Cells within surface_reach of an Occupied Cell count as occupied in the planning mask
# (mapping/grid.py): a surface seen in part goes on where the 2-D scan plane has not swept yet. Without it a
# goal 0.47 m from every mapped Cell of duck_on_table was 0.32 m from its unseen top, and a frame
# corner touched it after a braked turn-back (office, frontier_random, seed 2, t = 300 s;
# docs/new_worlds/STUDY.md). One Cell (0.1 m) would have kept that goal out by 0.05 m; two keep it out
# by 0.15 m and leave 99 % of the passable Regions of that map passable.
surface_reach: 0.2           # [m], whole Cells
# A Region is planned through only if the Cells the quadrotor's box takes at its centre have been seen: its
# footprint from the centre down to known_below under it, where the legs end (urdf/quadrotor.urdf: the legs'
# boxes reach 0.20 m under the frame's centre). A level 2-D scan never meets a horizontal top; a Region
# with such a top in its unseen lower Cells was Free, and paths came down onto the top (held-out worlds,
# 7 of 140 trials: docs/state_of_the_art_held_out/STUDY.md). Pre-registered as this overlay's default
# before its test ran: config/claims/collision_safety.yaml.
known_below: 0.2             # [m]
