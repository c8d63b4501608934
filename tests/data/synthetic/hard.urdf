<?xml version="1.0"?>
<!-- A synthetic URDF with what the bundled ones lack (issue 10): non-unit and negative axes, an
     oblique prismatic joint, full products of inertia, a side branch whose joint is locked at a
     non-zero value (its mass carried rigidly), gravity the URDF default. Values made up, physical. -->
<robot name="hard_urdf">
  <link name="base"/>
  <link name="l1">
    <inertial><origin xyz="0.01 0.02 0.1" rpy="0.1 0 0.2"/><mass value="3"/>
      <inertia ixx="0.04" iyy="0.05" izz="0.03" ixy="0.002" ixz="-0.001" iyz="0.003"/></inertial>
  </link>
  <link name="l2">
    <inertial><origin xyz="0.15 0 0.02" rpy="0 0.3 0"/><mass value="2"/>
      <inertia ixx="0.01" iyy="0.03" izz="0.028" ixy="0.001" ixz="0.002" iyz="-0.001"/></inertial>
  </link>
  <link name="l3">
    <inertial><origin xyz="0.1 0.01 0" rpy="0 0 0"/><mass value="1.2"/>
      <inertia ixx="0.005" iyy="0.015" izz="0.014" ixy="0.0005" ixz="0.0003" iyz="0.0002"/></inertial>
  </link>
  <link name="l4">
    <inertial><origin xyz="0 0.02 0.03" rpy="0 0 0"/><mass value="0.6"/>
      <inertia ixx="0.001" iyy="0.0012" izz="0.0014" ixy="0.0001" ixz="-0.0001" iyz="0.00005"/></inertial>
  </link>
  <link name="side">
    <inertial><origin xyz="0.05 0 0" rpy="0 0 0"/><mass value="0.5"/>
      <inertia ixx="0.0005" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.2" rpy="0 0 0.3"/><axis xyz="0 0 -2"/>
    <limit effort="1" lower="-3" upper="3" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.05 0.1 0.3" rpy="0.4 -0.2 0.1"/><axis xyz="0 -3 4"/>
    <limit effort="1" lower="-3" upper="3" velocity="1"/>
  </joint>
  <joint name="side_joint" type="revolute">
    <parent link="l2"/><child link="side"/>
    <origin xyz="0.1 0 0.05" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit effort="1" lower="-3" upper="3" velocity="1"/>
  </joint>
  <joint name="j3" type="prismatic">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0.3 0 0" rpy="0 0.1 0"/><axis xyz="1 1 1"/>
    <limit effort="1" lower="-1" upper="1" velocity="1"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="l3"/><child link="l4"/>
    <origin xyz="0.2 0.01 0" rpy="1.5707963267948966 0 0"/><axis xyz="-1 0 0"/>
    <limit effort="1" lower="-3" upper="3" velocity="1"/>
  </joint>
</robot>
