<?xml version="1.0"?>
<robot name="published_flaw">
  <link name="base"/>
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
      <inertia ixx="6.617816e-4" ixy="0" ixz="0" iyy="6.793633e-4" iyz="0" izz="6.565310e-3"/>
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
