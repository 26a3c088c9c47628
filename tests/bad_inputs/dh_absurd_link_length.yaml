# expect: FILE:5: joints[0].a: link length 5000 m is implausible (more than 1 km)
name: arm
convention: standard
joints:
  - {name: j1, a: 5000, alpha: 0, d: 0, theta: 0, limits: [-pi, pi]}
