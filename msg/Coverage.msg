# Coverage of the map volume (docs/design.md, "Metrics"), published by occupancy_grid at >= 1 Hz sim time.
Header header
float64 mesh_coverage     # Regions not Unknown / all Regions in the bounds (the paper's Eq. 5), 0..1
float64 cell_coverage     # the same over Cells, 0..1
uint32 frontier_regions   # Free Regions next to Unknown ones
uint32 occupied_regions
uint32 free_regions
uint32 scans              # scans integrated so far
uint32 skipped_points     # points refused so far (NaN, out of bounds, ...)
