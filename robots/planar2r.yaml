# The planar 2R arm of Lecture 18 (Newton-Raphson IK): unit links, task = tip position (x, y).
name: planar2r
description: >-
  Planar 2R manipulator of Lecture 18 (Mechanics and Control of Robotic Manipulators):
  L1 = L2 = 1, x = L1 cos(theta1) + L2 cos(theta1 + theta2), y = L1 sin(theta1) + L2 sin(theta1 + theta2).
joints: [theta1, theta2]
parameters: {L1: 1.0, L2: 1.0}
fk:
  x: L1*cos(theta1) + L2*cos(theta1 + theta2)
  y: L1*sin(theta1) + L2*sin(theta1 + theta2)
points:
  base: [0, 0]
  elbow: [L1*cos(theta1), L1*sin(theta1)]
  tip: [L1*cos(theta1) + L2*cos(theta1 + theta2), L1*sin(theta1) + L2*sin(theta1 + theta2)]
