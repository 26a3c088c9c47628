"""ikgen reach: a reachability map into a Zarr store (or a Reuleaux HDF5 file), on Dask or here."""
from __future__ import annotations

import argparse
import os

from ikgen.cli.args import add_chain_flags, integer, load_robot, number
from ikgen.errors import IkgenError

EPILOG = """computes, per voxel of a box around the arm and per tool orientation of a fixed set (a
Fibonacci sphere of approach directions x rolls), whether IK reaches the pose; per voxel the
reachability index (% of orientations reached) and the manipulability at the answers. With
--workers or --scheduler the chunks run on Dask (pip install 'ikgen[scale]'); otherwise in this
process on all cores. The map is the same bit for bit either way, and a stopped run resumes when
the same command is run again. docs/reach.md describes the store.

examples:
  ikgen reach robots/ur5.yaml --resolution 0.05 --orientations 64 --out ur5.zarr --plot ur5-reach.png
  ikgen reach robots/ur5.yaml --resolution 0.05 --out ur5.zarr --workers 2
  ikgen reach robots/ur5.yaml --resolution 0.05 --out ur5.zarr --scheduler tcp://10.0.0.5:8786
  ikgen reach robots/ur5.yaml --resolution 0.05 --format reuleaux-h5 --out ur5.h5
"""


def add_parser(sub) -> None:
    p = sub.add_parser("reach", help="compute a reachability map", epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file", metavar="FILE", help="robot file (.yaml, .urdf, .xml URDF or MJCF, .xacro with --allow-xacro), rd:NAME, or generated module (.py)")
    p.add_argument("--resolution", type=number, required=True, metavar="M", help="voxel size (m), e.g. 0.05")
    p.add_argument("--orientations", type=integer, default=64, metavar="K", help="orientations per voxel (default 64)")
    p.add_argument("--out", required=True, metavar="PATH", help="the map: a Zarr store (.zarr) or, with "
                   "--format reuleaux-h5, an HDF5 file (the Zarr store is then PATH.zarr)")
    p.add_argument("--format", choices=("zarr", "reuleaux-h5"), default="zarr")
    p.add_argument("--bounds", nargs=6, type=number, metavar=("XMIN", "XMAX", "YMIN", "YMAX", "ZMIN", "ZMAX"),
                   help="the box in the base frame (m); default: the FK-sampled workspace's box")
    p.add_argument("--workers", type=integer, metavar="N", help="run on an embedded Dask cluster of N processes")
    p.add_argument("--scheduler", metavar="ADDR", help="run on this Dask scheduler (tcp://host:8786)")
    p.add_argument("--seed", type=integer, default=0, help="seed (problem i uses seed + i; default 0)")
    p.add_argument("--chunk", type=integer, default=32768, metavar="P", help="problems per task (default 32768)")
    p.add_argument("--max-restarts", type=integer, default=2, metavar="R",
                   help="the failure budget: restarts per target (default 2; the solver's own default is 500)")
    p.add_argument("--max-problems", type=integer, default=200_000_000, metavar="N",
                   help="refuse grids of more voxels x orientations (default 200000000)")
    p.add_argument("--no-envelope", action="store_true", help="solve every voxel (no FK-sampled envelope)")
    p.add_argument("--no-closed-form", action="store_true",
                   help="solve targets the closed form proves unreachable too")
    p.add_argument("--keep-q", action="store_true", help="store the joint values of every answer")
    p.add_argument("--overwrite", action="store_true", help="replace a store of other settings at --out")
    p.add_argument("--plot", metavar="FIG", help="draw slices of the reachability index into FIG (.png)")
    p.add_argument("--quiet", action="store_true", help="no progress bar, print nothing on success")
    add_chain_flags(p)


def run(args) -> int:
    from ikgen.progress import Progress
    from ikgen.reach import MAP_OPTIONS
    from ikgen.reach import run as runs
    from ikgen.runtime.options import bounded_int

    if args.plot:
        from ikgen import plot

        plot.check_path(args.plot)
    out = args.out
    store = out
    if args.format == "reuleaux-h5":
        if not out.lower().endswith((".h5", ".hdf5")):
            raise IkgenError(f"--out {out}: a Reuleaux map is an HDF5 file; name it *.h5")
        store = out + ".zarr"
    folder = os.path.dirname(os.path.abspath(out))
    if not os.path.isdir(folder):
        raise IkgenError(f"--out {out}: folder {folder} does not exist")
    budget = MAP_OPTIONS.replace(max_restarts=bounded_int("--max-restarts", args.max_restarts, 0, 100_000))
    robot = load_robot(args)
    show = not args.quiet
    with Progress("reach", enabled=show) as progress:
        rmap = runs.map(robot, resolution=args.resolution, orientations=args.orientations,
                        bounds="auto" if args.bounds is None else args.bounds, store=store,
                        scheduler=args.scheduler, workers=args.workers, seed=args.seed, options=budget,
                        chunk=args.chunk, keep_q=args.keep_q, envelope=not args.no_envelope,
                        closed_form=not args.no_closed_form, max_problems=args.max_problems,
                        overwrite=args.overwrite, progress=(progress if progress.enabled else None)
                        if args.workers is None and args.scheduler is None else (show and progress.enabled))
    if args.format == "reuleaux-h5":
        from ikgen.reach.export import export_reuleaux

        export_reuleaux(rmap, out)
    if args.plot:
        from ikgen.reach.plot import save_slices

        save_slices(rmap, args.plot)
    if show:
        s = rmap.attrs["summary"]
        print(f"wrote {out}: {robot.name}, {rmap.grid.shape[0]} x {rmap.grid.shape[1]} x {rmap.grid.shape[2]} voxels "
              f"of {rmap.grid.resolution:g} m x {len(rmap.rotations)} orientations; {s['reached']} of "
              f"{s['problems']} poses reached, {s['voxels_reachable']} voxels reachable"
              + (f"; slices in {args.plot}" if args.plot else ""))
    return 0
