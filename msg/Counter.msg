# A running count stamped with the sim time it was reached at (e.g. nbv_planner's `replans`).
Header header
uint32 count
