<?xml version="1.0"?>
<package format="3">
  <name>uav_explorer</name>
  <version>0.1.0</version>
  <description>
    Autonomous exploration for UAV 3-D reconstruction: a pybullet quadrotor with a 2-D LIDAR,
    an octomap_server-compatible OctoMap node, a two-level occupancy grid with frontiers,
    next-best-view strategies, A* and a P-controller, with lock-step (reproducible) simulation
    and ground-truth scoring of every map.
  </description>
  <maintainer email="maintainers@uav-explorer.invalid">uav_explorer maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>

  <exec_depend>message_runtime</exec_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- config/, urdf/ and the worlds are found through ROS_PACKAGE_PATH, also in an install space -->
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>octomap</exec_depend>
  <exec_depend>rviz</exec_depend>
  <!-- numpy, scipy, opencv, pybullet, octomap-python, matplotlib come pinned from requirements.txt -->

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <!-- the replay test screenshots rviz under a virtual display -->
  <test_depend>xvfb</test_depend>
  <test_depend>imagemagick</test_depend>

  <export>
    <architecture_independent/>
  </export>
</package>
