# Source: kinematics of the Adept Cobra 600 SCARA, the Robotics Toolbox `Cobra600` model
# (petercorke/robotics-toolbox-python, roboticstoolbox/models/DH/Cobra600.py; the same as the
# MATLAB toolbox's models/mdl_cobra600.m): standard DH (A = Rz(theta) Tz(d) Tx(a) Rx(alpha)),
# joints RRPR, link 1 d = 0.387 a = 0.325; link 2 a = 0.275 alpha = pi; link 3 prismatic
# (limits 0 to 0.210 m, not modelled); link 4 plain revolute. No offsets.
# Joint axes (standard DH: joint i turns or slides about z_{i-1}): joints 1 and 2 about the
# vertical base z; alpha2 = pi flips z2 to point straight down, so the prismatic joint 3 slides
# along the vertical (downwards for q3 > 0) and joint 4 turns about the vertical too.
# Dynamics: the toolbox model has none (kinematics only), so the masses and inertias below are
# invented but physically consistent, uniform solid cylinders (mass m, radius r, length L, about
# the centre of mass: axial moment m r^2/2, transverse moments m (3 r^2 + L^2)/12):
#   link 1 (inner arm): m = 8 kg, r = 0.05 m, L = 0.325 m along x1, centre at mid-link
#     (com x = -a1/2 = -0.1625 in the distal frame): ixx = 0.01, iyy = izz = 0.0754166666667
#   link 2 (outer arm): m = 5 kg, r = 0.04 m, L = 0.275 m along x2, centre at mid-link
#     (com x = -a2/2 = -0.1375): ixx = 0.004, iyy = izz = 0.0335104166667
#   link 3 (quill): m = 1 kg, r = 0.0125 m, L = 0.35 m along z3, extending from the frame-3
#     origin upwards (-z3, since z3 points down), centre at z = -0.175:
#     izz = 7.8125e-05, ixx = iyy = 0.0102473958333
#   link 4 (tool flange): m = 0.5 kg, r = 0.03 m, L = 0.04 m along z4, hanging below the
#     frame-4 origin (+z4 is down), centre at z = 0.02: izz = 0.000225, ixx = iyy = 0.000179166666667
# Values rounded to 12 significant digits. All inertias satisfy the triangle inequality.
# Units: SI (m, rad, kg, kg m^2, m/s^2).
name: scara
gravity: [0, 0, -9.81]
links:
  - name: link1
    joint: revolute
    dh: { a: 0.325, alpha: 0, d: 0.387 }
    mass: 8.0
    com: [-0.1625, 0, 0]
    inertia: { ixx: 0.01, iyy: 0.0754166666667, izz: 0.0754166666667 }
  - name: link2
    joint: revolute
    dh: { a: 0.275, alpha: pi, d: 0 }
    mass: 5.0
    com: [-0.1375, 0, 0]
    inertia: { ixx: 0.004, iyy: 0.0335104166667, izz: 0.0335104166667 }
  - name: link3
    joint: prismatic
    dh: { a: 0, alpha: 0, theta: 0 }
    mass: 1.0
    com: [0, 0, -0.175]
    inertia: { ixx: 0.0102473958333, iyy: 0.0102473958333, izz: 7.8125e-05 }
  - name: link4
    joint: revolute
    dh: { a: 0, alpha: 0, d: 0 }
    mass: 0.5
    com: [0, 0, 0.02]
    inertia: { ixx: 0.000179166666667, iyy: 0.000179166666667, izz: 0.000225 }
