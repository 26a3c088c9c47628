"""The lecture's Newton-Raphson run on the planar 2R arm (unit links).

Target mu = (1, 1), guess q = (pi/3, pi/3), tolerance 1e-5: Newton's update
q <- q + J(q)^-1 (mu_target - mu(q)) reaches one of the two elbow solutions, (0, pi/2).

Run from the repository root:  python examples/lecture_newton.py
"""
import math
from pathlib import Path

import ikgen

ROOT = Path(__file__).resolve().parents[1]

# A robot file is generated (sympy -> numba kernels) into a cache on first use, then imported.
robot = ikgen.load(ROOT / "robots" / "planar2r.yaml")

# history=True keeps every iterate, so we can print the run as the lecture's table does.
result = robot.ik([1.0, 1.0], q0=[math.pi / 3, math.pi / 3], method="newton", tol=1e-5, history=True)

print("k   theta1      theta2      |error|")
for k, (q, err) in enumerate(zip(result.history, result.history_error)):
    print(f"{k:<3d} {q[0]: .8f} {q[1]: .8f} {err:.3e}")

print(f"status: {result.status} after {result.iterations} iterations")
q1, q2 = result.q
print(f"answer: theta1 = {q1:.6f}, theta2 = {q2:.6f} (pi/2 = {math.pi / 2:.6f})")
print("fk(answer) =", robot.fk(result.q))  # ~ (1, 1)
