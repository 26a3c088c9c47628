# expect: FILE:5: joints[0].alpha: angle 90 rad is beyond +-2*pi; DH angles are in radians (write pi/2, not 90)
name: arm
convention: standard
joints:
  - {name: j1, a: 0.5, alpha: 90, d: 0, theta: 0, limits: [-pi, pi]}
