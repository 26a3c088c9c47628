"""A/B of the Python facade in one process: another checkout's facade (its ikgen/runtime/bound.py,
kinematics.py and robot.py, loaded under other module names) against this checkout's, on the same
generated module, in both protocols of benchmarks/_interleave.py.

    IKGEN_CACHE_DIR=/tmp/ikgen-cache PYTHONPATH=. python benchmarks/latency_ab.py --base /path/to/other/checkout
        [--robots ur5_urdf panda_urdf] [--n 200] [--reps 3]

A change of the facade shows in tenths of a microsecond, less than the drift between two runs on
a shared machine, so both facades are timed in the same run on the same problems (target = FK of
a uniform random q within the limits, start = a second draw, numpy seed 0), row after row, the
whole set `--reps` times; the table gives the median over the repetitions of each row's median.
Before timing, both facades must give the same answers bit for bit (q and the info vector of
`robot.ik`, `fk`, `jacobian`) on every problem. The other checkout's modules run on this
checkout's generated module and on its other runtime modules (inputs, options, results), so
its facade must be compatible with them (true of the parent commit of a facade change). Rows
also include the raw compiled entry points (`module.solve_into` with 7 arrays, `module.solve_at`
with 3 arrays and 3 addresses) and, when pinocchio imports, its FK and Jacobian calls.
Timings are never asserted.
"""
from __future__ import annotations

import argparse
import importlib
import importlib.util
import os
import sys
import types

import _common  # noqa: F401  (before numpy: pins BLAS threads to 1)
import numpy as np

import ikgen
from _interleave import Interleave, time_both
from ikgen.runtime.bound import compiled_entry

FACADE = ("bound", "kinematics", "robot")  # loaded in this order; each may import the ones before


def load_facade(checkout):
    """The other checkout's Robot class, from its facade modules loaded as ``ab_base_<name>``."""
    for name in FACADE:
        path = os.path.join(checkout, "ikgen", "runtime", f"{name}.py")
        with open(path, encoding="utf-8") as fh:
            source = fh.read()
        for other in FACADE:
            source = source.replace(f"from ikgen.runtime.{other} import", f"from ab_base_{other} import")
        module = types.ModuleType(f"ab_base_{name}")
        module.__file__ = path
        sys.modules[module.__name__] = module
        exec(compile(source, path, "exec"), module.__dict__)  # noqa: S102 - the user's own checkout
    return sys.modules["ab_base_robot"].Robot


