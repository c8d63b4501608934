<?xml version="1.0"?>
<robot name="rounding">
  <link name="base"/>
  <link name="a">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="1.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.002000000002"/>
    </inertial>
  </link>
  <link name="b">
    <inertial>
      <origin xyz="0.2 0.05 0"/>
      <mass value="1"/>
      <inertia ixx="-2.2e-22" ixy="0" ixz="0" iyy="3e-6" iyz="0" izz="3e-6"/>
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
