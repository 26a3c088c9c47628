# expect: FILE:6: base.xyz[2]: offset 1e+06 m is implausible (more than 1 km)
name: arm
convention: standard
joints:
  - {name: j1, a: 0.5, alpha: 0, d: 0, theta: 0, limits: [-pi, pi]}
base: {xyz: [0, 0, 1e6]}