def rows_for(name, module, base, new, targets, starts, qs):
    opts = ikgen.IKOptions(tol=1e-10)
    q_out = np.empty(new.dof)
    _, params, iparams = new.prepare(targets[0], options=opts)
    params, iparams = params.copy(), np.ascontiguousarray(iparams.copy())
    ws, hist = np.empty(module.WORKSPACE_SIZE), np.empty((0, new.dof + 1))
    raw7 = (targets[0], starts[0], params, iparams, q_out, ws, hist)
    module.solve_into(*raw7)
    into7 = compiled_entry(module.solve_into, raw7)
    rows = {"floor: a Python function that returns at once": lambda t, q: None,
            "raw compiled entry `solve_into` (7 arrays)": lambda t, q: into7(t, q, params, iparams, q_out, ws, hist)}
    if hasattr(module, "solve_at"):
        pa, ia, wa = params.ctypes.data, iparams.ctypes.data, ws.ctypes.data
        sizes = (params.shape[0], iparams.shape[0])
        module.solve_at(targets[0], starts[0], q_out, pa, sizes[0], ia, sizes[1], wa)
        at = compiled_entry(module.solve_at, (targets[0], starts[0], q_out, pa, sizes[0], ia, sizes[1], wa))
        rows["raw compiled entry `solve_at` (3 arrays, 3 addresses, 2 sizes)"] = (
            lambda t, q: at(t, q, q_out, pa, sizes[0], ia, sizes[1], wa))
    s_base, s_new = base.solver(opts), new.solver(opts)
    for tag, robot, solver in (("base", base, s_base), ("this", new, s_new)):
        rows[f"{tag}: `solver.into(target, q0, q_out)`"] = lambda t, q, s=solver: s.into(t, q, q_out)
        rows[f"{tag}: `robot.ik_into(target, q0, q_out, options)`"] = \
            lambda t, q, r=robot: r.ik_into(t, q, q_out, opts)
        rows[f"{tag}: `solver(target, q0)`"] = lambda t, q, s=solver: s(t, q)
        rows[f"{tag}: `robot.ik(target, q0=q0, tol=1e-10)`"] = lambda t, q, r=robot: r.ik(t, q0=q, tol=1e-10)
        rows[f"{tag}: `robot.fk(q)`"] = lambda t, q, r=robot: r.fk(q)
        rows[f"{tag}: `robot.jacobian(q)`"] = lambda t, q, r=robot: r.jacobian(q)
    try:
        from ik import PEER_ROBOTS
        from kinematics import Pinocchio

        urdf, base_link, tip = PEER_ROBOTS[name]
        peer = Pinocchio(new, os.path.join(_common.ROOT, urdf), base_link, tip, qs[:20])
        for label, _, call in peer.callables():
            rows[label] = lambda t, q, c=call: c(q)
    except Exception as exc:  # noqa: BLE001 - no pinocchio: its rows are left out
        print(f"{name}: no pinocchio rows ({exc})", flush=True)
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--base", required=True, help="the other checkout's root (with ikgen/runtime/)")
    ap.add_argument("--robots", nargs="*", default=["ur5_urdf", "panda_urdf"])
    ap.add_argument("--n", type=int, default=200, help="problems per robot (default 200)")
    ap.add_argument("--reps", type=int, default=3, help="passes over every row (default 3)")
    args = ap.parse_args(argv)
    Base = load_facade(os.path.abspath(args.base))
    work = Interleave(0)
    print(f"interleaving work: {work.description}")
    for name in args.robots:
        module = importlib.import_module(f"generated.{name}")
        new, base = module.robot, Base(module)
        rng = np.random.default_rng(0)
        qs = rng.uniform(new.lower, new.upper, (args.n, new.dof))
        starts = rng.uniform(new.lower, new.upper, (args.n, new.dof))
        targets = np.array([new.fk(q) for q in qs])
        for k in range(args.n):
            a, b = base.ik(targets[k], q0=starts[k], tol=1e-10), new.ik(targets[k], q0=starts[k], tol=1e-10)
            if not (a.q.tobytes() == b.q.tobytes() and list(a._info)[:6] == list(b._info)[:6]
                    and base.fk(qs[k]).tobytes() == new.fk(qs[k]).tobytes()
                    and base.jacobian(qs[k]).tobytes() == new.jacobian(qs[k]).tobytes()):
                raise SystemExit(f"{name}: the two facades answer problem {k} differently")
        rows = rows_for(name, module, base, new, targets, starts, qs)
        for f in rows.values():  # warm-up (and the first call that finds each entry point)
            for k in range(5):
                f(targets[k], starts[k])
        medians = {label: ([], []) for label in rows}
        for _ in range(args.reps):
            for label, f in rows.items():
                res = time_both(lambda k: (targets[k], starts[k]), f, lambda raw: None, args.n, work)
                medians[label][0].append(np.median(res["tight"][0]))
                medians[label][1].append(np.median(res["interleaved"][0]))
        print(f"\n## {name}: N = {args.n}, {args.reps} passes; answers of both facades identical; "
              f"load average {os.getloadavg()[0]:.2f}\n")
        print("| call | tight median µs | interleaved median µs | interleaved / tight |")
        print("|---|---:|---:|---:|")
        for label, (t, i) in medians.items():
            t, i = float(np.median(t)) * 1e6, float(np.median(i)) * 1e6
            print(f"| {label} | {t:.2f} | {i:.2f} | {i / t:.2f} |", flush=True)
    info = _common.machine_info()
    print()
    for line in _common.machine_lines(info):
        print(line)


if __name__ == "__main__":
    main()
