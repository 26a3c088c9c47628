"""ikgen check: fail when generated/ does not match robots/."""
from __future__ import annotations

import argparse

import ikgen

EPILOG = """example:
  ikgen check                    # every file in robots/ against generated/
exit code: 0 in sync, 1 stale (each stale file is named), 2 bad input.
"""


def add_parser(sub) -> None:
    c = sub.add_parser("check", help="fail when generated/ does not match robots/", epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    c.add_argument("files", nargs="*", metavar="FILE", help="robot files (default: every file in robots/)")
    c.add_argument("--out", default="generated", metavar="DIR", help="generated folder (default: generated/)")
    c.add_argument("--rebuild", action="store_true", help="regenerate in memory and compare bytes (slower)")


def run(args) -> int:
    problems = ikgen.check(args.files or None, out_dir=args.out, rebuild=args.rebuild)
    for line in problems:
        print(line)
    if not problems:
        print(f"{args.out}/ is up to date")
    return 1 if problems else 0
