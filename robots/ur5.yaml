# Universal Robots UR5 (CB3), standard DH.
name: ur5
description: >-
  Universal Robots UR5, standard DH parameters as published by Universal Robots
  ("Parameters for calculations of kinematics and dynamics", UR support article):
  d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823 m;
  alpha = (pi/2, 0, 0, pi/2, -pi/2, 0). Joint range +-2 pi (UR5 data sheet: +-360 deg).
convention: standard
joints:
  - {name: shoulder_pan,  a: 0,        alpha: pi/2,  d: 0.089159, theta: 0, limits: [-2*pi, 2*pi]}
  - {name: shoulder_lift, a: -0.425,   alpha: 0,     d: 0,        theta: 0, limits: [-2*pi, 2*pi]}
  - {name: elbow,         a: -0.39225, alpha: 0,     d: 0,        theta: 0, limits: [-2*pi, 2*pi]}
  - {name: wrist_1,       a: 0,        alpha: pi/2,  d: 0.10915,  theta: 0, limits: [-2*pi, 2*pi]}
  - {name: wrist_2,       a: 0,        alpha: -pi/2, d: 0.09465,  theta: 0, limits: [-2*pi, 2*pi]}
  - {name: wrist_3,       a: 0,        alpha: 0,     d: 0.0823,   theta: 0, limits: [-2*pi, 2*pi]}
