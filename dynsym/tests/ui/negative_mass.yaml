name: arm
gravity: [0, 0, -9.81]
links:
  - name: upper
    joint: revolute
    dh: { a: 0.5 }
    mass: -1.5
    com: [0, 0, 0]
