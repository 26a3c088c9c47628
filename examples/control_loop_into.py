"""A control loop that allocates nothing per cycle: the UR5 tool follows a small circle (radius
5 cm) at a fixed orientation. The options are bound once (robot.solver); each cycle writes the
target into one preallocated pose and the answer into one preallocated q (solver.into), warm
started from the previous answer, and reads the tool pose back with fk_into.

Run from the repository root:  python examples/control_loop_into.py
"""
import math
import time
from pathlib import Path

import numpy as np

import ikgen

ROOT = Path(__file__).resolve().parents[1]
robot = ikgen.load(ROOT / "generated" / "ur5.py")  # standard DH, task = the full tool pose
solver = robot.solver(ikgen.IKOptions(tol=1e-10))  # validated and packed here, once

q = np.array([0.0, -1.2, 1.4, -1.8, -1.57, 0.0])  # the start configuration
q_next = np.empty(robot.dof)  # the answer of each cycle; swapped with q (no copy)
T0 = robot.fk(q)
centre = T0[:3, 3].copy()
T, reached = T0.copy(), np.empty((4, 4))  # the target and the pose reached, reused every cycle
solver.into(T0, q, q_next)  # the first call loads the compiled code: keep it out of the timing

steps, radius = 200, 0.05
times, worst_step, worst_error, failures = [], 0.0, 0.0, 0
for k in range(1, steps + 1):
    angle = 2.0 * math.pi * k / steps
    T[0, 3] = centre[0] + radius * (math.cos(angle) - 1.0)
    T[1, 3] = centre[1] + radius * math.sin(angle)
    start = time.perf_counter()
    status = solver.into(T, q, q_next)  # 0: converged; q_next holds the answer either way
    times.append(time.perf_counter() - start)
    if status != 0:
        failures += 1
        continue
    worst_step = max(worst_step, float(np.max(np.abs(q_next - q))))
    q, q_next = q_next, q
    robot.fk_into(q, reached)
    worst_error = max(worst_error, float(np.max(np.abs(reached[:3, 3] - T[:3, 3]))))

times_us = np.array(times) * 1e6
print(f"{steps} targets on a circle of radius {radius} m, {failures} not converged")
print(f"max joint step between cycles: {worst_step:.4f} rad; max position error: {worst_error:.1e} m")
print(f"solve time: median {np.median(times_us):.1f} us, max {times_us.max():.1f} us")
raise SystemExit(0 if failures == 0 else 1)
