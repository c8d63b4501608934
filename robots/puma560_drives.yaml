# Source: Unimation PUMA 560 with its drives: the rigid-body model of `puma560.yaml` (see that
# file for the source of every link number), plus per joint the drive terms of the Robotics
# Toolbox's `Puma560` model (petercorke/robotics-toolbox-python, roboticstoolbox/models/DH/
# Puma560.py, as MATLAB mdl_puma560.m), from P. Corke and B. Armstrong-Helouvry, "A search for
# consensus among model parameters reported for the PUMA 560 robot", Proc. IEEE ICRA 1994.
# The toolbox gives them on the motor side: motor inertia Jm, gear ratio G, viscous friction B
# and Coulomb friction Tc = [Tc+, Tc-]. Changed: referred to the joint (link) side,
#   armature = Jm G^2,  viscous = B G^2,  coulomb = |G| (|Tc+| + |Tc-|) / 2
# (dynsym's Coulomb friction is symmetric: the mean of the two published magnitudes). Units: SI.
#   joint  Jm (kg m^2)  G         B (N m s/rad)  Tc+ / Tc- (N m)
#   1      200e-6       -62.6111  1.48e-3        0.395 / -0.435
#   2      200e-6       107.815   0.817e-3       0.126 / -0.071
#   3      200e-6       -53.7063  1.38e-3        0.132 / -0.105
#   4      33e-6        76.0364   71.2e-6        11.2e-3 / -16.9e-3
#   5      33e-6        71.923    82.6e-6        9.26e-3 / -14.5e-3
#   6      33e-6        76.686    36.7e-6        3.96e-3 / -10.5e-3
name: puma560_drives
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
    armature: 0.78403
    viscous: 5.80182
    coulomb: 25.9836
  - name: link2
    joint: revolute
    dh: { a: 0.4318, alpha: 0, d: 0 }
    mass: 17.4
    com: [-0.3638, 0.006, 0.2275]
    inertia: { ixx: 0.13, iyy: 0.524, izz: 0.539 }
    armature: 2.32481
    viscous: 9.49687
    coulomb: 10.6198
  - name: link3
    joint: revolute
    dh: { a: 0.0203, alpha: "-pi/2", d: 0.15005 }
    mass: 4.8
    com: [-0.0203, -0.0141, 0.070]
    inertia: { ixx: 0.066, iyy: 0.086, izz: 0.0125 }
    # published inertia breaks the triangle inequality (Iyy 0.086 > Ixx + Izz = 0.0785); kept as published
    check_triangle_inequality: false
    armature: 0.576873
    viscous: 3.98043
    coulomb: 6.3642
  - name: link4
    joint: revolute
    dh: { a: 0, alpha: pi/2, d: 0.4318 }
    mass: 0.82
    com: [0, 0.019, 0]
    inertia: { ixx: 1.8e-3, iyy: 1.3e-3, izz: 1.8e-3 }
    armature: 0.190791
    viscous: 0.411645
    coulomb: 1.06831
  - name: link5
    joint: revolute
    dh: { a: 0, alpha: "-pi/2", d: 0 }
    mass: 0.34
    com: [0, 0, 0]
    inertia: { ixx: 0.3e-3, iyy: 0.4e-3, izz: 0.3e-3 }
    armature: 0.170706
    viscous: 0.427283
    coulomb: 0.854445
  - name: link6
    joint: revolute
    dh: { a: 0, alpha: 0, d: 0 }
    mass: 0.09
    com: [0, 0, 0.032]
    inertia: { ixx: 0.15e-3, iyy: 0.15e-3, izz: 0.04e-3 }
    armature: 0.194065
    viscous: 0.215823
    coulomb: 0.55444
