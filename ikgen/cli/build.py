"""ikgen build: robot files -> generated modules."""
from __future__ import annotations

import argparse

import ikgen
from ikgen.cli.args import add_chain_flags

EPILOG = """example:
  ikgen build robots/planar2r.yaml robots/ur5.yaml      # writes generated/planar2r.py, generated/ur5.py
"""


def add_parser(sub) -> None:
    b = sub.add_parser("build", help="generate numba kernels for robot files", epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    b.add_argument("files", nargs="+", metavar="FILE", help="robot files (.yaml, .urdf)")
    b.add_argument("--out", default="generated", metavar="DIR", help="output folder (default: generated/)")
    add_chain_flags(b, "URDF: the chain's base link (default: the root)",
                    "URDF: the chain's tip link (default: the only leaf)")
    b.add_argument("--quiet", action="store_true", help="print nothing on success")


def run(args) -> int:
    from ikgen.progress import Progress

    with Progress("build", enabled=not args.quiet) as progress:
        results = ikgen.build(args.files, out_dir=args.out, base=args.base, tip=args.tip, progress=progress)
    if not args.quiet:
        for r in results:
            print(f"{r.output}: {'written' if r.changed else 'up to date'} (from {r.source})")
    return 0
