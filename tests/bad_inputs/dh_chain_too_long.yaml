# expect: FILE:6: joints: 15 joints; a DH chain of at most 14 is supported (the symbolic Jacobian of a longer one takes minutes to build)
name: arm
convention: standard
# fifteen general joints
joints:
  - {name: j0, a: 0.1, alpha: 0.3, d: 0.05, theta: 0, limits: [-3, 3]}
  - {name: j1, a: 0.1, alpha: 0.3, d: 0.05, theta: 0, limits: [-3, 3]}
  - {name: j2, a: 0.1, alpha: 0.3, d: 0.05, theta: 0, limits: [-3, 3]}
  - {name: j3, a: 0.1, alpha: 0.3, d: 0.05, theta: 0, limits: [-3, 3]}
  - {name: j4, a: 0.1, alpha: 0.3, d: 0.05, theta: 0, limits: [-3, 3]}
  - {name: j5, a: 0.1, alpha: 0.3, d: 0.05, theta: 0, limits: [-3, 3]}
  - {name: j6, a: 0.1, alpha: 0.3, d: 0.05, theta: 0, limits: [-3, 3]}
  - {name: j7, a: 0.1, alpha: 0.3, d: 0.05, theta: 0, limits: [-3, 3]}
  - {name: j8, a: 0.1, alpha: 0.3, d: 0.05, theta: 0, limits: [-3, 3]}
  - {name: j9, a: 0.1, alpha: 0.3, d: 0.05, theta: 0, limits: [-3, 3]}
  - {name: j10, a: 0.1, alpha: 0.3, d: 0.05, theta: 0, limits: [-3, 3]}
  - {name: j11, a: 0.1, alpha: 0.3, d: 0.05, theta: 0, limits: [-3, 3]}
  - {name: j12, a: 0.1, alpha: 0.3, d: 0.05, theta: 0, limits: [-3, 3]}
  - {name: j13, a: 0.1, alpha: 0.3, d: 0.05, theta: 0, limits: [-3, 3]}
  - {name: j14, a: 0.1, alpha: 0.3, d: 0.05, theta: 0, limits: [-3, 3]}
