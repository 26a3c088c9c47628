# expect: FILE:5: joints[0].type: 'revolut' is not supported (did you mean 'revolute'?); expected one of: revolute, prismatic, continuous
name: arm
convention: standard
joints:
  - {name: j1, type: revolut, a: 0.5, alpha: 0, d: 0, theta: 0, limits: [-1, 1]}
