# Converted by `dynsym convert` from the URDF iiwa14.urdf (robot `iiwa14`); see that file for the
#   source and license of the numbers.
# Serial chain from the root link `world` to the tip `iiwa_link_7`: joints iiwa_joint_1,
#   iiwa_joint_2, iiwa_joint_3, iiwa_joint_4, iiwa_joint_5, iiwa_joint_6, iiwa_joint_7.
# Rigid-body model: the <dynamics damping friction> of iiwa_joint_1, iiwa_joint_2, iiwa_joint_3,
#   iiwa_joint_4, iiwa_joint_5, iiwa_joint_6, iiwa_joint_7 are not read (as Pinocchio's RNEA ignores
#   them; many are simulator-tuning values). Pass --urdf-friction to read them as viscous and
#   Coulomb friction.
# Immobile base (not part of the chain): world, iiwa_link_0.
# link `world` has no <inertial>: it is massless
# link `iiwa_link_ee` has no <inertial>: it is massless
# link `iiwa_link_ee_kuka` has no <inertial>: it is massless
# Exact: link `iiwa_link_2` rpy[0] = 1.57079632679 taken as π/2 (4.9e-12 rad off), decimal rounding
#   (within 1e-9 rad).
# Exact: link `iiwa_link_2` rpy[2] = 3.14159265359 taken as π (2.1e-13 rad off), decimal rounding
#   (within 1e-9 rad).
# Exact: link `iiwa_link_3` rpy[0] = 1.57079632679 taken as π/2 (4.9e-12 rad off), decimal rounding
#   (within 1e-9 rad).
# Exact: link `iiwa_link_3` rpy[2] = 3.14159265359 taken as π (2.1e-13 rad off), decimal rounding
#   (within 1e-9 rad).
# Exact: link `iiwa_link_4` rpy[0] = 1.57079632679 taken as π/2 (4.9e-12 rad off), decimal rounding
#   (within 1e-9 rad).
# Exact: link `iiwa_link_5` rpy[0] = -1.57079632679 taken as -π/2 (4.9e-12 rad off), decimal
#   rounding (within 1e-9 rad).
# Exact: link `iiwa_link_5` rpy[1] = 3.14159265359 taken as π (2.1e-13 rad off), decimal rounding
#   (within 1e-9 rad).
# Exact: link `iiwa_link_6` rpy[0] = 1.57079632679 taken as π/2 (4.9e-12 rad off), decimal rounding
#   (within 1e-9 rad).
# Exact: link `iiwa_link_7` rpy[0] = -1.57079632679 taken as -π/2 (4.9e-12 rad off), decimal
#   rounding (within 1e-9 rad).
# Exact: link `iiwa_link_7` rpy[1] = 3.14159265359 taken as π (2.1e-13 rad off), decimal rounding
#   (within 1e-9 rad).
# Each link: its joint's origin (xyz, rpy as R = Rz(yaw) Ry(pitch) Rx(roll)) and unit axis; mass,
#   com and inertia (about the com, link axes) of everything rigidly attached to it. Gravity (0, 0,
#   -9.81) in the root link's frame; units SI.
name: iiwa14
gravity: [0, 0, -9.81]
links:
  - name: iiwa_link_1
    # URDF joint `iiwa_joint_1` (revolute)
    joint: revolute
    origin: { xyz: [0, 0, 0.1575], rpy: [0, 0, 0] }
    axis: [0, 0, 1]
    mass: 4
    com: [0, -0.03, 0.12]
    inertia: { ixx: 0.1, iyy: 0.09, izz: 0.02, ixy: 0, ixz: 0, iyz: 0 }
  - name: iiwa_link_2
    # URDF joint `iiwa_joint_2` (revolute)
    joint: revolute
    origin: { xyz: [0, 0, 0.2025], rpy: ["pi/2", 0, "pi"] }
    axis: [0, 0, 1]
    mass: 4
    com: [0.0003, 0.059, 0.042]
    inertia: { ixx: 0.05, iyy: 0.018, izz: 0.044, ixy: 0, ixz: 0, iyz: 0 }
  - name: iiwa_link_3
    # URDF joint `iiwa_joint_3` (revolute)
    joint: revolute
    origin: { xyz: [0, 0.2045, 0], rpy: ["pi/2", 0, "pi"] }
    axis: [0, 0, 1]
    mass: 3
    com: [0, 0.03, 0.13]
    inertia: { ixx: 0.08, iyy: 0.075, izz: 0.01, ixy: 0, ixz: 0, iyz: 0 }
  - name: iiwa_link_4
    # URDF joint `iiwa_joint_4` (revolute)
    joint: revolute
    origin: { xyz: [0, 0, 0.2155], rpy: ["pi/2", 0, 0] }
    axis: [0, 0, 1]
    mass: 2.7
    com: [0, 0.067, 0.034]
    inertia: { ixx: 0.03, iyy: 0.01, izz: 0.029, ixy: 0, ixz: 0, iyz: 0 }
  - name: iiwa_link_5
    # URDF joint `iiwa_joint_5` (revolute)
    joint: revolute
    origin: { xyz: [0, 0.1845, 0], rpy: ["-pi/2", "pi", 0] }
    axis: [0, 0, 1]
    mass: 1.7
    com: [0.0001, 0.021, 0.076]
    inertia: { ixx: 0.02, iyy: 0.018, izz: 0.005, ixy: 0, ixz: 0, iyz: 0 }
  - name: iiwa_link_6
    # URDF joint `iiwa_joint_6` (revolute)
    joint: revolute
    origin: { xyz: [0, 0, 0.2155], rpy: ["pi/2", 0, 0] }
    axis: [0, 0, 1]
    mass: 1.8
    com: [0, 0.0006, 0.0004]
    inertia: { ixx: 0.005, iyy: 0.0036, izz: 0.0047, ixy: 0, ixz: 0, iyz: 0 }
  - name: iiwa_link_7
    # URDF joint `iiwa_joint_7` (revolute)
    # merged rigidly: iiwa_link_7, iiwa_link_ee, iiwa_link_ee_kuka
    joint: revolute
    origin: { xyz: [0, 0.081, 0], rpy: ["-pi/2", "pi", 0] }
    axis: [0, 0, 1]
    mass: 0.3
    com: [0, 0, 0.02]
    inertia: { ixx: 0.001, iyy: 0.001, izz: 0.001, ixy: 0, ixz: 0, iyz: 0 }
frames:
  - name: world
    link: base
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
  - name: iiwa_link_0
    link: base
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
  - name: iiwa_link_ee
    link: iiwa_link_7
    xyz: [0, 0, 0.045]
    rpy: [0, -1.57079632679, 0]
  - name: iiwa_link_ee_kuka
    link: iiwa_link_7
    xyz: [0, 0, 0.045]
    rpy: [2.0682310711021444e-13, -2.0682310711021444e-13, 2.0682310711021444e-13]
