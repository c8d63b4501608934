# The planar RR of robots/planar_rr.yaml with its parameters named as the generated code names
# its own inputs and symbols: the torques `tau1`, `tau2` (here the masses), the base parameters
# `beta1` (a length), the standard parameters `pi1_m` (a length) and the regrouped ones
# `rho1_m` (gravity). The generated functions must read their arguments, not these.
name: colliding_names
parameters:
  tau1: 1.0
  tau2: 1.3
  beta1: 1.0
  pi1_m: 0.9
  ac1: 0.5
  ac2: 0.45
  Izz1: 0.1
  Izz2: 0.12
  rho1_m: 9.81
gravity: [0, "-rho1_m", 0]
links:
  - name: link1
    joint: revolute
    dh: { a: beta1, alpha: 0, d: 0 }
    mass: tau1
    com: [ac1 - beta1, 0, 0]
    inertia: { iyy: Izz1, izz: Izz1 }
  - name: link2
    joint: revolute
    dh: { a: pi1_m, alpha: 0, d: 0 }
    mass: tau2
    com: [ac2 - pi1_m, 0, 0]
    inertia: { iyy: Izz2, izz: Izz2 }
