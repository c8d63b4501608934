# Fuzz regression (tests/fuzz): a point mass of 1e-320 kg: D is well conditioned but code generation called it singular and LaTeX overflowed.
# Source: the point-mass double pendulum of the lecture's first slide
# (seeds/000_60bea31a6f075fd1.txt); per /work/shared/MATH.md it is the planar RR case
# ac_i = a_i = l_i, Izz_i = 0.
# Standard DH (A = Rz(theta) Tz(d) Tx(a) Rx(alpha)), link frames at the distal ends, so each
# point mass sits at the origin of its link's frame (com [0, 0, 0]); no inertia tensor (point
# masses). Planar motion in the x-y plane, gravity along -y. Parameters are symbolic; the values
# below are defaults only. Units: SI (kg, m, m/s^2, rad).
name: double_pendulum
parameters:
  m1: 1.0
  m2: 1e-320
  l1: 0.0
  l2: 1.0
  g: 9.81
gravity: [0, "-g", 0]
links:
  - name: link1
    joint: revolute
    dh: { a: l1, alpha: 0, d: 0 }
    mass: m1
    com: [0, 0, 0]
  - name: link2
    joint: revolute
    dh: { a: l2, alpha: 0, d: 0 }
    mass: m2
    com: [0, 0, 0]
