# An OctoMap octree, serialised (the definition of octomap_msgs/Octomap, field for field).
Header header

# true: the binary tree of a .bt file (free or occupied only); false: the full tree of an .ot file
bool binary

# the tree's class ("OcTree")
string id

# [m] edge of the smallest voxels
float64 resolution

# the tree's data stream (octomap's writeBinaryData / writeData, without a file header)
int8[] data
