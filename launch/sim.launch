<!-- The simulator and the scan-to-cloud conversion (docs/nodes.md): what hector_quadrotor's
     spawn + Gazebo gave the paper. -->
<launch>
  <arg name="world" default="single_target" doc="a name in config/worlds or a path to a world YAML"/>
  <arg name="gui" default="false" doc="open pybullet's window"/>
  <arg name="seed" default="0"/>
  <arg name="real_time_factor" default="0" doc="0 = as fast as the pipeline allows, 1 = wall-clock pace"/>
  <arg name="duration" default="0" doc="[s] sim time after which the sim stops (0 = never)"/>
  <arg name="wait_for" default="[]" doc="lock-step consumers, a YAML list of node names"/>
  <arg name="laser_to_cloud" default="true" doc="also start laser_to_cloud"/>
  <arg name="rviz" default="false"/>

  <param name="/use_sim_time" value="true"/>

  <node pkg="uav_explorer" type="sim" name="sim" required="true" output="screen">
    <param name="world" value="$(arg world)"/>
    <param name="gui" value="$(arg gui)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="duration" value="$(arg duration)"/>
    <rosparam param="wait_for" subst_value="true">$(arg wait_for)</rosparam>
  </node>

  <node if="$(arg laser_to_cloud)" pkg="uav_explorer" type="laser_to_cloud" name="laser_to_cloud" output="screen" required="true">
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find uav_explorer)/rviz/sim.rviz"/>
</launch>
