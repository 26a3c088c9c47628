"""Exact symbolic kinematics (sympy): RobotSpec -> KinematicModel."""
