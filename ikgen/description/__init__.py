"""Robot descriptions: files -> :class:`~ikgen.description.spec.RobotSpec` (plain data, no sympy)."""
