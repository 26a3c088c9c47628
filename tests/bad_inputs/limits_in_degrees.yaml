# expect: FILE:5: joints[0].limits[0]: revolute limit -180 rad is beyond +-4*pi; limits are in radians (write -pi/2, not -90)
name: arm
convention: standard
joints:
  - {name: j1, a: 0.5, alpha: 0, d: 0, theta: 0, limits: [-180, 180]}
