"""ikgen solve: one IK problem (or every distinct solution with --all), its answer printed or as
JSON, optionally with pictures of the iterates."""
from __future__ import annotations

import argparse
import json

import ikgen
from ikgen.cli.args import add_chain_flags, integer, load_robot, lock_pair, number
from ikgen.runtime.options import check_attempts

EPILOG = """targets:
  vector robots (FK-expression form): --target with one value per task coordinate
  pose robots (DH/URDF):  --target X Y Z                position only (orientation free)
                          --target X Y Z --quat X Y Z W  quaternion, (x, y, z, w) order
                          --target X Y Z --quat-wxyz W X Y Z
                          --target X Y Z --rpy R P Y     roll-pitch-yaw (rad), R = Rz(Y) Ry(P) Rx(R)
                          --matrix M00 M01 ... M33       the 4x4 T_base_tool, row by row (16 numbers)
  numbers may be constant expressions of the robot-file grammar: pi/3, -pi/2, sqrt(2)/2, 1e-3
pictures (need matplotlib: pip install 'ikgen[plot]'; written whether or not the solve converged):
  --plot FIG.png        the arm at every iterate, the target (red star), the base (black square),
                        next to the error per iteration on a log scale
  --plot-error FIG.png  the error per iteration alone
  --animate RUN.gif     one frame per iterate
which answer (7-DOF arms; see docs/redundancy.md):
  --rest Q1 ... Qn      pull the answer toward this posture in the Jacobian's null space
  --rest-weight W       weight of the rest term against --limit-margin (default 1)
  --limit-margin        keep joints away from their limits the same way
  --lock NAME=VALUE     hold a joint at exactly VALUE, solve the others (repeatable)
  --max-step S          refuse answers that move some joint farther than S from --guess
exit code: 0 converged, 1 not converged, 2 bad input.

example (the lecture's 2R arm, target (1, 1), guess (pi/3, pi/3)):
  ikgen solve robots/planar2r.yaml --target 1 1 --guess pi/3 pi/3 --method newton --json
  ikgen solve robots/planar2r.yaml --target 1 1 --guess pi/3 pi/3 --method newton --tol 1e-5 \\
      --plot newton.png --animate newton.gif
examples of the answer choice (Panda):
  ikgen solve robots/panda.yaml --target 0.4 0.1 0.5 --rpy pi 0 0 --rest 0 0 0 -1.5 0 1.8 0.8 --rest-weight 1
  ikgen solve robots/panda.yaml --target 0.4 0.1 0.5 --rpy pi 0 0 --limit-margin
  ikgen solve robots/panda.yaml --target 0.4 0.1 0.5 --rpy pi 0 0 --lock panda_joint7=0.3
  ikgen solve robots/panda.yaml --target 0.4 0.1 0.5 --rpy pi 0 0 --guess 0 0 0 -1.5 0 1.8 0.8 --max-step 0.5
"""

#: Python argument names in SolverInputError messages -> the solve flags that set them.
FLAGS = {"q0": "--guess", "max_iter": "--max-iter", "max_restarts": "--restarts", "tol": "--tol",
         "seed": "--seed", "method": "--method", "quat_xyzw": "--quat", "quat_wxyz": "--quat-wxyz",
         "rpy": "--rpy", "position": "--target", "timeout": "--timeout", "attempts": "--attempts", "rest": "--rest",
         "rest_weight": "--rest-weight", "locked": "--lock", "free": "--lock", "max_step": "--max-step"}


