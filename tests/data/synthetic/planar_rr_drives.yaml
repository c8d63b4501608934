# Synthetic: the planar RR of robots/planar_rr.yaml with armature, viscous and Coulomb friction
# as parameters (Ia1, Fv1, Fc1, ...), for the symbolic joint terms. The rest as in that file:
# the lecture's worked example (seeds/000_60bea31a6f075fd1.txt), as corrected in
# the project's MATH.md conventions ("The lecture's worked example, corrected: planar RR").
# Planar RR arm, standard DH (A = Rz(theta) Tz(d) Tx(a) Rx(alpha)), link frames at the distal ends.
# Link lengths a1, a2; centres of mass at distances ac1, ac2 from the proximal joint along each
# link's x axis, i.e. at x = ac_i - a_i in the distal DH frame; Izz1, Izz2 about the centres of
# mass. The arm moves in the x-y plane with gravity along -y. Parameters are symbolic; the values
# below are defaults only. Units: SI (kg, m, kg m^2, m/s^2, rad).
# Each link is a thin rod along its x axis: Ixx = 0 and Iyy = Izz (a physical tensor). The arm
# turns about z only, so Iyy never enters the dynamics; only Izz1 and Izz2 appear.
name: planar_rr_drives
parameters:
  m1: 1.0
  m2: 1.0
  a1: 1.0
  a2: 1.0
  ac1: 0.5
  ac2: 0.5
  Izz1: 0.1
  Izz2: 0.1
  g: 9.81
  Ia1: 0.05
  Ia2: 0.05
  Fv1: 0.2
  Fv2: 0.2
  Fc1: 0.3
  Fc2: 0.3
gravity: [0, "-g", 0]
links:
  - name: link1
    joint: revolute
    dh: { a: a1, alpha: 0, d: 0 }
    mass: m1
    com: [ac1 - a1, 0, 0]
    inertia: { iyy: Izz1, izz: Izz1 }
    armature: Ia1
    viscous: Fv1
    coulomb: Fc1
  - name: link2
    joint: revolute
    dh: { a: a2, alpha: 0, d: 0 }
    mass: m2
    com: [ac2 - a2, 0, 0]
    inertia: { iyy: Izz2, izz: Izz2 }
    armature: Ia2
    viscous: Fv2
    coulomb: Fc2
