"""A UR5 full-pose solve: pick a configuration, take its tool pose by FK, solve IK for that
pose from another start, and check the answer with FK.

Run from the repository root:  python examples/ur5_full_pose.py
"""
from pathlib import Path

import numpy as np

import ikgen

ROOT = Path(__file__).resolve().parents[1]
# The committed generated module (load checks it was not edited by hand);
# ikgen.load(ROOT / "robots" / "ur5.yaml") would generate the same into a cache.
robot = ikgen.load(ROOT / "generated" / "ur5.py")  # standard DH, task = the full tool pose
print(robot.name, robot.dof, "joints:", ", ".join(robot.joint_names))

q_true = np.array([0.4, -1.1, 1.3, -0.6, 1.2, 0.3])
T = robot.fk(q_true)  # (4, 4) homogeneous transform T_base_tool
print("target pose T_base_tool:\n", np.round(T, 4))

# Solve from the mid-limits start (q0=None). The UR5 has a closed form, so DLS starts from the
# exact answer nearest q0 and the loop only confirms it by FK.
result = robot.ik(T, method="dls", tol=1e-10)
print("status:", result.status, "| iterations:", result.iterations, "| restarts:", result.restarts)
print("q =", np.round(result.q, 6))

# Check independently of the solver's own flag: FK of the answer against the target.
T_found = robot.fk(result.q)
position_error = np.linalg.norm(T_found[:3, 3] - T[:3, 3])
R_err = T_found[:3, :3].T @ T[:3, :3]
rotation_error = np.arccos(np.clip((np.trace(R_err) - 1.0) / 2.0, -1.0, 1.0))
print(f"position error {position_error:.2e} m, rotation error {rotation_error:.2e} rad")

# A UR5 has up to 8 answers for one pose: the one found need not be q_true, but its pose is.
ok = result.converged and position_error < 1e-9 and rotation_error < 1e-6
print("pose reached:", "yes" if ok else "NO")
raise SystemExit(0 if ok else 1)
