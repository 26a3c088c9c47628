"""ikgen build: robot files -> generated modules."""
from __future__ import annotations

import argparse

import ikgen
from ikgen.cli.args import XACRO_WARNING, add_chain_flags, source_flags

EPILOG = """examples:
  ikgen build robots/planar2r.yaml robots/ur5.yaml      # writes generated/planar2r.py, generated/ur5.py
  ikgen build arm.xml --base link0 --tip attachment_site  # MJCF, compiled by MuJoCo (pip install 'ikgen[mjcf]')
  ikgen build rd:panda_description --tip panda_link8     # a robot_descriptions name
  ikgen build arm.urdf.xacro --allow-xacro --xacro-arg prefix:=left_

""" + XACRO_WARNING + "\n"


def add_parser(sub) -> None:
    b = sub.add_parser("build", help="generate numba kernels for robot files", epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    b.add_argument("files", nargs="+", metavar="FILE",
                   help="robot files (.yaml, .urdf, .xml URDF or MJCF, .xacro with --allow-xacro) or "
                        "robot_descriptions names (rd:NAME)")
    b.add_argument("--out", default="generated", metavar="DIR", help="output folder (default: generated/)")
    add_chain_flags(b)
    b.add_argument("--quiet", action="store_true", help="print nothing on success")


def run(args) -> int:
    from ikgen.progress import Progress

    flags = source_flags(args)
    with Progress("build", enabled=not args.quiet) as progress:
        results = ikgen.build(args.files, out_dir=args.out, progress=progress, **flags)
    if not args.quiet:
        for r in results:
            print(f"{r.output}: {'written' if r.changed else 'up to date'} (from {r.source})")
    return 0
