"""KinematicModel -> KernelSpec list -> Python source text -> file."""
