"""What the commands share: number arguments in the robot-file expression grammar and the URDF
chain flags."""
from __future__ import annotations

import argparse
import re

from ikgen._text import clip
from ikgen.errors import IkgenError


def number(text: str) -> float:
    """A number argument: a plain float (``1``, ``-0.5``, ``nan``) or a constant expression of the
    robot-file grammar (``pi/3``, ``-2*pi/3``, ``sqrt(2)/2``), evaluated without running code."""
    try:
        return float(text)  # plain numbers, nan and inf included: the solve checks them as it always did
    except ValueError:
        pass
    from ikgen.description.expr import evaluate

    try:
        return evaluate(text)
    except IkgenError as exc:
        raise argparse.ArgumentTypeError(f"invalid float value: {clip(repr(text), 40)} ({clip(str(exc), 120)})")


number.__name__ = "float"  # argparse names the type in its messages ("invalid float value")


def integer(text: str) -> int:
    """An integer argument (any size: the option's own check says what range it takes); a bad one
    is quoted clipped, so a 5000-digit typo is still a short line."""
    try:
        return int(text)
    except ValueError:  # not an integer, or more digits than Python converts (sys.get_int_max_str_digits)
        raise argparse.ArgumentTypeError(f"invalid int value: {clip(repr(text), 40)}") from None

def lock_pair(text: str) -> tuple:
    """A --lock argument NAME=VALUE: (joint name, number); VALUE as for number()."""
    name, sep, value = text.partition("=")
    if not sep or not name.strip():
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE (e.g. panda_joint7=0.3), found {clip(repr(text), 40)}")
    return name.strip(), number(value.strip())


lock_pair.__name__ = "NAME=VALUE"

# A value of a number flag may start with '-' ("-pi/2", "-1e-3"); argparse takes such a word for an
# option unless it matches this (its own pattern knows only "-1" and "-1.5").
NEGATIVE_NUMBER = re.compile(r"^-(\d|\.\d|\(|pi\b|(sin|cos|tan|asin|acos|atan|atan2|sqrt|exp|log)\()")


BASE_HELP = "URDF/MJCF: the chain's base link or body (default: the root / the world body)"
TIP_HELP = "URDF/MJCF: the chain's tip link, body or MJCF site (default: the only leaf)"
XACRO_WARNING = """--allow-xacro RUNS THE PYTHON CODE IN THE XACRO FILE (xacro evaluates ${...} expressions and can
read other files): use it only for files you trust. Without it a .xacro file is refused."""


def add_chain_flags(parser, base_help=BASE_HELP, tip_help=TIP_HELP) -> None:
    """--base / --tip (the links or bodies that delimit the chain of a URDF or MJCF file) and the
    opt-in xacro flags --allow-xacro / --xacro-arg."""
    parser.add_argument("--base", metavar="LINK", help=base_help)
    parser.add_argument("--tip", metavar="LINK", help=tip_help)
    parser.add_argument("--allow-xacro", action="store_true",
                        help="render .xacro files (THIS RUNS THE PYTHON CODE IN THEM) in a child process, then read "
                             "the URDF")
    parser.add_argument("--xacro-arg", action="append", default=[], metavar="NAME:=VALUE",
                        help="an argument for the xacro files (repeatable); needs --allow-xacro")


def source_flags(args) -> dict:
    """The keyword arguments of ikgen.load / cached_module / build that the chain flags give,
    checked: --xacro-arg without --allow-xacro is refused."""
    from ikgen.errors import IkgenError

    if args.xacro_arg and not args.allow_xacro:
        raise IkgenError("--xacro-arg: given without --allow-xacro; rendering a xacro file runs its code, so it "
                         "needs --allow-xacro")
    return {"base": args.base, "tip": args.tip, "allow_xacro": args.allow_xacro, "xacro_args": tuple(args.xacro_arg)}


def load_robot(args):
    """ikgen.load of args.file with the chain flags."""
    import ikgen

    return ikgen.load(args.file, **source_flags(args))
