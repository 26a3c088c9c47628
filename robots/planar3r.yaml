# Planar 3R arm (links 1, 1, 0.5), task = tip position (x, y): redundant by one.
# Written in the FK-expression form with a 2-D task rather than as a DH chain with task: position:
# as a chain its z is identically 0, so the position task would carry a zero Jacobian row and a
# "redundant 3R arm" would really be a 3-joint/2-equation problem posing as 3 equations.
name: planar3r
description: >-
  Planar 3R manipulator (textbook example, e.g. Siciliano, Sciavicco, Villani & Oriolo, Robotics:
  Modelling, Planning and Control (Springer 2009), Sec. 2.9.1 "Three-link planar arm"), link lengths
  L1 = 1, L2 = 1, L3 = 0.5; task = tip position (x, y) only, so the arm is redundant by one degree
  of freedom: x = L1 cos(q1) + L2 cos(q1 + q2) + L3 cos(q1 + q2 + q3), y likewise with sin.
joints: [q1, q2, q3]
parameters: {L1: 1.0, L2: 1.0, L3: 0.5}
fk:
  x: L1*cos(q1) + L2*cos(q1 + q2) + L3*cos(q1 + q2 + q3)
  y: L1*sin(q1) + L2*sin(q1 + q2) + L3*sin(q1 + q2 + q3)
points:
  base: [0, 0]
  elbow: [L1*cos(q1), L1*sin(q1)]
  wrist: [L1*cos(q1) + L2*cos(q1 + q2), L1*sin(q1) + L2*sin(q1 + q2)]
  tip: [L1*cos(q1) + L2*cos(q1 + q2) + L3*cos(q1 + q2 + q3), L1*sin(q1) + L2*sin(q1 + q2) + L3*sin(q1 + q2 + q3)]
