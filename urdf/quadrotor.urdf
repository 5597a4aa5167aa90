<?xml version="1.0"?>
<!-- A hector_quadrotor-like airframe: 1.477 kg, hector's inertia, ~0.5 m across, on four short legs
     (base_link rests 0.2 m above the floor). The Hokuyo is mounted as on hector: 0.097 m below
     base_link, upside down (roll pi); the sim publishes that mount on /tf_static. -->
<robot name="quadrotor">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="1.477"/>
      <inertia ixx="0.01152" ixy="0" ixz="0" iyy="0.01152" iyz="0" izz="0.0218"/>
    </inertial>
    <visual>
      <geometry><box size="0.5 0.5 0.08"/></geometry>
      <material name="blue"><color rgba="0.2 0.3 0.8 1"/></material>
    </visual>
    <collision><geometry><box size="0.5 0.5 0.08"/></geometry></collision>
    <collision><origin xyz="0.15 0.15 -0.12"/><geometry><box size="0.03 0.03 0.16"/></geometry></collision>
    <collision><origin xyz="-0.15 0.15 -0.12"/><geometry><box size="0.03 0.03 0.16"/></geometry></collision>
    <collision><origin xyz="0.15 -0.15 -0.12"/><geometry><box size="0.03 0.03 0.16"/></geometry></collision>
    <collision><origin xyz="-0.15 -0.15 -0.12"/><geometry><box size="0.03 0.03 0.16"/></geometry></collision>
  </link>
</robot>
