# expect: FILE:5: joints[0].d: offset -25000 m is implausible (more than 1 km)
name: arm
convention: modified
joints:
  - {name: j1, a: 0.5, alpha: 0, d: -2.5e4, theta: 0, limits: [-pi, pi]}
