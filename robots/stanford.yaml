# The Stanford (Scheinman) arm, RRPRRR, standard DH.
# Frames: Spong, Hutchinson & Vidyasagar, "Robot Modeling and Control" (Wiley 2006), Table 3.4
# (Stanford manipulator): alpha = -90, 90, 0, -90, 90, 0 deg, joint 3 prismatic along z2.
# Numbers: Stanford AIM-177 (Paul, "Modelling, trajectory calculation and servoing of a computer
# controlled arm", 1972, Fig. 2.3) via Corke's Robotics Toolbox mdl_stanford: d1 = 0.412,
# d2 = 0.154, d6 = 0.263 m; joint limits from roboticstoolbox.models.DH.Stanford:
# revolute +-170 deg (joint 5: +-90 deg), prismatic d3 in [12, 50] inch = [0.3048, 1.27] m.
# theta3 = 0 as in Spong's table (Corke's model adds a -pi/2 offset there; it only turns the wrist
# frames about the boom axis, and Spong's closed-form FK, used in the tests, has theta3 = 0).
name: stanford
description: >-
  Stanford arm (RRPRRR), standard DH in the frames of Spong, Hutchinson & Vidyasagar, Robot Modeling
  and Control (2006), Table 3.4 (alpha = -pi/2, pi/2, 0, -pi/2, pi/2, 0), with the dimensions of
  Stanford AIM-177 Fig. 2.3 as given in Corke's Robotics Toolbox (mdl_stanford): d1 = 0.412,
  d2 = 0.154, d6 = 0.263 m, joint 3 prismatic (d3 = q3). Limits from the Toolbox's Stanford model:
  joints 1, 2, 4, 6 +-170 deg, joint 5 +-90 deg, d3 in [0.3048, 1.27] m (12 to 50 inch).
convention: standard
parameters: {deg: pi/180, inch: 0.0254}
joints:
  - {name: theta1, a: 0, alpha: -pi/2, d: 0.412, theta: 0, limits: [-170*deg, 170*deg]}
  - {name: theta2, a: 0, alpha: pi/2,  d: 0.154, theta: 0, limits: [-170*deg, 170*deg]}
  - {name: d3, type: prismatic, a: 0, alpha: 0, d: 0, theta: 0, limits: [12*inch, 50*inch]}
  - {name: theta4, a: 0, alpha: -pi/2, d: 0,     theta: 0, limits: [-170*deg, 170*deg]}
  - {name: theta5, a: 0, alpha: pi/2,  d: 0,     theta: 0, limits: [-90*deg, 90*deg]}
  - {name: theta6, a: 0, alpha: 0,     d: 0.263, theta: 0, limits: [-170*deg, 170*deg]}
