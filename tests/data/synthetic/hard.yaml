# A synthetic robot with what the bundled ones lack (issue 10): modified DH with a prismatic
# joint, non-zero offsets, general origins with negative and oblique axes, a prismatic joint on
# an oblique axis, full products of inertia, gravity off the z axis. Values are made up but
# physical (every inertia positive definite and obeying the triangle inequality).
name: hard
gravity: [1.2, -3.4, -8.9]
links:
  - name: base_turn
    joint: revolute
    mdh: { a: 0, alpha: 0, d: 0.3, theta: q }
    offset: 0.4
    mass: 4.0
    com: [0.01, -0.02, -0.1]
    inertia: { ixx: 0.05, iyy: 0.06, izz: 0.04, ixy: 0.004, ixz: -0.003, iyz: 0.002 }
  - name: lift
    joint: prismatic
    mdh: { a: 0.1, alpha: -1.5707963267948966, d: q, theta: 0.2 }
    offset: 0.15
    mass: 2.5
    com: [0.0, 0.03, 0.05]
    inertia: { ixx: 0.02, iyy: 0.025, izz: 0.015, ixy: -0.002, ixz: 0.001, iyz: 0.0015 }
  - name: shoulder
    joint: revolute
    origin: { xyz: [0.05, 0.12, 0.2], rpy: [0.3, -0.2, 0.7] }
    axis: [0, -0.6, 0.8]
    offset: -0.25
    mass: 2.0
    com: [0.15, 0.01, -0.02]
    inertia: { ixx: 0.01, iyy: 0.03, izz: 0.028, ixy: 0.001, ixz: 0.002, iyz: -0.001 }
  - name: elbow
    joint: revolute
    origin: { xyz: [0.3, 0.0, 0.0], rpy: [0, 0, 0] }
    axis: [0, 0, -1]
    mass: 1.5
    com: [0.12, -0.01, 0.0]
    inertia: { ixx: 0.006, iyy: 0.02, izz: 0.019, ixy: 0.0008, ixz: 0.0004, iyz: 0.0003 }
  - name: slide
    joint: prismatic
    origin: { xyz: [0.25, 0.02, -0.01], rpy: [0.1, 0.2, -0.3] }
    axis: [0.48, 0.6, 0.64]
    offset: 0.05
    mass: 0.8
    com: [0.02, 0.0, 0.04]
    inertia: { ixx: 0.002, iyy: 0.0025, izz: 0.003, ixy: 0.0002, ixz: -0.0001, iyz: 0.0001 }
  - name: wrist
    joint: revolute
    origin: { xyz: [0.0, 0.0, 0.08], rpy: [1.5707963267948966, 0, 0] }
    axis: [-1, 0, 0]
    mass: 0.4
    com: [0.0, 0.01, 0.03]
    inertia: { ixx: 0.0008, iyy: 0.0009, izz: 0.0005, ixy: 0.00005, ixz: 0.00002, iyz: -0.00003 }