def add_parser(sub) -> None:
    s = sub.add_parser("solve", help="solve one IK problem", epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    s.add_argument("file", metavar="FILE", help="robot file (.yaml, .urdf, .xml URDF or MJCF, .xacro with --allow-xacro), rd:NAME, or generated module (.py)")
    s.add_argument("--target", nargs="+", type=number, metavar="V", help="target task values")
    s.add_argument("--quat", nargs=4, type=number, metavar=("X", "Y", "Z", "W"), help="orientation, (x, y, z, w)")
    s.add_argument("--quat-wxyz", nargs=4, type=number, metavar=("W", "X", "Y", "Z"),
                   help="orientation, (w, x, y, z)")
    s.add_argument("--rpy", nargs=3, type=number, metavar=("R", "P", "Y"), help="orientation, roll pitch yaw (rad)")
    s.add_argument("--matrix", nargs=16, type=number, metavar="M", help="4x4 target pose, row-major")
    s.add_argument("--guess", nargs="+", type=number, metavar="Q", help="start configuration (default: mid-limits)")
    s.add_argument("--method", choices=("dls", "newton"), default="dls", help="dls (default) or newton")
    s.add_argument("--tol", type=number, default=1e-10, help="tolerance (default 1e-10)")
    s.add_argument("--max-iter", type=integer, default=None, help="iteration budget (newton 100, dls 5000)")
    s.add_argument("--restarts", type=integer, default=None, help="random restarts (newton 0, dls 500)")
    s.add_argument("--seed", type=integer, default=0, help="seed of the restarts (default 0)")
    s.add_argument("--no-start-table", action="store_true",
                   help="dls: always start from --guess (default: from the module's start-table entry "
                        "nearest the target when it is nearer than the guess)")
    s.add_argument("--no-closed-form", action="store_true",
                   help="dls: numeric starts only (default: arms with a closed-form IK, e.g. the UR family, "
                        "start from its exact answer nearest the guess)")
    s.add_argument("--compiled", action="store_true",
                   help="solve on the module's compiled twin (compiled first when missing; see: ikgen compile)")
    add_chain_flags(s)
    s.add_argument("--timeout", type=number, default=None, metavar="S",
                   help="wall-time budget for restarts, in seconds (default: iterations only)")
    s.add_argument("--rest", nargs="+", type=number, metavar="Q", help="rest posture (null-space pull toward it)")
    s.add_argument("--rest-weight", type=number, default=1.0, metavar="W",
                   help="weight of --rest against --limit-margin (default 1)")
    s.add_argument("--limit-margin", action="store_true", help="keep joints away from their limits (null space)")
    s.add_argument("--lock", action="append", type=lock_pair, metavar="NAME=VALUE",
                   help="hold joint NAME at VALUE (repeatable), e.g. --lock panda_joint7=0.3")
    s.add_argument("--max-step", type=number, default=None, metavar="S",
                   help="refuse answers moving a joint farther than S (rad or m) from --guess")
    s.add_argument("--all", action="store_true",
                   help="print every distinct solution (verified by FK): an arm's closed form, else --attempts random "
                        "starts; with one --lock, the joint held (a 7-DOF arm's free-joint closed form)")
    s.add_argument("--attempts", type=integer, default=64, metavar="N", help="random starts for --all (default 64)")
    s.add_argument("--json", action="store_true", help="print one JSON object")
    s.add_argument("--plot", metavar="FIG", help="write the iterates + error figure (.png, .svg, .pdf)")
    s.add_argument("--plot-error", metavar="FIG", help="write the error-per-iteration figure")
    s.add_argument("--animate", metavar="GIF", help="write a GIF, one frame per iterate")


def options_from_args(args, history=False):
    """The IKOptions that the solve flags describe."""
    from ikgen.runtime.options import IKOptions

    return IKOptions(method=args.method, tol=args.tol, max_iter=args.max_iter, max_restarts=args.restarts,
                     seed=args.seed, history=history, timeout=args.timeout, start_table=not args.no_start_table,
                     closed_form=not args.no_closed_form, rest=args.rest, rest_weight=args.rest_weight,
                     limit_margin=args.limit_margin, locked=tuple(args.lock) if args.lock else None,
                     max_step=args.max_step)


def target_from_args(robot, args):
    """The target the flags give: a vector, a position, or a pose (a 4x4 array)."""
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


def run(args) -> int:
    pictures = args.plot or args.plot_error or args.animate
    if pictures:
        from ikgen import plot

        plot.require()  # before the solve: a missing extra or a bad file name is a one-line error, not a lost run
        for path in (args.plot, args.plot_error):
            if path:
                plot.check_path(path)
        if args.animate:
            plot.check_path(args.animate, gif=True)
    try:  # every number flag is checked before the robot loads (which may compile for a while)
        options = options_from_args(args, history=bool(pictures))
        check_attempts(args.attempts)
    except ikgen.SolverInputError as exc:
        raise _with_flag(exc, args) from None
    if args.compiled:
        from ikgen.cli.compile import load_compiled

        robot = load_compiled(args)
    else:
        robot = load_robot(args)
    try:
        target = target_from_args(robot, args)
        if args.all:
            if pictures:
                raise ikgen.SolverInputError("--all: pictures show one solve; drop --plot/--animate or --all")
            free = None
            if args.lock:  # --all with --lock: every answer with that joint held (ik_all's free joint)
                if len(args.lock) != 1:
                    raise ikgen.SolverInputError("--lock: --all holds one joint; give --lock once")
                free = dict(options.locked)
            solutions = robot.ik_all(target, attempts=args.attempts, free=free, tol=options.tol, seed=options.seed)
            return _print_all(robot, solutions, args.json)
        result = robot.ik(target, q0=args.guess, options=options)
    except ikgen.SolverInputError as exc:
        raise _with_flag(exc, args) from None
    written = []
    if args.plot:
        written.append(plot.save(plot.solve_figure(result, robot, target, tol=args.tol), args.plot))
    if args.plot_error:
        written.append(plot.save(plot.error_figure(result, tol=args.tol), args.plot_error))
    if args.animate:
        written.append(plot.animate(result, robot, target, args.animate))
    if args.json:
        data = result.to_dict()
        data.pop("history", None)  # the JSON stays the same with or without pictures
        data.pop("history_error", None)
        data["joint_names"] = list(robot.joint_names)
        data["choice"] = {"rest": None if options.rest is None else list(options.rest),
                          "rest_weight": options.rest_weight, "limit_margin": options.limit_margin,
                          "locked": dict(options.locked) if options.locked else {}, "max_step": options.max_step}
        print(json.dumps(data))
    else:
        print(f"{robot.name}: {result.status} after {result.iterations} iteration(s), "
              f"{result.restarts} restart(s); error {result.error:.3g}")
        for name, value in zip(robot.joint_names, result.q):
            print(f"  {name} = {value:.12g}")
        for path in written:
            print(f"wrote {path}")
    return 0 if result.converged else 1


def _with_flag(exc, args) -> ikgen.SolverInputError:
    """The error with the Python argument it names ("tol: ...") replaced by its flag ("--tol: ...")."""
    name, sep, rest = str(exc).partition(": ")
    flag = FLAGS.get(name) or ("target" == name and ("--matrix" if args.matrix is not None else "--target"))
    return ikgen.SolverInputError(f"{flag}: {rest}" if sep and flag else str(exc))


BRANCH_NAMES = ("shoulder", "elbow", "wrist")


def _print_all(robot, solutions, as_json) -> int:
    branches = solutions.branches  # (k, 3) shoulder, elbow, wrist signs where the closed form names them
    if as_json:
        rows = [s.to_dict() for s in solutions]
        if branches is not None:
            for row, b in zip(rows, branches):
                row["branch"] = dict(zip(BRANCH_NAMES, (int(x) for x in b)))
        print(json.dumps({"joint_names": list(robot.joint_names), "count": len(solutions),
                          "complete": bool(solutions.complete), "method": solutions.method, "solutions": rows}))
    else:
        print(f"{robot.name}: {len(solutions)} distinct solution(s)"
              + (" (the complete set)" if solutions.complete else ""))
        for i, s in enumerate(solutions):
            label = "" if branches is None else "   " + " ".join(
                f"{n}{'+' if x > 0 else '-'}" for n, x in zip(BRANCH_NAMES, branches[i]))
            print(f"  [{i}] " + "  ".join(f"{n}={v:.9g}" for n, v in zip(robot.joint_names, s.q))
                  + f"   error {s.error:.2g}" + label)
    return 0 if solutions else 1
