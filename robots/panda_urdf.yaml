# Franka Emika Panda from its URDF (franka_description via example-robot-data; see urdf/NOTICE.md).
# The tree goes on past panda_link8 to the hand and its two fingers (one a mimic joint): the
# chain stops at the flange, panda_link8.
urdf: urdf/panda.urdf
name: panda_urdf
base: panda_link0
tip: panda_link8
description: >-
  Franka Emika Panda (7 revolute joints) from franka_description's panda.urdf
  (example-robot-data 6.0.0), chain panda_link0 -> panda_link8 (the flange).
