# A torso turning about z with two arms on it (a kinematic tree: both shoulders name the torso
# as their `parent`), and a head on the base beside it. General origins, one prismatic joint,
# symbolic masses; written for the tree tests (tests/tests/suite/trees.rs). Units: SI.
name: two_arms
parameters:
  m_torso: 4.0
  m_arm: 1.5
  reach: 0.3
gravity: [0, 0, -9.81]
links:
  - name: torso
    joint: revolute
    origin: { xyz: [0, 0, 0.5], rpy: [0, 0, 0] }
    axis: [0, 0, 1]
    mass: m_torso
    com: [0, 0, 0.2]
    inertia: { ixx: 0.08, iyy: 0.07, izz: 0.03 }
  - name: left_shoulder
    parent: torso
    joint: revolute
    origin: { xyz: [0, 0.2, 0.35], rpy: ["pi/2", 0, 0] }
    axis: [0, 0, 1]
    mass: m_arm
    com: [0.15, 0, 0]
    inertia: { ixx: 0.002, iyy: 0.012, izz: 0.012, ixy: 0.0005 }
  - name: head
    parent: base
    joint: revolute
    origin: { xyz: [0.1, 0, 1.1], rpy: [0, 0, 0] }
    axis: [0, 1, 0]
    mass: 0.8
    com: [0.02, 0, 0.08]
    inertia: { ixx: 0.004, iyy: 0.004, izz: 0.003 }
  - name: left_elbow
    parent: left_shoulder
    joint: revolute
    origin: { xyz: [reach, 0, 0], rpy: [0, 0, 0.3] }
    axis: [0, 0.6, 0.8]
    mass: 1.0
    com: [0.12, 0, 0]
    inertia: { ixx: 0.001, iyy: 0.006, izz: 0.006 }
  - name: right_shoulder
    parent: torso
    joint: revolute
    origin: { xyz: [0, -0.2, 0.35], rpy: ["-pi/2", 0, 0] }
    axis: [0, 0, 1]
    mass: m_arm
    com: [0.15, 0, 0]
    inertia: { ixx: 0.002, iyy: 0.012, izz: 0.012 }
  - name: right_slide
    parent: right_shoulder
    joint: prismatic
    origin: { xyz: [reach, 0, 0], rpy: [0, 0.2, 0] }
    axis: [1, 0, 0]
    mass: 0.7
    com: [0.05, 0.01, 0]
    inertia: { ixx: 0.0005, iyy: 0.002, izz: 0.002 }
