# expect: FILE:5: joints[0].a: expected a finite number, found inf
name: arm
convention: standard
joints:
  - {name: j1, a: .inf, alpha: 0, d: 0, theta: 0, limits: [-pi, pi]}
