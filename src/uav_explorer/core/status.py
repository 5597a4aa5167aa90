"""The states of a Cell or Region and the flag bits of a Region grid, defined once.

uav_explorer/RegionGrid.msg carries the same values as its constants (a unit test holds them equal).
"""
UNKNOWN, FREE, OCCUPIED = 0, 1, 2
#: the state bits of a RegionGrid byte; the bits above are flags
STATUS_MASK = 3
FRONTIER, INFLATED = 4, 8
