"""ikgen plot and ikgen workspace: pictures of one configuration and of the reachable positions."""
from __future__ import annotations

import argparse

import ikgen
from ikgen._text import short_repr
from ikgen.cli.args import add_chain_flags, integer, load_robot, number
from ikgen.runtime.options import check_seed

MAX_SAMPLES = 10_000_000  # a workspace picture needs thousands; more is a typo (and minutes of sampling)

EPILOG_PLOT = """draws one configuration: links, joints, the base (black square) and, with --target, the
target (red star; pose robots: its position X Y Z). Needs matplotlib: pip install 'ikgen[plot]'.
Numbers may be constant expressions (pi/3, -pi/2, sqrt(2)/2).

example (the lecture's 2R arm at its start guess, with the target (1, 1)):
  ikgen plot robots/planar2r.yaml --q pi/3 pi/3 --target 1 1 --out start.png
"""
EPILOG_WORKSPACE = """scatters the tool position of random configurations drawn uniformly within the joint limits
(planar arms: x-y; spatial arms: x-y, x-z and y-z projections). Needs matplotlib.

example:
  ikgen workspace robots/ur5.yaml --out ur5-workspace.png --samples 5000 --seed 1
"""


def add_parsers(sub) -> None:
    pl = sub.add_parser("plot", help="draw one configuration", epilog=EPILOG_PLOT,
                        formatter_class=argparse.RawDescriptionHelpFormatter)
    pl.add_argument("file", metavar="FILE", help="robot file (.yaml, .urdf, .xml URDF or MJCF, .xacro with --allow-xacro), rd:NAME, or generated module (.py)")
    pl.add_argument("--q", nargs="+", type=number, required=True, metavar="Q", help="joint values (rad or m)")
    pl.add_argument("--target", nargs="+", type=number, metavar="V", help="also draw this target")
    pl.add_argument("--out", required=True, metavar="FIG", help="output picture (.png, .svg, .pdf)")
    add_chain_flags(pl)

    w = sub.add_parser("workspace", help="scatter the reachable tool positions", epilog=EPILOG_WORKSPACE,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    w.add_argument("file", metavar="FILE", help="robot file (.yaml, .urdf, .xml URDF or MJCF, .xacro with --allow-xacro), rd:NAME, or generated module (.py)")
    w.add_argument("--out", required=True, metavar="FIG", help="output picture (.png, .svg, .pdf)")
    w.add_argument("--samples", type=integer, default=2000, metavar="N", help="configurations to draw (default 2000)")
    w.add_argument("--seed", type=integer, default=0, help="seed of the sampling (default 0)")
    add_chain_flags(w)
    w.add_argument("--quiet", action="store_true", help="no progress bar, print nothing on success")


def run_plot(args) -> int:
    from ikgen import plot

    plot.check_path(args.out)
    robot = load_robot(args)
    if len(args.q) != robot.dof:
        raise ikgen.SolverInputError(f"--q: robot '{robot.name}' has {robot.dof} joints {robot.joint_names}, "
                                     f"found {len(args.q)} values")
    try:
        figure = plot.configuration_figure(robot, args.q, target=args.target)
    except ikgen.SolverInputError as exc:  # name the flag: "q: ..." is "--q: ..." here
        name, sep, rest = str(exc).partition(": ")
        raise ikgen.SolverInputError(f"--{name}: {rest}" if sep and name in ("q", "target") else str(exc)) from None
    plot.save(figure, args.out)
    print(f"wrote {args.out}")
    return 0


def run_workspace(args) -> int:
    from ikgen import plot
    from ikgen.progress import Progress

    plot.check_path(args.out)
    if args.samples < 1:
        raise ikgen.SolverInputError(f"--samples: expected a positive integer, found {short_repr(args.samples)}")
    if args.samples > MAX_SAMPLES:
        raise ikgen.SolverInputError(f"--samples: at most {MAX_SAMPLES} configurations, found {short_repr(args.samples)}")
    seed = check_seed(args.seed, "--seed") % 2**64  # numpy's seeds are unsigned: -1 is 2**64 - 1, as in solve
    robot = load_robot(args)
    with Progress("sampling", enabled=not args.quiet) as progress:
        fig = plot.workspace_figure(robot, n=args.samples, seed=seed, progress=progress)
    plot.save(fig, args.out)
    if not args.quiet:
        print(f"wrote {args.out} ({args.samples} configurations of {robot.name})")
    return 0
