# Converted by `dynsym convert` from the URDF ur5.urdf (robot `ur5`); see that file for the source
#   and license of the numbers.
# Serial chain from the root link `world` to the tip `wrist_3_link`: joints shoulder_pan_joint,
#   shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint.
# Rigid-body model: the <dynamics damping friction> of shoulder_pan_joint, shoulder_lift_joint,
#   elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint are not read (as Pinocchio's RNEA
#   ignores them; many are simulator-tuning values). Pass --urdf-friction to read them as viscous
#   and Coulomb friction.
# Immobile base (not part of the chain): world, base_link, base.
# link `world` has no <inertial>: it is massless
# Exact: link `upper_arm_link` rpy[1] = 1.57079632679 taken as π/2 (4.9e-12 rad off), decimal
#   rounding (within 1e-9 rad).
# Exact: link `wrist_1_link` rpy[1] = 1.57079632679 taken as π/2 (4.9e-12 rad off), decimal
#   rounding (within 1e-9 rad).
# Each link: its joint's origin (xyz, rpy as R = Rz(yaw) Ry(pitch) Rx(roll)) and unit axis; mass,
#   com and inertia (about the com, link axes) of everything rigidly attached to it. Gravity (0, 0,
#   -9.81) in the root link's frame; units SI.
name: ur5
gravity: [0, 0, -9.81]
links:
  - name: shoulder_link
    # URDF joint `shoulder_pan_joint` (revolute)
    joint: revolute
    origin: { xyz: [0, 0, 0.089159], rpy: [0, 0, 0] }
    axis: [0, 0, 1]
    mass: 3.7
    com: [0, 0, 0]
    inertia: { ixx: 0.010267495893, iyy: 0.010267495893, izz: 0.00666, ixy: 0, ixz: 0, iyz: 0 }
  - name: upper_arm_link
    # URDF joint `shoulder_lift_joint` (revolute)
    joint: revolute
    origin: { xyz: [0, 0.13585, 0], rpy: [0, "pi/2", 0] }
    axis: [0, 1, 0]
    mass: 8.393
    com: [0, 0, 0.28]
    inertia: { ixx: 0.22689067591, iyy: 0.22689067591, izz: 0.0151074, ixy: 0, ixz: 0, iyz: 0 }
  - name: forearm_link
    # URDF joint `elbow_joint` (revolute)
    joint: revolute
    origin: { xyz: [0, -0.1197, 0.425], rpy: [0, 0, 0] }
    axis: [0, 1, 0]
    mass: 2.275
    com: [0, 0, 0.25]
    inertia: { ixx: 0.049443313556, iyy: 0.049443313556, izz: 0.004095, ixy: 0, ixz: 0, iyz: 0 }
  - name: wrist_1_link
    # URDF joint `wrist_1_joint` (revolute)
    joint: revolute
    origin: { xyz: [0, 0, 0.39225], rpy: [0, "pi/2", 0] }
    axis: [0, 1, 0]
    mass: 1.219
    com: [0, 0, 0]
    inertia: { ixx: 0.111172755531, iyy: 0.111172755531, izz: 0.21942, ixy: 0, ixz: 0, iyz: 0 }
  - name: wrist_2_link
    # URDF joint `wrist_2_joint` (revolute)
    joint: revolute
    origin: { xyz: [0, 0.093, 0], rpy: [0, 0, 0] }
    axis: [0, 0, 1]
    mass: 1.219
    com: [0, 0, 0]
    inertia: { ixx: 0.111172755531, iyy: 0.111172755531, izz: 0.21942, ixy: 0, ixz: 0, iyz: 0 }
  - name: wrist_3_link
    # URDF joint `wrist_3_joint` (revolute)
    # merged rigidly: wrist_3_link, ee_link, tool0
    joint: revolute
    origin: { xyz: [0, 0, 0.09465], rpy: [0, 0, 0] }
    axis: [0, 1, 0]
    mass: 0.1879
    com: [0, 0, 0]
    inertia: { ixx: 0.0171364731454, iyy: 0.0171364731454, izz: 0.033822, ixy: 0, ixz: 0, iyz: 0 }
frames:
  - name: base_link
    link: base
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
  - name: ee_link
    link: wrist_3_link
    xyz: [0, 0.0823, 0]
    rpy: [0, 0, 1.57079632679]
  - name: base
    link: base
    xyz: [0, 0, 0]
    rpy: [0, 0, 3.1415926535895866]
  - name: tool0
    link: wrist_3_link
    xyz: [0, 0.0823, 0]
    rpy: [-1.57079632679, 0, 0]
  - name: world
    link: base
    xyz: [0, 0, 0]
    rpy: [0, 0, 0]
