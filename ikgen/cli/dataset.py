"""ikgen dataset: (q, pose) pairs from FK sampling into a Zarr store, optionally re-solved by IK."""
from __future__ import annotations

import argparse
import os

from ikgen.cli.args import add_chain_flags, integer, load_robot
from ikgen.errors import IkgenError

EPILOG = """samples configurations uniformly within the joint limits (sample i from block i // 4096 of the
seed: the same dataset for any chunking or worker count) and stores each with its FK pose.
--ik-verified solves each pose again from a random start and stores the answer, its status and
whether its FK matches the pose. docs/reach.md describes the store.

example:
  ikgen dataset robots/panda.yaml --samples 1000000 --out panda-pairs.zarr --ik-verified
"""


def add_parser(sub) -> None:
    p = sub.add_parser("dataset", help="write IK training pairs (q, pose)", epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file", metavar="FILE", help="robot file (.yaml, .urdf, .xml URDF or MJCF, .xacro with --allow-xacro), rd:NAME, or generated module (.py)")
    p.add_argument("--samples", type=integer, required=True, metavar="N", help="pairs to write")
    p.add_argument("--out", required=True, metavar="PATH", help="the Zarr store to write (.zarr)")
    p.add_argument("--ik-verified", action="store_true", help="re-solve each pose by IK from a random start")
    p.add_argument("--seed", type=integer, default=0, help="seed (default 0)")
    p.add_argument("--chunk", type=integer, default=65536, metavar="N", help="samples per task (default 65536)")
    p.add_argument("--workers", type=integer, metavar="N", help="run on an embedded Dask cluster of N processes")
    p.add_argument("--scheduler", metavar="ADDR", help="run on this Dask scheduler (tcp://host:8786)")
    p.add_argument("--overwrite", action="store_true", help="replace a store of other settings at --out")
    p.add_argument("--quiet", action="store_true", help="no progress bar, print nothing on success")
    add_chain_flags(p)


def run(args) -> int:
    from ikgen.progress import Progress
    from ikgen.reach.pairs import dataset

    folder = os.path.dirname(os.path.abspath(args.out))
    if not os.path.isdir(folder):
        raise IkgenError(f"--out {args.out}: folder {folder} does not exist")
    robot = load_robot(args)
    with Progress("dataset", enabled=not args.quiet) as progress:
        local = args.workers is None and args.scheduler is None
        dataset(robot, args.samples, args.out, seed=args.seed, ik_verified=args.ik_verified, chunk=args.chunk,
                scheduler=args.scheduler, workers=args.workers, overwrite=args.overwrite,
                progress=(progress if progress.enabled else None) if local else progress.enabled)
    if not args.quiet:
        print(f"wrote {args.out}: {args.samples} pairs of {robot.name}" + (" (IK-verified)" if args.ik_verified else ""))
    return 0
