"""ikgen's command line: build, compile, solve, check, plot, workspace. Errors: one line on stderr, exit code 2."""
from __future__ import annotations

import argparse
import json
import sys

import ikgen
from ikgen.errors import IkgenError

_EPILOG_MAIN = """examples:
  ikgen build robots/planar2r.yaml
  ikgen solve robots/planar2r.yaml --target 1 1 --guess 1.0472 1.0472 --method newton
  ikgen compile generated/ur5.py
  ikgen check
  ikgen solve robots/planar2r.yaml --target 1 1 --guess 1.0472 1.0472 --method newton --plot newton.png
  ikgen workspace robots/ur5.yaml --out ur5-workspace.png
"""
_EPILOG_BUILD = """example:
  ikgen build robots/planar2r.yaml robots/ur5.yaml      # writes generated/planar2r.py, generated/ur5.py
"""
_EPILOG_COMPILE = """compiles the generated module's kernels ahead of time (numba.pycc; needs gcc and the Python
headers) into the cache ($IKGEN_CACHE_DIR, default ~/.cache/ikgen). A program then loads the robot
without importing numba, ~0.15 s from start to its first solve:
  robot = ikgen.load("generated/ur5.py", compiled=True)
A rebuilt robot gets a new twin (the cache is keyed by the module's contents).

example:
  ikgen compile generated/ur5.py robots/planar2r.yaml
"""
_EPILOG_SOLVE = """targets:
  vector robots (FK-expression form): --target with one value per task coordinate
  pose robots (DH/URDF):  --target X Y Z                position only (orientation free)
                          --target X Y Z --quat X Y Z W  quaternion, (x, y, z, w) order
                          --target X Y Z --quat-wxyz W X Y Z
                          --target X Y Z --rpy R P Y     roll-pitch-yaw (rad), R = Rz(Y) Ry(P) Rx(R)
                          --matrix M00 M01 ... M33       the 4x4 T_base_tool, row by row (16 numbers)
pictures (need matplotlib: pip install 'ikgen[plot]'; written whether or not the solve converged):
  --plot FIG.png        the arm at every iterate, the target (red star), the base (black square),
                        next to the error per iteration on a log scale
  --plot-error FIG.png  the error per iteration alone
  --animate RUN.gif     one frame per iterate
exit code: 0 converged, 1 not converged, 2 bad input.

example (the lecture's 2R arm, target (1, 1), guess (pi/3, pi/3)):
  ikgen solve robots/planar2r.yaml --target 1 1 --guess 1.0472 1.0472 --method newton --json
  ikgen solve robots/planar2r.yaml --target 1 1 --guess 1.0472 1.0472 --method newton --tol 1e-5 \\
      --plot newton.png --animate newton.gif
"""
_EPILOG_CHECK = """example:
  ikgen check                    # every file in robots/ against generated/
exit code: 0 in sync, 1 stale (each stale file is named), 2 bad input.
"""
_EPILOG_PLOT = """draws one configuration: links, joints, the base (black square) and, with --target, the
target (red star; pose robots: its position X Y Z). Needs matplotlib: pip install 'ikgen[plot]'.

example (the lecture's 2R arm at its start guess, with the target (1, 1)):
  ikgen plot robots/planar2r.yaml --q 1.0472 1.0472 --target 1 1 --out start.png
"""
_EPILOG_WORKSPACE = """scatters the tool position of random configurations drawn uniformly within the joint limits
(planar arms: x-y; spatial arms: x-y, x-z and y-z projections). Needs matplotlib.

example:
  ikgen workspace robots/ur5.yaml --out ur5-workspace.png --samples 5000 --seed 1
"""


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (argparse prints the whole usage block first)."""

    def error(self, message):
        print(f"ikgen: error: {message} (see: {self.prog} --help)", file=sys.stderr)
        sys.exit(2)


def _parser():
    p = _Parser(prog="ikgen", description="Inverse kinematics by code generation: robot file -> "
                                "sympy -> numba kernels + a shared jitted Newton/DLS loop.",
                                epilog=_EPILOG_MAIN, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--version", action="version", version=f"ikgen {ikgen.__version__}")
    sub = p.add_subparsers(dest="command", metavar="{build,compile,solve,check,plot,workspace}")

    b = sub.add_parser("build", help="generate numba kernels for robot files", epilog=_EPILOG_BUILD,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    b.add_argument("files", nargs="+", metavar="FILE", help="robot files (.yaml, .urdf)")
    b.add_argument("--out", default="generated", metavar="DIR", help="output folder (default: generated/)")
    b.add_argument("--base", metavar="LINK", help="URDF: the chain's base link (default: the root)")
    b.add_argument("--tip", metavar="LINK", help="URDF: the chain's tip link (default: the only leaf)")
    b.add_argument("--quiet", action="store_true", help="print nothing on success")

    k = sub.add_parser("compile", help="compile generated modules ahead of time (start without numba)",
                       epilog=_EPILOG_COMPILE, formatter_class=argparse.RawDescriptionHelpFormatter)
    k.add_argument("files", nargs="+", metavar="FILE", help="generated modules (.py) or robot files (.yaml, .urdf)")
    k.add_argument("--base", metavar="LINK", help="URDF: the chain's base link")
    k.add_argument("--tip", metavar="LINK", help="URDF: the chain's tip link")
    k.add_argument("--quiet", action="store_true", help="print nothing on success")

    s = sub.add_parser("solve", help="solve one IK problem", epilog=_EPILOG_SOLVE,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    s.add_argument("file", metavar="FILE", help="robot file (.yaml, .urdf) or generated module (.py)")
    s.add_argument("--target", nargs="+", type=float, metavar="V", help="target task values")
    s.add_argument("--quat", nargs=4, type=float, metavar=("X", "Y", "Z", "W"), help="orientation, (x, y, z, w)")
    s.add_argument("--quat-wxyz", nargs=4, type=float, metavar=("W", "X", "Y", "Z"), help="orientation, (w, x, y, z)")
    s.add_argument("--rpy", nargs=3, type=float, metavar=("R", "P", "Y"), help="orientation, roll pitch yaw (rad)")
    s.add_argument("--matrix", nargs=16, type=float, metavar="M", help="4x4 target pose, row-major")
    s.add_argument("--guess", nargs="+", type=float, metavar="Q", help="start configuration (default: mid-limits)")
    s.add_argument("--method", choices=("dls", "newton"), default="dls", help="dls (default) or newton")
    s.add_argument("--tol", type=float, default=1e-10, help="tolerance (default 1e-10)")
    s.add_argument("--max-iter", type=int, default=None, help="iteration budget (newton 100, dls 5000)")
    s.add_argument("--restarts", type=int, default=None, help="random restarts (newton 0, dls 500)")
    s.add_argument("--seed", type=int, default=0, help="seed of the restarts (default 0)")
    s.add_argument("--no-start-table", action="store_true",
                   help="dls: always start from --guess (default: from the module's start-table entry "
                        "nearest the target when it is nearer than the guess)")
    s.add_argument("--no-closed-form", action="store_true",
                   help="dls: numeric starts only (default: arms with a closed-form IK, e.g. the UR family, "
                        "start from its exact answer nearest the guess)")
    s.add_argument("--compiled", action="store_true",
                   help="solve on the module's compiled twin (compiled first when missing; see: ikgen compile)")
    s.add_argument("--base", metavar="LINK", help="URDF: base link")
    s.add_argument("--tip", metavar="LINK", help="URDF: tip link")
    s.add_argument("--timeout", type=float, default=None, metavar="S",
                   help="wall-time budget for restarts, in seconds (default: iterations only)")
    s.add_argument("--all", action="store_true",
                   help="print every distinct solution found from --attempts random starts (verified by FK)")
    s.add_argument("--attempts", type=int, default=64, metavar="N", help="random starts for --all (default 64)")
    s.add_argument("--json", action="store_true", help="print one JSON object")
    s.add_argument("--plot", metavar="FIG", help="write the iterates + error figure (.png, .svg, .pdf)")
    s.add_argument("--plot-error", metavar="FIG", help="write the error-per-iteration figure")
    s.add_argument("--animate", metavar="GIF", help="write a GIF, one frame per iterate")

    c = sub.add_parser("check", help="fail when generated/ does not match robots/", epilog=_EPILOG_CHECK,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    c.add_argument("files", nargs="*", metavar="FILE", help="robot files (default: every file in robots/)")
    c.add_argument("--out", default="generated", metavar="DIR", help="generated folder (default: generated/)")
    c.add_argument("--rebuild", action="store_true", help="regenerate in memory and compare bytes (slower)")

    pl = sub.add_parser("plot", help="draw one configuration", epilog=_EPILOG_PLOT,
                        formatter_class=argparse.RawDescriptionHelpFormatter)
    pl.add_argument("file", metavar="FILE", help="robot file (.yaml, .urdf) or generated module (.py)")
    pl.add_argument("--q", nargs="+", type=float, required=True, metavar="Q", help="joint values (rad or m)")
    pl.add_argument("--target", nargs="+", type=float, metavar="V", help="also draw this target")
    pl.add_argument("--out", required=True, metavar="FIG", help="output picture (.png, .svg, .pdf)")
    pl.add_argument("--base", metavar="LINK", help="URDF: base link")
    pl.add_argument("--tip", metavar="LINK", help="URDF: tip link")

    w = sub.add_parser("workspace", help="scatter the reachable tool positions", epilog=_EPILOG_WORKSPACE,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    w.add_argument("file", metavar="FILE", help="robot file (.yaml, .urdf) or generated module (.py)")
    w.add_argument("--out", required=True, metavar="FIG", help="output picture (.png, .svg, .pdf)")
    w.add_argument("--samples", type=int, default=2000, metavar="N", help="configurations to draw (default 2000)")
    w.add_argument("--seed", type=int, default=0, help="seed of the sampling (default 0)")
    w.add_argument("--base", metavar="LINK", help="URDF: base link")
    w.add_argument("--tip", metavar="LINK", help="URDF: tip link")
    w.add_argument("--quiet", action="store_true", help="no progress bar, print nothing on success")
    return p






def _target_from_args(robot, args):
    from ikgen.runtime.targets import pose

    if args.matrix is not None:
        if args.target or args.quat or args.quat_wxyz or args.rpy:
            raise ikgen.SolverInputError("--matrix gives the whole pose; do not combine it with --target/--quat/--rpy")
        import numpy as np

        return np.array(args.matrix).reshape(4, 4)
    if not args.target:
        raise ikgen.SolverInputError("--target: required (or --matrix for a pose robot)")
    orientation = args.quat or args.quat_wxyz or args.rpy
    if robot.task != "pose":
        if orientation:
            raise ikgen.SolverInputError(f"--quat/--rpy: robot '{robot.name}' has a {robot.task} task "
                                         f"{robot.task_names}; give --target only")
        return args.target
    if len(args.target) != 3:
        raise ikgen.SolverInputError(f"--target: a pose robot takes X Y Z (and --quat/--rpy), "
                                     f"found {len(args.target)} values")
    if not orientation:
        return args.target
    return pose(args.target, quat_xyzw=args.quat, quat_wxyz=args.quat_wxyz, rpy=args.rpy)


def _cmd_build(args):
    from ikgen.progress import Progress

    with Progress("build", enabled=not args.quiet) as progress:
        results = ikgen.build(args.files, out_dir=args.out, base=args.base, tip=args.tip, progress=progress)
    if not args.quiet:
        for r in results:
            print(f"{r.output}: {'written' if r.changed else 'up to date'} (from {r.source})")
    return 0


def _load_compiled(args):
    """The robot on its compiled twin, with a progress line while a missing twin compiles (20-50 s)."""
    from ikgen.api import cached_module
    from ikgen.runtime.twin import load_twin
    from ikgen.progress import Progress

    path = args.file if args.file.endswith(".py") else cached_module(args.file, args.base, args.tip)
    with Progress("compile") as progress:
        return load_twin(path, stage=lambda name: progress(0, 1, f"{args.file}: {name}")).robot


def _cmd_compile(args):
    from ikgen.api import cached_module
    from ikgen.twin_build import timed_compile
    from ikgen.progress import Progress

    paths = [f if f.endswith(".py") else cached_module(f, args.base, args.tip) for f in args.files]
    for i, (source, path) in enumerate(zip(args.files, paths)):
        with Progress("compile", enabled=not args.quiet) as progress:
            def stage(name, i=i, source=source):
                progress(i, len(paths), f"{source}: {name}")
            folder, seconds, compiled_now = timed_compile(path, stage=stage)
        if not args.quiet:
            print(f"{source}: {f'compiled in {seconds:.1f} s' if compiled_now else 'up to date'} -> {folder}")
    return 0


#: Python argument names in SolverInputError messages -> the solve flags that set them.
_FLAGS = {"q0": "--guess", "max_iter": "--max-iter", "max_restarts": "--restarts", "tol": "--tol",
          "seed": "--seed", "method": "--method", "quat_xyzw": "--quat", "quat_wxyz": "--quat-wxyz",
          "rpy": "--rpy", "position": "--target", "timeout": "--timeout", "attempts": "--attempts"}


def _cmd_solve(args):
    pictures = args.plot or args.plot_error or args.animate
    if pictures:
        from ikgen import plot

        plot.require()  # before the solve: a missing extra or a bad file name is a one-line error, not a lost run
        for path in (args.plot, args.plot_error):
            if path:
                plot.check_path(path)
        if args.animate:
            plot.check_path(args.animate, gif=True)
    robot = _load_compiled(args) if args.compiled else ikgen.load(args.file, base=args.base, tip=args.tip)
    try:
        target = _target_from_args(robot, args)
        if args.all:
            if pictures:
                raise ikgen.SolverInputError("--all: pictures show one solve; drop --plot/--animate or --all")
            return _print_all(robot, robot.ik_all(target, attempts=args.attempts, seed=args.seed, tol=args.tol),
                              args.json)
        result = robot.ik(target, q0=args.guess, method=args.method, tol=args.tol, max_iter=args.max_iter,
                          max_restarts=args.restarts, seed=args.seed, history=bool(pictures), timeout=args.timeout,
                          start_table=not args.no_start_table, closed_form=not args.no_closed_form)
    except ikgen.SolverInputError as exc:
        name, sep, rest = str(exc).partition(": ")
        flag = _FLAGS.get(name) or ("target" == name and ("--matrix" if args.matrix is not None else "--target"))
        raise ikgen.SolverInputError(f"{flag}: {rest}" if sep and flag else str(exc)) from None
    written = []
    if args.plot:
        written.append(plot.save(plot.solve_figure(result, robot, target, tol=args.tol), args.plot))
    if args.plot_error:
        written.append(plot.save(plot.error_figure(result, tol=args.tol), args.plot_error))
    if args.animate:
        written.append(plot.animate(result, robot, target, args.animate))
    if args.json:
        data = result.to_dict()
        data.pop("history", None)  # the JSON stays what it was without pictures
        data.pop("history_error", None)
        data["joint_names"] = list(robot.joint_names)
        print(json.dumps(data))
    else:
        print(f"{robot.name}: {result.status} after {result.iterations} iteration(s), "
              f"{result.restarts} restart(s); error {result.error:.3g}")
        for name, value in zip(robot.joint_names, result.q):
            print(f"  {name} = {value:.12g}")
        for path in written:
            print(f"wrote {path}")
    return 0 if result.converged else 1


def _print_all(robot, solutions, as_json):
    if as_json:
        print(json.dumps({"joint_names": list(robot.joint_names), "count": len(solutions),
                          "solutions": [s.to_dict() for s in solutions]}))
    else:
        print(f"{robot.name}: {len(solutions)} distinct solution(s)")
        for i, s in enumerate(solutions):
            print(f"  [{i}] " + "  ".join(f"{n}={v:.9g}" for n, v in zip(robot.joint_names, s.q))
                  + f"   error {s.error:.2g}")
    return 0 if solutions else 1


def _cmd_plot(args):
    from ikgen import plot

    plot.check_path(args.out)
    robot = ikgen.load(args.file, base=args.base, tip=args.tip)
    if len(args.q) != robot.dof:
        raise ikgen.SolverInputError(f"--q: robot '{robot.name}' has {robot.dof} joints {robot.joint_names}, "
                                     f"found {len(args.q)} values")
    plot.save(plot.configuration_figure(robot, args.q, target=args.target), args.out)
    print(f"wrote {args.out}")
    return 0


def _cmd_workspace(args):
    from ikgen import plot
    from ikgen.progress import Progress

    plot.check_path(args.out)
    if args.samples < 1:
        raise ikgen.SolverInputError(f"--samples: expected a positive integer, found {args.samples}")
    robot = ikgen.load(args.file, base=args.base, tip=args.tip)
    with Progress("sampling", enabled=not args.quiet) as progress:
        fig = plot.workspace_figure(robot, n=args.samples, seed=args.seed, progress=progress)
    plot.save(fig, args.out)
    if not args.quiet:
        print(f"wrote {args.out} ({args.samples} configurations of {robot.name})")
    return 0


def _cmd_check(args):
    problems = ikgen.check(args.files or None, out_dir=args.out, rebuild=args.rebuild)
    for line in problems:
        print(line)
    if not problems:
        print(f"{args.out}/ is up to date")
    return 1 if problems else 0


def main(argv=None) -> int:
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help/--version (0) or _Parser.error, which printed its one line (2)
        return 0 if exc.code in (0, None) else 2
    if args.command is None:
        parser.print_help()
        return 2
    try:
        commands = {"build": _cmd_build, "compile": _cmd_compile, "solve": _cmd_solve, "check": _cmd_check,
                    "plot": _cmd_plot, "workspace": _cmd_workspace}
        return commands[args.command](args)
    except IkgenError as exc:
        print(f"ikgen: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("ikgen: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
