# expect: FILE:5: joints[0].limits: lower limit 1 must be less than upper limit 1
name: arm
convention: standard
joints:
  - {name: j, a: 1, alpha: 0, d: 0, theta: 0, limits: [1, 1]}
