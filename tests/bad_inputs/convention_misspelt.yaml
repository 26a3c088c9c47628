# expect: FILE:3: convention: 'standart' is not supported (did you mean 'standard'?); expected one of: standard, modified
name: arm
convention: standart
joints:
  - {name: j1, a: 0.5, alpha: 0, d: 0, theta: 0, limits: [-1, 1]}
