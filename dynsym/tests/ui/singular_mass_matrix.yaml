# The tool has no mass and no inertia (allowed), so D is singular: no forward dynamics.
name: arm
gravity: [0, 0, -9.81]
links:
  - name: upper
    joint: revolute
    dh: { a: 0.5 }
    mass: 1.5
    com: [-0.25, 0, 0]
    inertia: { iyy: 0.03, izz: 0.03 }
  - name: tool
    joint: revolute
    dh: { a: 0.1 }
    mass: 0
    com: [0, 0, 0]
