# The UR5 from its URDF (ros-industrial ur_description via example-robot-data; see urdf/NOTICE.md).
# The URDF tree also has a 'world' root and 'base'/'ee_link' side frames, so the chain is named.
# Same arm as ur5.yaml (DH); the frames differ by constants: base_link is turned 180 deg about z
# from the DH base, and tool0 differs from the DH flange frame by a rotation.
urdf: urdf/ur5_robot.urdf
name: ur5_urdf
base: base_link
tip: tool0
description: >-
  Universal Robots UR5 from ur_description's ur5_robot.urdf (example-robot-data 6.0.0),
  chain base_link -> tool0 (the TCP frame of the UR controller at zero offset).
