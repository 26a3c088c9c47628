# Unimation Puma 560, standard DH.
# Kinematics: P. Corke and B. Armstrong-Helouvry, "A search for consensus among model parameters
# reported for the PUMA 560 robot", Proc. IEEE ICRA 1994, pp. 1608-1613, as tabulated in Corke's
# Robotics Toolbox (mdl_puma560.m / roboticstoolbox.models.DH.Puma560).
# Joint limits: the Robotics Toolbox's mdl_puma560.m, which takes them from Wang & Chen,
# "A combined optimization method for solving the inverse kinematics problem of mechanical
# manipulators", IEEE Trans. Robotics and Automation 7(4), 1991.
name: puma560
description: >-
  Unimation Puma 560, standard DH parameters of Corke & Armstrong-Helouvry, "A search for consensus
  among model parameters reported for the PUMA 560 robot" (ICRA 1994), as in Corke's Robotics Toolbox
  mdl_puma560: a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318 m; alpha = (pi/2, 0, -pi/2, pi/2,
  -pi/2, 0). Joint limits (deg) from the same model file (after Wang & Chen, IEEE T-RA 7(4) 1991):
  [-160, 160], [-45, 225], [-225, 45], [-110, 170], [-100, 100], [-266, 266].
  The tool frame is the wrist centre frame 6 (no tool offset).
convention: standard
parameters: {deg: pi/180}
joints:
  - {name: waist,    a: 0,      alpha: pi/2,  d: 0,       theta: 0, limits: [-160*deg, 160*deg]}
  - {name: shoulder, a: 0.4318, alpha: 0,     d: 0,       theta: 0, limits: [-45*deg, 225*deg]}
  - {name: elbow,    a: 0.0203, alpha: -pi/2, d: 0.15005, theta: 0, limits: [-225*deg, 45*deg]}
  - {name: wrist_1,  a: 0,      alpha: pi/2,  d: 0.4318,  theta: 0, limits: [-110*deg, 170*deg]}
  - {name: wrist_2,  a: 0,      alpha: -pi/2, d: 0,       theta: 0, limits: [-100*deg, 100*deg]}
  - {name: wrist_3,  a: 0,      alpha: 0,     d: 0,       theta: 0, limits: [-266*deg, 266*deg]}
