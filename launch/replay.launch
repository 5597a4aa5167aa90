<!-- Watch a recorded trial again (a run.bag of experiment.launch record:=true) in rviz: the map,
     scans, plan, frontiers and the quadrotor's trail, on the bag's clock. Of uav_explorer's nodes only
     laser_to_cloud runs (cloud:=true): the bag leaves the cloud out, it is rebuilt from scan and /tf.
     roslaunch uav_explorer replay.launch bag:=results/trial/run.bag rate:=2 -->
<launch>
  <arg name="bag" doc="the run.bag to play (a relative path means relative to where roslaunch was typed)"/>
  <arg name="rate" default="1" doc="playback speed, a multiple of the recorded sim time"/>
  <arg name="start" default="0" doc="[s] into the bag to start at"/>
  <arg name="delay" default="3" doc="[s] of wall time between advertising and playing, for rviz to subscribe"/>
  <arg name="rviz" default="true"/>
  <arg name="cloud" default="true" doc="rebuild the cloud (not in the bag) from scan and /tf with laser_to_cloud"/>
  <arg name="ns" default="" doc="the namespace the trial ran under (experiment.launch ns:=): laser_to_cloud and rviz run in it"/>
  <!-- nodes run in ROS_HOME: a relative `bag` means relative to where roslaunch was typed -->
  <arg name="bag_path" value="$(eval arg('bag') if arg('bag').startswith('/') else env('PWD') + '/' + arg('bag'))"/>
  <!-- refused before anything starts, exit code 1: a missing file (roslaunch names it) or one that
       is not a rosbag (its first bytes are not the format's header) -->
  <arg name="bag_is_a_rosbag" value="$(eval 'true' if open(arg('bag_path'), 'rb').read(13) == b'#ROSBAG V2.0\n' else arg('bag_path') + ' is not a rosbag')"/>

  <group if="$(arg bag_is_a_rosbag)">
  <param name="/use_sim_time" value="true"/>

  <node pkg="rosbag" type="play" name="play" output="log"
        args="--clock -r $(arg rate) -s $(arg start) -d $(arg delay) $(arg bag_path)"/>
  <group ns="$(eval arg('ns') or '/')">
  <node if="$(arg cloud)" pkg="uav_explorer" type="laser_to_cloud" name="laser_to_cloud" output="log">
    <param name="lockstep" value="false"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find uav_explorer)/rviz/replay.rviz"/>
  </group>
  </group>
</launch>
