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
  <!-- the OctoMap messages; Debian has none: packages/octomap_msgs of this repository, linked into src/ -->
  <depend>octomap_msgs</depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rosgraph</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>tf2_py</exec_depend>
  <!-- config/, urdf/ and the worlds are found through ROS_PACKAGE_PATH, also in an install space -->
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>rviz</exec_depend>
  <!-- the Python packages the code imports. requirements.txt pins the versions the results were made
       with (make setup installs them into a venv made with system site packages); where rosdep has a
       key it is named here, where it has none the pip package is named in a comment -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-skimage</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-pybullet-pip</exec_depend>
  <exec_depend>python3-trimesh-pip</exec_depend>
  <!-- the sweep's TLS certificates (uav_explorer.study.sweep.tls): a cluster that lets in only its own -->
  <exec_depend>python3-cryptography</exec_depend>
  <!-- pip: octomap-python (module octomap): the OctoMap library's Python binding; no rosdep key -->
  <!-- pip: dask (module dask): a sweep's trials as tasks; no rosdep key -->
  <!-- pip: distributed (module distributed): the sweep's cluster; no rosdep key -->
  <!-- pip: elkai (module elkai): LKH, the solver of fuel's tour through the frontier clusters; no rosdep key -->
  <!-- octomap-tools (Debian): bt2vrml, convert_octree, compare_octrees read the saved maps -->
  <exec_depend>liboctomap-dev</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>python3-pytest</test_depend>
  <!-- the replay test screenshots rviz under a virtual display -->
  <test_depend>xvfb</test_depend>
  <test_depend>imagemagick</test_depend>

  <export>
    <architecture_independent/>
  </export>
</package>
