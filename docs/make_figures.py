"""Remake the README pictures in docs/img/ (run from the project root):

    PYTHONPATH=. python docs/make_figures.py

Uses the committed generated/ modules (no sympy, no cache dir). Needs the plot extra:
pip install 'ikgen[plot]'. Each picture is checked to stay under 150 kB.
"""
from __future__ import annotations

import math
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

import ikgen  # noqa: E402
from ikgen import plot  # noqa: E402

OUT = os.path.join(ROOT, "docs", "img")
LIMIT = 150_000


def _write(fig_or_path, name):
    path = os.path.join(OUT, name)
    if not isinstance(fig_or_path, str):
        plot.save(fig_or_path, path)
    size = os.path.getsize(path)
    if size >= LIMIT:
        raise SystemExit(f"{path}: {size} bytes, over the {LIMIT} byte budget; shrink the figure")
    print(f"{os.path.relpath(path, ROOT)}: {size / 1000:.0f} kB")


def main():
    os.makedirs(OUT, exist_ok=True)
    arm = ikgen.load(os.path.join(ROOT, "generated", "planar2r.py"))
    target, tol = [1.0, 1.0], 1e-5

    # The lecture's run: guess (pi/3, pi/3) -> target (1, 1), Newton, converges in a few steps.
    fast = arm.ik(target, q0=[math.pi / 3, math.pi / 3], method="newton", tol=tol, history=True)
    _write(plot.solve_figure(fast, arm, target, tol=tol), "newton-lecture.png")
    _write(plot.animate(fast, arm, target, os.path.join(OUT, "newton-lecture.gif")), "newton-lecture.gif")

    # The lecture's slow run: guess (pi/3, 0.2), near the stretched-out singularity theta2 = 0.
    slow = arm.ik(target, q0=[math.pi / 3, 0.2], method="newton", tol=tol, history=True)
    _write(plot.solve_figure(slow, arm, target, tol=tol), "newton-slow.png")

    # A spatial arm: UR5 full pose (position + orientation) with damped least squares.
    ur5 = ikgen.load(os.path.join(ROOT, "generated", "ur5.py"))
    pose = ur5.fk(np.array([0.4, -1.1, 1.3, -0.6, 1.2, 0.3]))
    run = ur5.ik(pose, q0=[-1.0, -0.5, 0.5, 0.0, 0.5, 0.0], method="dls", tol=1e-10, history=True)
    _write(plot.solve_figure(run, ur5, pose, tol=1e-10), "ur5-dls.png")

    for name, r in (("lecture", fast), ("slow", slow), ("ur5", run)):
        print(f"  {name}: {r.status} after {r.iterations} iteration(s), error {r.error:.2g}")


if __name__ == "__main__":
    main()
