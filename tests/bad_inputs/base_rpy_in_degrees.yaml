# expect: FILE:4: base.rpy[2]: angle 90 rad is beyond +-4*pi; angles are in radians (write pi/2, not 90)
name: arm
convention: standard
base: {rpy: [0, 0, 90]}
joints:
  - {name: j, a: 1, alpha: 0, d: 0, theta: 0}
