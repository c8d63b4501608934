# Fuzz regression (tests/fuzz): a DH d of 4^16 m (4.3e9) in a planar arm (it cannot change the planar dynamics): the symbolic generated forward_dynamics returns NaN at an ordinary state where D is well conditioned (cancellation of d^2-sized terms).
name: planar_rr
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
gravity: [0, "-g", 0]
links:
  - name: link1
    joint: revolute
    dh: { a: a1, alpha: 0, d: 0 }
    mass: m1
    com: [ac1 - a1, 0, 0]
    inertia: { iyy: Izz1, izz: Izz1 }
  - name: link2
    joint: revolute
    dh: { a: a2, alpha: 0, d: "4^16/m1" }
    mass: m2
    com: [ac2 - a2, 0, 0]
    inertia: { iyy: Izz2, izz: Izz2 }
