# Converted by `dynsym convert` from the URDF gen3.urdf (robot `GEN3_URDF_V12`); see that file for
#   the source and license of the numbers.
# Serial chain from the root link `base_link` to the tip `Bracelet_Link`: joints Actuator1,
#   Actuator2, Actuator3, Actuator4, Actuator5, Actuator6, Actuator7.
# link `EndEffector_Link` has no <inertial>: it is massless
# Kept as written: link `Shoulder_Link` rpy[0] = 3.1416 (7.3e-6 rad from π); `dynsym convert
#   --snap-angles` takes it as π.
# Kept as written: link `HalfArm1_Link` rpy[0] = 1.5708 (3.7e-6 rad from π/2); `dynsym convert
#   --snap-angles` takes it as π/2.
# Kept as written: link `HalfArm2_Link` rpy[0] = -1.5708 (3.7e-6 rad from -π/2); `dynsym convert
#   --snap-angles` takes it as -π/2.
# Kept as written: link `ForeArm_Link` rpy[0] = 1.5708 (3.7e-6 rad from π/2); `dynsym convert
#   --snap-angles` takes it as π/2.
# Kept as written: link `SphericalWrist1_Link` rpy[0] = -1.5708 (3.7e-6 rad from -π/2); `dynsym
#   convert --snap-angles` takes it as -π/2.
# Kept as written: link `SphericalWrist2_Link` rpy[0] = 1.5708 (3.7e-6 rad from π/2); `dynsym
#   convert --snap-angles` takes it as π/2.
# Kept as written: link `Bracelet_Link` rpy[0] = -1.5708 (3.7e-6 rad from -π/2); `dynsym convert
#   --snap-angles` takes it as -π/2.
# Each link: its joint's origin (xyz, rpy as R = Rz(yaw) Ry(pitch) Rx(roll)) and unit axis; mass,
#   com and inertia (about the com, link axes) of everything rigidly attached to it. Gravity (0, 0,
#   -9.81) in the root link's frame; units SI.
name: GEN3_URDF_V12
gravity: [0, 0, -9.81]
links:
  - name: Shoulder_Link
    # URDF joint `Actuator1` (continuous)
    joint: revolute
    origin: { xyz: [0, 0, 0.15643], rpy: [3.1416, 0, 0] }
    axis: [0, 0, 1]
    mass: 1.3773
    com: [-2.3e-5, -0.010364, -0.07336]
    inertia: { ixx: 0.00457, iyy: 0.004831, izz: 0.001409, ixy: 1e-6, ixz: 2e-6, iyz: 0.000448 }
  - name: HalfArm1_Link
    # URDF joint `Actuator2` (revolute)
    joint: revolute
    origin: { xyz: [0, 0.005375, -0.12838], rpy: [1.5708, 0, 0] }
    axis: [0, 0, 1]
    mass: 1.1636
    com: [-4.4e-5, -0.09958, -0.013278]
    inertia: { ixx: 0.011088, iyy: 0.001072, izz: 0.011255, ixy: 5e-6, ixz: 0, iyz: -0.000691 }
  - name: HalfArm2_Link
    # URDF joint `Actuator3` (continuous)
    joint: revolute
    origin: { xyz: [0, -0.21038, -0.006375], rpy: [-1.5708, 0, 0] }
    axis: [0, 0, 1]
    mass: 1.1636
    com: [-4.4e-5, -0.006641, -0.117892]
    inertia: { ixx: 0.010932, iyy: 0.011127, izz: 0.001043, ixy: 0, ixz: -7e-6, iyz: 0.000606 }
  - name: ForeArm_Link
    # URDF joint `Actuator4` (revolute)
    joint: revolute
    origin: { xyz: [0, 0.006375, -0.21038], rpy: [1.5708, 0, 0] }
    axis: [0, 0, 1]
    mass: 0.9302
    com: [-1.8e-5, -0.075478, -0.015006]
    inertia: { ixx: 0.008147, iyy: 0.000631, izz: 0.008316, ixy: -1e-6, ixz: 0, iyz: -0.0005 }
  - name: SphericalWrist1_Link
    # URDF joint `Actuator5` (continuous)
    joint: revolute
    origin: { xyz: [0, -0.20843, -0.006375], rpy: [-1.5708, 0, 0] }
    axis: [0, 0, 1]
    mass: 0.6781
    com: [1e-6, -0.009432, -0.063883]
    inertia: { ixx: 0.001596, iyy: 0.001607, izz: 0.000399, ixy: 0, ixz: 0, iyz: 0.000256 }
  - name: SphericalWrist2_Link
    # URDF joint `Actuator6` (revolute)
    joint: revolute
    origin: { xyz: [0, 0.00017505, -0.10593], rpy: [1.5708, 0, 0] }
    axis: [0, 0, 1]
    mass: 0.6781
    com: [1e-6, -0.045483, -0.00965]
    inertia: { ixx: 0.001641, iyy: 0.00041, izz: 0.001641, ixy: 0, ixz: 0, iyz: -0.000278 }
  - name: Bracelet_Link
    # URDF joint `Actuator7` (continuous)
    # merged rigidly: Bracelet_Link, EndEffector_Link
    joint: revolute
    origin: { xyz: [0, -0.10593, -0.00017505], rpy: [-1.5708, 0, 0] }
    axis: [0, 0, 1]
    mass: 0.5006
    com: [-0.000281, -0.011402, -0.029798]
    inertia: { ixx: 0.000587, iyy: 0.000369, izz: 0.000609, ixy: 3e-6, ixz: 3e-6, iyz: 0.000118 }
frames:
  - name: base_link
    link: base
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
  - name: EndEffector_Link
    link: Bracelet_Link
    xyz: [0, 0, -0.0615250000000001]
    rpy: [3.14159265358979, 1.09937075168372e-32, 0]
