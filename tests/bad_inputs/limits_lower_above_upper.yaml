# expect: FILE:5: joints[0].limits: lower limit 1.5 must be less than upper limit -1.5
name: arm
convention: standard
joints:
  - {name: j1, a: 0.5, alpha: 0, d: 0, theta: 0, limits: [1.5, -1.5]}
