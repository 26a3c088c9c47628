# expect: FILE:4: task: 'positon' is not supported (did you mean 'position'?); expected one of: pose, position
name: arm
convention: standard
task: positon
joints:
  - {name: j1, a: 0.5, alpha: 0, d: 0, theta: 0, limits: [-1, 1]}
