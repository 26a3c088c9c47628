# expect: FILE:5: joints[0]: missing required key 'd'
name: arm
convention: standard
joints:
  - {name: j1, a: 0.5, alpha: 0, theta: 0, limits: [-1, 1]}
