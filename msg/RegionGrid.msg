# The Region level of the two-level occupancy grid, for the planners (docs/nodes.md).
# Region (i, j, k) covers origin + [i, i+1) x [j, j+1) x [k, k+1) * resolution and lives at
# data[(i * ny + j) * nz + k] (C order, x slowest).
uint8 UNKNOWN = 0
uint8 FREE = 1
uint8 OCCUPIED = 2
uint8 STATUS_MASK = 3
uint8 FRONTIER = 4   # bit: a Free Region next to an Unknown one
uint8 INFLATED = 8   # bit: a Free Region whose centre is within radius + margin of an occupied Cell (not plannable)

Header header                 # stamp: the newest scan included; frame_id: the map frame
geometry_msgs/Point origin    # [m] min corner of Region (0, 0, 0)
float64 resolution            # [m] Region edge length
uint32 nx
uint32 ny
uint32 nz
uint8[] data                  # status | FRONTIER | INFLATED, nx * ny * nz entries
