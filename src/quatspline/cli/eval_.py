"""Evaluate a saved spline: orientation or its rates, and the wheel centre, as CSV.

Columns: the travel column (travel_mm unless the table named it otherwise),
then for --order 0 the quaternion qx,qy,qz,qw (scalar-last, sign continuous
along the rows), for 1/2/3 the angular velocity wx_F,wy_F,wz_F (rad/mm),
acceleration ax_F.. (rad/mm^2) or jerk jx_F.. (rad/mm^3) in frame F (body or
space); when the table had wheel-centre columns, the wheel centre wc_x,wc_y,wc_z
(mm) or its derivative of the same order (wc_vx.., wc_ax.., wc_jx..).
Without -o the CSV goes to stdout.

Example:
  quatspline eval sedan.json --grid -80 80 5 --order 1
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from quatspline.cli import CommandError

ORDER = 20
_RATE = {1: ("w", "v"), 2: ("a", "a"), 3: ("j", "j")}


def add_arguments(parser) -> None:
    """Options of ``quatspline eval``."""
    parser.add_argument("spline", metavar="SPLINE.json", help="a file written by `quatspline fit`")
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument("--at", nargs="+", type=float, metavar="T", help="travels (mm)")
    where.add_argument(
        "--grid",
        nargs=3,
        metavar=("START", "STOP", "NUM"),
        help="NUM travels from START to STOP (mm), both included",
    )
    parser.add_argument(
        "--order",
        type=int,
        choices=(0, 1, 2, 3),
        default=0,
        help="0 orientation (default), 1 angular velocity, 2 acceleration, 3 jerk",
    )
    parser.add_argument(
        "--frame",
        choices=("body", "space"),
        default="body",
        help="frame of the angular rates (default body)",
    )
    parser.add_argument("-o", "--output", metavar="OUT.csv", help="write here instead of stdout")


def _travels(args) -> np.ndarray:
    if args.at is not None:
        return np.asarray(args.at, dtype=float)
    start, stop, num = args.grid
    try:
        start, stop = float(start), float(stop)
    except ValueError:
        raise CommandError(f"--grid START STOP must be numbers, got {args.grid[:2]}") from None
    try:
        count = int(num)
    except ValueError:
        count = -1
    if count < 1:
        raise CommandError(f"--grid NUM must be a positive integer, got {num!r}")
    return np.linspace(start, stop, count)


def evaluate_columns(pose, x, order: int, frame: str, time_column: str = "travel_mm"):
    """Header and columns of the output CSV (see the module docstring)."""
    from quatspline.rotations.quaternion import continuous_signs

    header, cols = [time_column], [x]
    if order == 0:
        q = continuous_signs(pose(x).as_quat())
        header += ["qx", "qy", "qz", "qw"]
    else:
        q = pose(x, order, frame)
        header += [f"{_RATE[order][0]}{a}_{frame}" for a in "xyz"]
    cols += list(q.T)
    if pose.has_position:
        p = pose.wheel_centre(x, order)
        header += [f"wc_{a}" if order == 0 else f"wc_{_RATE[order][1]}{a}" for a in "xyz"]
        cols += list(p.T)
    return header, cols


def run(args) -> int:
    """Load the spline, evaluate, write the CSV."""
    from quatspline.pose import PoseSpline
    from quatspline.tables import write_rows

    pose = PoseSpline.load(args.spline)
    x = _travels(args)
    time_column = (pose.metadata or {}).get("time_column", "travel_mm")
    try:
        header, cols = evaluate_columns(pose, x, args.order, args.frame, time_column)
    except ValueError as exc:
        raise CommandError(f"{args.spline}: {exc}") from None
    if args.output is None:
        write_rows(sys.stdout, header, cols)
        return 0
    out = Path(args.output)
    if out.parent != Path("."):
        out.parent.mkdir(parents=True, exist_ok=True)
    with open(out, "w", encoding="utf-8", newline="\n") as fh:
        write_rows(fh, header, cols)
    return 0
