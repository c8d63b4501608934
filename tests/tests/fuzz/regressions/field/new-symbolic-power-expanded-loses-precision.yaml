# Fuzz regression (tests/fuzz): mass (g - 9)^16 = 0.034 kg: the symbolic derivation expands the power into terms up to 1e20 that cancel, so D in symbolic mode is wrong (numeric mode and Newton-Euler agree).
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
    dh: { a: a2, alpha: 0, d: 0 }
    mass: "(g - 9)^16"
    com: [ac2 - a2, 0, 0]
    inertia: { iyy: Izz2, izz: Izz2 }
