"""ikgen compile: generated modules -> compiled twins (numba.pycc), which start without numba."""
from __future__ import annotations

import argparse

from ikgen.cli.args import add_chain_flags, source_flags

EPILOG = """compiles the generated module's kernels ahead of time (numba.pycc; needs gcc and the Python
headers) into the cache ($IKGEN_CACHE_DIR, default ~/.cache/ikgen). A program then loads the robot
without importing numba, ~0.15 s from start to its first solve:
  robot = ikgen.load("generated/ur5.py", compiled=True)
A rebuilt robot gets a new twin (the cache is keyed by the module's contents).

example:
  ikgen compile generated/ur5.py robots/planar2r.yaml
"""


def add_parser(sub) -> None:
    k = sub.add_parser("compile", help="compile generated modules ahead of time (start without numba)",
                       epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    k.add_argument("files", nargs="+", metavar="FILE", help="generated modules (.py) or robot files (.yaml, .urdf, .xml)")
    add_chain_flags(k)
    k.add_argument("--quiet", action="store_true", help="print nothing on success")


def load_compiled(args):
    """The robot of args.file on its compiled twin, with a progress line while a missing twin
    compiles (20-50 s)."""
    from ikgen.api import cached_module
    from ikgen.progress import Progress
    from ikgen.runtime.twin import load_twin

    path = args.file if args.file.endswith(".py") else cached_module(args.file, **source_flags(args))
    with Progress("compile") as progress:
        return load_twin(path, stage=lambda name: progress(0, 1, f"{args.file}: {name}")).robot


def run(args) -> int:
    from ikgen.api import cached_module
    from ikgen.progress import Progress
    from ikgen.twin_build import timed_compile

    flags = source_flags(args)
    paths = [f if f.endswith(".py") else cached_module(f, **flags) for f in args.files]
    for i, (source, path) in enumerate(zip(args.files, paths)):
        with Progress("compile", enabled=not args.quiet) as progress:
            def stage(name, i=i, source=source):
                progress(i, len(paths), f"{source}: {name}")
            folder, seconds, compiled_now = timed_compile(path, stage=stage)
        if not args.quiet:
            print(f"{source}: {f'compiled in {seconds:.1f} s' if compiled_now else 'up to date'} -> {folder}")
    return 0
