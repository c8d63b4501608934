# Source: Franka Emika Panda, /work/shared/urdf/panda.urdf: franka_ros franka_description
# (panda.urdf.xacro), as shipped by example-robot-data 6.0.0; Apache-2.0 (see
# /work/shared/urdf/LICENSE-panda-Apache-2.0). Numbers taken as facts from that file.
# Arm joints panda_joint1..7 (revolute, axis z). Each link's `origin` is the URDF joint origin
# (xyz, rpy with R = Rz(yaw) Ry(pitch) Rx(roll)); +-1.5707963267948966 is written pi/2, -pi/2.
# Each link's mass, com (= URDF inertial origin xyz; every inertial rpy is 0, so the inertia axes
# are the link axes) and inertia ixx..iyz (URDF's ixy = -int xy dm, the format's ixy) as in the
# URDF. panda_link0 (the base) is fixed and not part of the chain. Joint limits, damping and
# friction are left out.
# Changed: link 7 is panda_link7 with the hand and both fingers merged rigidly into it:
#   bodies merged (all placements in the link-7 frame):
#   - panda_link7: m 0.735522, com (0.010517, -0.004252, 0.061597), inertia as in the URDF
#   - panda_link8: massless (fixed joint panda_joint8, xyz 0 0 0.107)
#   - panda_hand: m 0.73, via panda_joint8 then panda_hand_joint (rpy 0 0 -pi/4), i.e.
#     T = Tz(0.107) Rz(-pi/4); com R*(-0.01, 0, 0.03) + (0, 0, 0.107)
#     = (-0.00707106781187, 0.00707106781187, 0.137); inertia R diag(0.001, 0.0025, 0.0017) R^T
#     = [[0.00175, 0.00075, 0], [0.00075, 0.00175, 0], [0, 0, 0.0017]]
#   - panda_hand_tcp: massless
#   - panda_leftfinger, panda_rightfinger: m 0.015 each, at zero opening (prismatic finger joints
#     at q = 0, origin xyz 0 0 0.0584 in the hand frame): com (0, 0, 0.1654) each; inertia
#     diag(2.375e-06, 2.375e-06, 7.5e-07) rotated by R (unchanged, since ixx = iyy)
#   merged: m = sum m_i = 1.495522; c = sum m_i c_i / m; I = sum_i [R_i I_i R_i^T
#   + m_i (|d_i|^2 E - d_i d_i^T)], d_i = c_i - c (parallel-axis theorem), rounded to 12
#   significant digits; cross-checked against the second moments about the link-7 origin minus
#   m (|c|^2 E - c c^T). Principal moments of the merged tensor: 0.00648947, 0.01415495,
#   0.01666963 (positive definite, triangle inequality holds).
# Triangle inequality / positive definiteness checked for every link: all seven tensors are
# positive definite and satisfy the triangle inequality (tightest: link 2, principal moments
# 0.00273425, 0.02830011, 0.03103264, margin 1.7e-6 kg m^2).
# Units: SI (m, rad, kg, kg m^2, m/s^2).
name: panda
gravity: [0, 0, -9.81]
links:
  - name: panda_link1
    joint: revolute
    origin: { xyz: [0, 0, 0.333], rpy: [0, 0, 0] }
    axis: [0, 0, 1]
    mass: 4.970684
    com: [0.003875, 0.002081, -0.04762]
    inertia: { ixx: 0.70337, iyy: 0.70661, izz: 0.009117, ixy: -0.000139, ixz: 0.006772, iyz: 0.019169 }
  - name: panda_link2
    joint: revolute
    origin: { xyz: [0, 0, 0], rpy: ["-pi/2", 0, 0] }
    axis: [0, 0, 1]
    mass: 0.646926
    com: [-0.003141, -0.02872, 0.003495]
    inertia: { ixx: 0.007962, iyy: 0.02811, izz: 0.025995, ixy: -0.003925, ixz: 0.010254, iyz: 0.000704 }
  - name: panda_link3
    joint: revolute
    origin: { xyz: [0, -0.316, 0], rpy: [pi/2, 0, 0] }
    axis: [0, 0, 1]
    mass: 3.228604
    com: [2.7518e-02, 3.9252e-02, -6.6502e-02]
    inertia: { ixx: 0.037242, iyy: 0.036155, izz: 0.01083, ixy: -0.004761, ixz: -0.011396, iyz: -0.012805 }
  - name: panda_link4
    joint: revolute
    origin: { xyz: [0.0825, 0, 0], rpy: [pi/2, 0, 0] }
    axis: [0, 0, 1]
    mass: 3.587895
    com: [-5.317e-02, 1.04419e-01, 2.7454e-02]
    inertia: { ixx: 0.025853, iyy: 0.019552, izz: 0.028323, ixy: 0.007796, ixz: -0.001332, iyz: 0.008641 }
  - name: panda_link5
    joint: revolute
    origin: { xyz: [-0.0825, 0.384, 0], rpy: ["-pi/2", 0, 0] }
    axis: [0, 0, 1]
    mass: 1.225946
    com: [-1.1953e-02, 4.1065e-02, -3.8437e-02]
    inertia: { ixx: 0.035549, iyy: 0.029474, izz: 0.008627, ixy: -0.002117, ixz: -0.004037, iyz: 0.000229 }
  - name: panda_link6
    joint: revolute
    origin: { xyz: [0, 0, 0], rpy: [pi/2, 0, 0] }
    axis: [0, 0, 1]
    mass: 1.666555
    com: [6.0149e-02, -1.4117e-02, -1.0517e-02]
    inertia: { ixx: 0.001964, iyy: 0.004354, izz: 0.005433, ixy: 0.000109, ixz: -0.001158, iyz: 0.000341 }
  - name: panda_link7
    # panda_link7 + panda_hand + panda_leftfinger + panda_rightfinger (fingers closed), merged
    joint: revolute
    origin: { xyz: [0.088, 0, 0], rpy: [pi/2, 0, 0] }
    axis: [0, 0, 1]
    mass: 1.495522
    com: [0.00172087429763, 0.00136035441716, 0.100485281149]
    inertia: { ixx: 0.0165298537126, iyy: 0.0141072486422, izz: 0.00667695555664, ixy: 0.000394892297119, ixz: -0.000706695710615, iyz: -0.00105110532705 }
