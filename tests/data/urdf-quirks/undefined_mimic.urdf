<?xml version="1.0"?>
<robot name="undefined_mimic">
  <dynsym tip="b"/>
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
  <link name="finger">
    <inertial>
      <origin xyz="0 0 0.02"/>
      <mass value="0.05"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/>
    </inertial>
  </link>
  <joint name="finger_q2" type="revolute">
    <parent link="b"/>
    <child link="finger"/>
    <origin xyz="0.3 0 0"/>
    <axis xyz="0 1 0"/>
    <mimic joint="finger_q1" multiplier="1.5" offset="0.2"/>
  </joint>
</robot>
