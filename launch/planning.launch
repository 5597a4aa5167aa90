<!-- Planning (docs/nodes.md): next-best view, A*, the P-controller. -->
<launch>
  <arg name="world" default="single_target"/>
  <arg name="strategy" default="frontier_random" doc="a registered strategy (the parameter table of docs/nodes.md lists their blocks) or module:Class"/>
  <arg name="seed" default="0"/>
  <arg name="nbv_params" default="" doc="a YAML file of nbv_planner parameters loaded over config/nbv_planner.yaml (say a strategy's block)"/>
  <arg name="brake" default="auto" doc="the cluttered-world settings (config/controller_brake.yaml: hover before a turn-back near an obstacle; config/nbv_planner_brake.yaml: a frontier arrived at is visited): auto follows the world file's `cluttered`, true or false override it"/>

  <node pkg="uav_explorer" type="astar_planner" name="astar_planner" output="screen" required="true">
  </node>

  <node pkg="uav_explorer" type="nbv_planner" name="nbv_planner" output="screen" required="true">
    <rosparam if="$(eval arg('nbv_params') != '')" command="load" file="$(arg nbv_params)"/>
    <param name="world" value="$(arg world)"/>
    <param name="brake" value="$(arg brake)"/>
    <param name="strategy" value="$(arg strategy)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>

  <node pkg="uav_explorer" type="controller" name="controller" output="screen" required="true">
    <param name="world" value="$(arg world)"/>
    <param name="brake" value="$(arg brake)"/>
  </node>
</launch>
