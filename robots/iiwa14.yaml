# KUKA LBR iiwa 14 R820, standard DH.
# Link lengths: KUKA "LBR iiwa 7 R800, LBR iiwa 14 R820 Specification" (Spez LBR iiwa, dimension
# drawing of the iiwa 14 R820): base to shoulder 360 mm, shoulder to elbow 420 mm, elbow to wrist
# 400 mm, wrist to mounting flange 126 mm (without the media flange; a media flange adds to this).
# Joint ranges: the same specification, A1..A7 = +-170, +-120, +-170, +-120, +-170, +-120, +-175 deg.
# DH frames: all a = 0, twists alternating, chosen so that q = 0 is KUKA's zero position (the arm
# stretched straight up, flange 0.36 + 0.42 + 0.4 + 0.126 = 1.306 m above the base) and every
# joint axis is z of its frame; signs of the twists follow the common iiwa DH table
# (-pi/2, pi/2, pi/2, -pi/2, -pi/2, pi/2, 0). The joint directions are not checked against a
# KUKA controller here: compare the sign of A2/A4/A6 with your controller before using angles.
name: iiwa14
description: >-
  KUKA LBR iiwa 14 R820, standard DH with d1 = 0.36, d3 = 0.42, d5 = 0.4, d7 = 0.126 m, all a = 0,
  alpha = (-pi/2, pi/2, pi/2, -pi/2, -pi/2, pi/2, 0), from the dimension drawing of KUKA's
  "LBR iiwa 7 R800, LBR iiwa 14 R820 Specification"; the tool frame is the mounting flange
  WITHOUT a media flange (d7 = 0.126 m; with a media flange the tool point lies further out).
  Joint ranges from the same specification: +-170, +-120, +-170, +-120, +-170, +-120, +-175 deg.
convention: standard
parameters: {deg: pi/180}
joints:
  - {name: A1, a: 0, alpha: -pi/2, d: 0.36,  theta: 0, limits: [-170*deg, 170*deg]}
  - {name: A2, a: 0, alpha: pi/2,  d: 0,     theta: 0, limits: [-120*deg, 120*deg]}
  - {name: A3, a: 0, alpha: pi/2,  d: 0.42,  theta: 0, limits: [-170*deg, 170*deg]}
  - {name: A4, a: 0, alpha: -pi/2, d: 0,     theta: 0, limits: [-120*deg, 120*deg]}
  - {name: A5, a: 0, alpha: -pi/2, d: 0.4,   theta: 0, limits: [-170*deg, 170*deg]}
  - {name: A6, a: 0, alpha: pi/2,  d: 0,     theta: 0, limits: [-120*deg, 120*deg]}
  - {name: A7, a: 0, alpha: 0,     d: 0.126, theta: 0, limits: [-175*deg, 175*deg]}
