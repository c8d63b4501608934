# Fuzz regression (tests/fuzz): puma560 with a DH d of 1e155 m on link 6: loads, Newton-Euler torques are NaN (issue 8 row 1).
# Source: Unimation PUMA 560, the Robotics Toolbox `Puma560` model
# (petercorke/robotics-toolbox-python, roboticstoolbox/models/DH/Puma560.py; the same dynamic
# numbers as the MATLAB toolbox's models/mdl_puma560.m), whose kinematic and dynamic parameters
# come from P. Corke and B. Armstrong-Helouvry, "A search for consensus among model parameters
# reported for the PUMA 560 robot", Proc. IEEE ICRA, San Diego, 1994, pp. 1608-1613.
# Standard DH (A = Rz(theta) Tz(d) Tx(a) Rx(alpha)), the toolbox's convention; no joint offsets.
# Taken as listed: DH d, a, alpha; link masses m; centres of mass r (from the link's DH frame
# origin, in that frame, as the toolbox defines r); inertia I about the centre of mass (the
# toolbox's [Ixx, Iyy, Izz] entries; its products of inertia are all zero).
# Changed / left out: motor (armature) inertia Jm, gear ratios G, viscous friction B and Coulomb
# friction Tc are omitted (rigid-body dynamics only); joint limits are omitted.
# d1 = 26.45 in = 0.67183 m (mounting surface to shoulder axis) as in the current Python model;
# older Python versions used 0.672, and MATLAB mdl_puma560 uses d1 = 0 (no pedestal). d1 does not
# change the dynamics of a fixed-base arm.
# Link 1 has m = 0 (Armstrong found no value; it does not enter tau1 once the inertia is taken
# about the link frame) and I = [0, 0.35, 0]: only Iyy, the moment about joint 1's axis (y1 is
# the base z axis for alpha1 = pi/2), is meaningful.
# Triangle inequality of principal moments: link 1 (0.35 > 0 + 0) and link 3
# (Iyy = 0.086 > Ixx + Izz = 0.066 + 0.0125 = 0.0785) break it as published; both carry
# check_triangle_inequality: false. Links 2, 4, 5, 6 satisfy it.
# Units: SI (m, rad, kg, kg m^2, m/s^2).
name: puma560
gravity: [0, 0, -9.81]
links:
  - name: link1
    joint: revolute
    dh: { a: 0, alpha: pi/2, d: 0.67183 }
    mass: 0
    com: [0, 0, 0]
    inertia: { ixx: 0, iyy: 0.35, izz: 0 }
    # published inertia [0, 0.35, 0] breaks the triangle inequality (0.35 > 0 + 0); kept as published
    check_triangle_inequality: false
  - name: link2
    joint: revolute
    dh: { a: 0.4318, alpha: 0, d: 0 }
    mass: 17.4
    com: [-0.3638, 0.006, 0.2275]
    inertia: { ixx: 0.13, iyy: 0.524, izz: 0.539 }
  - name: link3
    joint: revolute
    dh: { a: 0.0203, alpha: "-pi/2", d: 0.15005 }
    mass: 4.8
    com: [-0.0203, -0.0141, 0.070]
    inertia: { ixx: 0.066, iyy: 0.086, izz: 0.0125 }
    # published inertia breaks the triangle inequality (Iyy 0.086 > Ixx + Izz = 0.0785); kept as published
    check_triangle_inequality: false
  - name: link4
    joint: revolute
    dh: { a: 0, alpha: pi/2, d: 0.4318 }
    mass: 0.82
    com: [0, 0.019, 0]
    inertia: { ixx: 1.8e-3, iyy: 1.3e-3, izz: 1.8e-3 }
  - name: link5
    joint: revolute
    dh: { a: 0, alpha: "-pi/2", d: 0 }
    mass: 0.34
    com: [0, 0, 0]
    inertia: { ixx: 0.3e-3, iyy: 0.4e-3, izz: 0.3e-3 }
  - name: link6
    joint: revolute
    dh: { a: 0, alpha: 0, d: 1e155 }
    mass: 0.09
    com: [0, 0, 0.032]
    inertia: { ixx: 0.15e-3, iyy: 0.15e-3, izz: 0.04e-3 }
