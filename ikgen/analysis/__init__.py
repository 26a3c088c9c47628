"""Build-time numerics on the planned kernels (plain Python and numpy, no sympy work, no numba):
the start table (``start_table``) and the closed-form geometry (``closed_form``) that a generated
module carries. The runtime never imports this package."""
