"""The ``quatspline`` command: look-up tables from the shell.

Each subcommand is a module of this package with a one-line docstring, an
integer ``ORDER`` (its place in ``--help``), ``add_arguments(parser)`` and
``run(args) -> int``. Errors a user can fix (a bad table, a bad option value)
are raised as :class:`CommandError` or ``ValueError`` and end the command with
one line on stderr and exit status 2, never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys

__all__ = ["CommandError", "main"]


class CommandError(Exception):
    """A problem with the user's input, reported as one line without a traceback."""


def _subcommands():
    """The subcommand modules of this package, in their ``ORDER``."""
    mods = [
        importlib.import_module(f"{__name__}.{info.name}")
        for info in pkgutil.iter_modules(__path__)
        if not info.name.startswith("_")
    ]
    return sorted(mods, key=lambda m: (m.ORDER, m.__name__))


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with one subparser per subcommand module."""
    parser = argparse.ArgumentParser(
        prog="quatspline",
        description="Fit, evaluate, check and design quaternion-spline look-up tables "
        "(travel in mm, angles in rad, quaternions scalar-last x, y, z, w).",
    )
    from quatspline import __version__

    parser.add_argument("--version", action="version", version=f"quatspline {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for mod in _subcommands():
        name = mod.__name__.rsplit(".", 1)[1].rstrip("_")
        summary = (mod.__doc__ or "").strip().splitlines()[0]
        p = sub.add_parser(name, help=summary, description=mod.__doc__,
                           formatter_class=argparse.RawDescriptionHelpFormatter)
        mod.add_arguments(p)
        p.set_defaults(_run=mod.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line ``argv`` (default ``sys.argv[1:]``); returns the exit status.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after ``quatspline``, e.g. ``["fit", "table.csv", "-o", "s.json"]``.

    Returns
    -------
    int
        0 on success, 1 for a ``check --tolerance`` that fails, 2 for an error.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args._run(args) or 0)
    except (CommandError, ValueError, OSError) as exc:
        print(f"quatspline {args.command}: error: {exc}", file=sys.stderr)
        return 2
