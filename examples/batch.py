"""Many independent solves at once: robot.ik_batch on 10 000 random UR5 poses, run in parallel
over the machine's cores (numba prange). Problem i seeds its restarts with seed + i, so the
answers do not depend on the number of threads.

Run from the repository root:  python examples/batch.py
"""
import time
from pathlib import Path

import numpy as np

import ikgen

ROOT = Path(__file__).resolve().parents[1]
# The committed generated module (load checks it was not edited by hand);
# ikgen.load(ROOT / "robots" / "ur5.yaml") would generate the same into a cache.
robot = ikgen.load(ROOT / "generated" / "ur5.py")  # standard DH, task = the full tool pose

N = 10_000
rng = np.random.default_rng(0)
# Reachable targets: FK of configurations drawn within the joint limits; independent starts.
targets = np.array([robot.fk(robot.random_q(rng)) for _ in range(N)])  # (N, 4, 4)
starts = np.array([robot.random_q(rng) for _ in range(N)])            # (N, 6)

robot.ik_batch(targets[:10], q0=starts[:10])  # compiles the parallel kernel once (not timed)

start = time.perf_counter()
result = robot.ik_batch(targets, q0=starts)
elapsed = time.perf_counter() - start

# Check every answer by FK, independently of the solver's status.
reached = 0
for q, T in zip(result.q, targets):
    T_found = robot.fk(q)
    if np.linalg.norm(T_found[:3, 3] - T[:3, 3]) < 1e-9 and np.abs(T_found[:3, :3] - T[:3, :3]).max() < 1e-9:
        reached += 1

print(f"{N} UR5 problems in {elapsed * 1e3:.1f} ms: {N / elapsed:,.0f} solves/s")
print(f"success rate: {100.0 * result.converged.mean():.1f} % (checked by FK: {100.0 * reached / N:.1f} %)")
print(f"mean iterations: {result.iterations.mean():.2f}")
raise SystemExit(0 if reached == N else 1)
