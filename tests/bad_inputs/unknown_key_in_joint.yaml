# expect: FILE:5: joints[0].limit: unknown key 'limit' (did you mean 'limits'?); expected one of: a, alpha, d, limits, name, theta, type
name: arm
convention: standard
joints:
  - {name: j1, a: 0.5, alpha: 0, d: 0, theta: 0, limit: [-1, 1]}
