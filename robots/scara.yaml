# Adept (now Omron) Cobra 600 SCARA, RRPR, standard DH.
# Frames: Spong, Hutchinson & Vidyasagar, "Robot Modeling and Control" (2006), Table 3.3 (SCARA):
# a1, a2 horizontal links, alpha2 = pi, d3 prismatic (pointing down), theta4 the tool roll.
# Numbers: Adept Cobra s600 / Omron eCobra 600 data sheet: inner link 325 mm, outer link 275 mm
# (600 mm reach), joint 1 +-105 deg, joint 2 +-157.5 deg, joint 3 (Z) stroke 210 mm, joint 4
# +-360 deg; the column height d1 = 0.387 m is from Corke's Robotics Toolbox mdl_cobra600.
name: scara
description: >-
  Adept Cobra 600 SCARA (RRPR), standard DH in the frames of Spong, Hutchinson & Vidyasagar, Robot
  Modeling and Control (2006), Table 3.3: d1 = 0.387, a1 = 0.325, a2 = 0.275 m, alpha2 = pi, joint 3
  prismatic downwards. Link lengths and joint ranges from the Adept Cobra s600 / Omron eCobra 600
  data sheet: J1 +-105 deg, J2 +-157.5 deg, J3 0 to 0.210 m, J4 +-360 deg; column height d1 from
  Corke's Robotics Toolbox mdl_cobra600.
convention: standard
parameters: {deg: pi/180}
joints:
  - {name: j1, a: 0.325, alpha: 0,  d: 0.387, theta: 0, limits: [-105*deg, 105*deg]}
  - {name: j2, a: 0.275, alpha: pi, d: 0,     theta: 0, limits: [-157.5*deg, 157.5*deg]}
  - {name: j3, type: prismatic, a: 0, alpha: 0, d: 0, theta: 0, limits: [0, 0.210]}
  - {name: j4, a: 0,     alpha: 0,  d: 0,     theta: 0, limits: [-360*deg, 360*deg]}
