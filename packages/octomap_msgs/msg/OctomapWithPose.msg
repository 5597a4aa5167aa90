# An OctoMap with the pose of its origin (the definition of octomap_msgs/OctomapWithPose).
Header header

# the octree's origin in the header's frame
geometry_msgs/Pose origin

# the octree
octomap_msgs/Octomap octomap
