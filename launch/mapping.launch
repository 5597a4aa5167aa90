<!-- Mapping (docs/nodes.md): octomap_server and the two-level occupancy grid, both fed by
     laser_to_cloud's cloud and both lock-stepped with the sim (they acknowledge on `processed`). -->
<launch>
  <arg name="world" default="single_target"/>
  <arg name="rviz" default="false"/>
  <arg name="marker_period" default="1.0" doc="[s] of sim time between full map markers (occupied_cells_vis_array)"/>
  <arg name="brake" default="auto" doc="the cluttered-world settings (config/occupancy_grid_brake.yaml: Unknown Cells beside Occupied ones keep the planner away): auto follows the world file's `cluttered`, true or false override it"/>

  <node pkg="uav_explorer" type="octomap_server" name="octomap_server" output="screen" required="true">
    <param name="world" value="$(arg world)"/>  <!-- its bounds become the update box -->
    <param name="marker_period" value="$(arg marker_period)"/>
    <remap from="cloud_in" to="cloud"/>
  </node>

  <node pkg="uav_explorer" type="occupancy_grid" name="occupancy_grid" output="screen" required="true">
    <param name="world" value="$(arg world)"/>
    <param name="brake" value="$(arg brake)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find uav_explorer)/rviz/mapping.rviz"/>
</launch>
