<?xml version="1.0"?>
<robot name="base_flaw">
  <link name="base">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="3e-6"/>
    </inertial>
  </link>
  <link name="antenna">
    <inertial>
      <mass value="0.01"/>
      <inertia ixx="1e-6" ixy="5e-6" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>
  <joint name="antenna_joint" type="fixed">
    <parent link="base"/>
    <child link="antenna"/>
    <origin xyz="0.1 0 0.05"/>
  </joint>
  <link name="a">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="1.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/>
    </inertial>
  </link>
  <link name="b">
    <inertial>
      <origin xyz="0.2 0.05 0"/>
      <mass value="1"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.008"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="a"/>
    <origin xyz="0 0 0.3"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0 0 0.2" rpy="0.1 0.2 0.3"/>
    <axis xyz="1 0 0"/>
  </joint>
</robot>
