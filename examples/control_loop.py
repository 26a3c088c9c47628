"""A warm-started control loop: the UR5 tool follows a small circle (radius 5 cm) at a fixed
orientation; each solve starts from the previous answer, as a controller would call IK.

Run from the repository root:  python examples/control_loop.py
"""
import math
import time
from pathlib import Path

import numpy as np

import ikgen

ROOT = Path(__file__).resolve().parents[1]
# The committed generated module (load checks it was not edited by hand);
# ikgen.load(ROOT / "robots" / "ur5.yaml") would generate the same into a cache.
robot = ikgen.load(ROOT / "generated" / "ur5.py")  # standard DH, task = the full tool pose

q = np.array([0.0, -1.2, 1.4, -1.8, -1.57, 0.0])  # a comfortable start configuration
T0 = robot.fk(q)
centre = T0[:3, 3].copy()
robot.ik(T0, q0=q)  # the first call pays for loading the compiled code: keep it out of the timing

steps, radius = 200, 0.05
times, joint_steps, failures = [], [], 0
for k in range(1, steps + 1):
    angle = 2.0 * math.pi * k / steps
    T = T0.copy()
    T[:3, 3] = centre + radius * np.array([math.cos(angle) - 1.0, math.sin(angle), 0.0])
    start = time.perf_counter()
    result = robot.ik(T, q0=q)  # warm start: the previous answer
    times.append(time.perf_counter() - start)
    if not result.converged:
        failures += 1
        continue
    joint_steps.append(np.max(np.abs(result.q - q)))  # largest joint move this cycle
    q = result.q

times_us = np.array(times) * 1e6
print(f"{steps} targets on a circle of radius {radius} m, {failures} not converged")
print(f"max joint step between cycles: {max(joint_steps):.4f} rad")
print(f"solve time: median {np.median(times_us):.1f} us, max {times_us.max():.1f} us")
raise SystemExit(0 if failures == 0 else 1)
