# Franka Emika Panda, modified (Craig) DH.
# Kinematics and limits: Franka Control Interface documentation, "Robot and interface
# specifications" / "Control parameters" (frankaemika.github.io/docs/control_parameters.html):
# the DH table (Craig's convention) with the flange row a = 0, d = 0.107, alpha = 0, theta = 0,
# and the joint limits q_min / q_max. The flange row has no joint, so it is the tool transform.
name: panda
description: >-
  Franka Emika Panda, modified (Craig) DH parameters from Franka's documentation (FCI "Robot and
  interface specifications", Denavit-Hartenberg table): d1 = 0.333, d3 = 0.316, a4 = 0.0825,
  a5 = -0.0825, d5 = 0.384, a7 = 0.088 m; alpha = (0, -pi/2, pi/2, pi/2, -pi/2, pi/2, pi/2);
  flange row d = 0.107 m written as the tool transform (tool frame = flange, no hand).
  Joint limits (rad) from the same page: q_min = (-2.8973, -1.7628, -2.8973, -3.0718, -2.8973,
  -0.0175, -2.8973), q_max = (2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973).
convention: modified
joints:
  - {name: panda_joint1, a: 0,       alpha: 0,     d: 0.333, theta: 0, limits: [-2.8973, 2.8973]}
  - {name: panda_joint2, a: 0,       alpha: -pi/2, d: 0,     theta: 0, limits: [-1.7628, 1.7628]}
  - {name: panda_joint3, a: 0,       alpha: pi/2,  d: 0.316, theta: 0, limits: [-2.8973, 2.8973]}
  - {name: panda_joint4, a: 0.0825,  alpha: pi/2,  d: 0,     theta: 0, limits: [-3.0718, -0.0698]}
  - {name: panda_joint5, a: -0.0825, alpha: -pi/2, d: 0.384, theta: 0, limits: [-2.8973, 2.8973]}
  - {name: panda_joint6, a: 0,       alpha: pi/2,  d: 0,     theta: 0, limits: [-0.0175, 3.7525]}
  - {name: panda_joint7, a: 0.088,   alpha: pi/2,  d: 0,     theta: 0, limits: [-2.8973, 2.8973]}
tool: {xyz: [0, 0, 0.107]}
