<?xml version="1.0"?>
<robot name="quirks" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <material name="grey"><color rgba="grey"/></material>
  <link name="base">
    <visual><geometry><mesh/></geometry></visual>
    <collision><geometry><box size="0.1 abc"/></geometry></collision>
  </link>
  <link name="a">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/>
    </inertial>
    <visual>
      <origin xyz="nope"/>
      <geometry><mesh scale="1 1"/></geometry>
      <material name="unknown-material"/>
    </visual>
    <collision><geometry><cylinder radius="-1"/></geometry></collision>
    <sensor name="s" type="camera"><nested><deeper/></nested></sensor>
  </link>
  <link name="b">
    <inertial>
      <origin xyz="0.2 0.05 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.008"/>
    </inertial>
    <visual><geometry><sphere/></geometry></visual>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="a"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="abc" velocity="" lower="1" upper="-1"/>
    <dynamics damping="x" friction="1 2"/>
    <safety_controller k_velocity="?"/>
    <calibration rising="nan"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0 0 0.2" rpy="0.1 0.2 0.3"/>
    <axis xyz="1 0 0"/>
    <limit/>
  </joint>
  <transmission name="t"><type>transmission_interface/SimpleTransmission</type><joint name="nowhere"/></transmission>
  <gazebo reference="a"><material>Gazebo/Grey</material><plugin filename="" name=""><x>1e999</x></plugin></gazebo>
  <unknown-element value="whatever"/>
</robot>
