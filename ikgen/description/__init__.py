"""Robot descriptions: files -> :class:`~ikgen.description.spec.RobotSpec` (plain data, no sympy).

:func:`ikgen.description.read.read_spec` reads any robot file."""
