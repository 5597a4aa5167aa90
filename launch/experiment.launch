<!-- One trial (docs/design.md): sim, mapping and planning, lock-stepped, ended by experiment_monitor.
     roslaunch uav_explorer experiment.launch world:=single_target strategy:=frontier_random seed:=0
       duration:=570 out:=results/single_target/frontier_random/0 -->
<launch>
  <arg name="world" default="single_target" doc="a name in config/worlds or a path to a world YAML"/>
  <arg name="strategy" default="frontier_random" doc="a registered strategy (the parameter table of docs/nodes.md lists their blocks) or module:Class"/>
  <arg name="nbv_params" default="" doc="a YAML file of nbv_planner parameters loaded over config/nbv_planner.yaml (say a strategy's block); relative to where roslaunch was typed"/>
  <arg name="brake" default="auto" doc="the settings for cluttered worlds: the controller hovers before a turn-back near an obstacle (config/controller_brake.yaml), Unknown Cells beside Occupied ones keep the planner away (config/occupancy_grid_brake.yaml) and a frontier arrived at counts as visited (config/nbv_planner_brake.yaml). auto: as the world file's `cluttered` says (the paper's rooms: the paper's law, as docs/reproduction was recorded; the worlds with obstacles: these settings); true or false override it"/>
  <arg name="seed" default="0"/>
  <arg name="duration" default="570" doc="[s] of sim time"/>
  <arg name="out" default="results/trial" doc="the trial directory"/>
  <arg name="overwrite" default="false" doc="replace a complete trial in out"/>
  <arg name="gui" default="false"/>
  <arg name="rviz" default="false"/>
  <arg name="record" default="false" doc="write run.bag in out"/>
  <arg name="real_time_factor" default="0"/>
  <arg name="sealed" default="true" doc="every node lets in only what the trial's own nodes publish (ROS gives each message its sender); false lets your own nodes publish into the trial. Messages with NaN or inf where a number must be finite, or with a zero, future or old stamp, are dropped either way (docs/faults.md)"/>
  <arg name="ns" default="" doc="run the whole trial under /NAME: its topics, services and parameters, and its frames NAME/base_link and NAME/laser0_frame (tf_prefix); /clock, /tf, /tf_static and /rosout stay global"/>
  <!-- nodes run in ROS_HOME: a relative `out` means relative to where roslaunch was typed -->
  <arg name="out_dir" value="$(eval arg('out') if arg('out').startswith('/') else env('PWD') + '/' + arg('out'))"/>
  <arg name="nbv_file" value="$(eval '' if not arg('nbv_params') else arg('nbv_params') if arg('nbv_params').startswith('/') else env('PWD') + '/' + arg('nbv_params'))"/>

  <!-- what the bag records under, and the group every node runs in ('/': no namespace) -->
  <arg name="topics" value="$(eval '/' + arg('ns').strip('/') + '/' if arg('ns') else '/')"/>

  <group ns="$(eval arg('ns') or '/')">
  <param if="$(eval arg('ns') != '')" name="tf_prefix" value="$(arg ns)"/>
  <param name="sealed" value="$(arg sealed)"/>
  <include file="$(find uav_explorer)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="gui" value="$(arg gui)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="duration" value="$(arg duration)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="wait_for" value="[laser_to_cloud, octomap_server, occupancy_grid, nbv_planner, controller, experiment_monitor]"/>
  </include>
  <include file="$(find uav_explorer)/launch/mapping.launch">
    <arg name="world" value="$(arg world)"/>
    <!-- a bag holds a full map every 30 s of sim time (and the last), not every second -->
    <arg name="marker_period" value="$(eval 30.0 if str(arg('record')).lower() in ('true', '1') else 1.0)"/>
    <arg name="brake" value="$(arg brake)"/>
  </include>
  <include file="$(find uav_explorer)/launch/planning.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="strategy" value="$(arg strategy)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="brake" value="$(arg brake)"/>
    <arg name="nbv_params" value="$(arg nbv_file)"/>
  </include>

  <node pkg="uav_explorer" type="experiment_monitor" name="experiment_monitor" required="true" output="screen">
    <param name="world" value="$(arg world)"/>
    <param name="brake" value="$(arg brake)"/>
    <param name="strategy" value="$(arg strategy)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="duration" value="$(arg duration)"/>
    <param name="nbv_params" value="$(arg nbv_file)"/>
    <param name="out" value="$(arg out_dir)"/>
    <param name="overwrite" value="$(arg overwrite)"/>
  </node>

  <!-- Resolved names (rosbag stores a topic as it is given), compressed; no `cloud`: replay.launch
       rebuilds it from scan and /tf with laser_to_cloud. -->
  <node if="$(arg record)" pkg="rosbag" type="record" name="record" output="log"
        args="--lz4 -O $(arg out_dir)/run.bag $(arg topics)scan /tf /tf_static $(arg topics)ground_truth/state
              $(arg topics)occupied_cells_vis_array $(arg topics)region_markers $(arg topics)plan
              $(arg topics)coverage $(arg topics)collisions"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find uav_explorer)/rviz/experiment.rviz"/>
  </group>
</launch>
