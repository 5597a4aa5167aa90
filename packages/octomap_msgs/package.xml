<?xml version="1.0"?>
<package format="3">
  <name>octomap_msgs</name>
  <version>0.3.5</version>
  <description>
    The OctoMap messages and services of octomap_msgs 0.3 (Octomap, OctomapWithPose, GetOctomap,
    BoundingBoxQuery) with the same definitions, so the same MD5 sums on the wire, for a system that
    has no octomap_msgs package (Debian's ROS 1). Built by uav_explorer's `make setup` only when none
    is found; messages only (no C++ conversions header).
  </description>
  <maintainer email="maintainers@uav-explorer.invalid">uav_explorer maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
