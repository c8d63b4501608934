# Source: the Stanford (Scheinman) arm, the Robotics Toolbox `Stanford` model
# (petercorke/robotics-toolbox-python, roboticstoolbox/models/DH/Stanford.py). The toolbox cites
# kinematics from Stanford AIM-177 ("Modelling, Trajectory calculation and Servoing of a computer
# controlled arm", Fig. 2.3) and dynamics from R. P. Paul, "Robot Manipulators: Mathematics,
# Programming and Control", 1981, Tables 6.5 and 6.6.
# Standard DH (A = Rz(theta) Tz(d) Tx(a) Rx(alpha)); joints RRPRRR, joint 3 prismatic with the
# constant theta3 = -pi/2 and the variable d3 (offset 0, as in the toolbox; its limits are
# 12 in to 50 in, not modelled here).
# Taken as listed: DH d, a, alpha, theta; masses m; centres of mass r (in the link's DH frame);
# inertia I about the centre of mass (toolbox [Ixx, Iyy, Izz]; products zero).
# Left out: armature inertia Jm, gear ratios G (all 1), joint limits.
# The Python model differs from MATLAB's models/mdl_stanford.m in two kinematic entries: Python
# has a3 = 0.0203 and d6 = 0, MATLAB has a3 = 0 and d6 = 0.263. This file follows Python.
# Caution, kept as published: the centres of mass of links 2, 3 and 6 (|r| = 1.054, 6.447,
# 1.554 m) are far larger than the arm itself and look like a units slip in the source tables;
# they are the toolbox's numbers, not verified physically.
# Triangle inequality of principal moments: link 5 (I = [0.003, 0.0004, 0]: 0.003 > 0.0004 + 0)
# breaks it and carries check_triangle_inequality: false. Link 4 (I = [0.002, 0.001, 0.001])
# meets it with equality (0.002 = 0.001 + 0.001). The others satisfy it.
# Units: SI (m, rad, kg, kg m^2, m/s^2).
name: stanford
gravity: [0, 0, -9.81]
links:
  - name: link1
    joint: revolute
    dh: { a: 0, alpha: "-pi/2", d: 0.412 }
    mass: 9.29
    com: [0, 0.0175, -0.1105]
    inertia: { ixx: 0.276, iyy: 0.255, izz: 0.071 }
  - name: link2
    joint: revolute
    dh: { a: 0, alpha: pi/2, d: 0.154 }
    mass: 5.01
    com: [0, -1.054, 0]
    inertia: { ixx: 0.108, iyy: 0.018, izz: 0.100 }
  - name: link3
    joint: prismatic
    dh: { a: 0.0203, alpha: 0, theta: "-pi/2" }
    mass: 4.25
    com: [0, 0, -6.447]
    inertia: { ixx: 2.51, iyy: 2.51, izz: 0.006 }
  - name: link4
    joint: revolute
    dh: { a: 0, alpha: "-pi/2", d: 0 }
    mass: 1.08
    com: [0, 0.092, -0.054]
    inertia: { ixx: 0.002, iyy: 0.001, izz: 0.001 }
  - name: link5
    joint: revolute
    dh: { a: 0, alpha: pi/2, d: 0 }
    mass: 0.630
    com: [0, 0.566, 0.003]
    inertia: { ixx: 0.003, iyy: 0.0004, izz: 0 }
    # published inertia [0.003, 0.0004, 0] breaks the triangle inequality (0.003 > 0.0004 + 0); kept as published
    check_triangle_inequality: false
  - name: link6
    joint: revolute
    dh: { a: 0, alpha: 0, d: 0 }
    mass: 0.51
    com: [0, 0, 1.554]
    inertia: { ixx: 0.013, iyy: 0.013, izz: 0.0003 }
