"""Evaluate a saved spline: orientation or its rates, and the wheel centre, as CSV.

Columns: the travel column (travel_mm unless the table named it otherwise),
then for --order 0 the quaternion qx,qy,qz,qw (scalar-last, sign continuous
along the rows), for 1/2/3 the angular velocity wx_F,wy_F,wz_F (rad/mm),
acceleration ax_F.. (rad/mm^2) or jerk jx_F.. (rad/mm^3) in frame F (body or
space); when the table had wheel-centre columns, the wheel centre wc_x,wc_y,wc_z
(mm) or its derivative of the same order (wc_vx.., wc_ax.., wc_jx..).
Without -o the CSV goes to stdout. A curve evaluates only on its travel range
unless --extrapolate (its end segments' polynomials continued beyond it).

A steered map (a file `quatspline fit` wrote from a travel x rack table) takes
pairs: --at T:R ... (e.g. --at -12.5:20 0:0), --grid T0 T1 NT R0 R1 NR (the
grid, travel-major rows), and --order KT,KR for the partial derivatives
(0,0 orientation; 1,0 and 0,1 the rates per mm of travel and of rack,
wx_t_F.. and wx_r_F..; 2,0 / 1,1 / 0,2 their derivatives ax_tt_F.., ax_tr_F..
(d w_t/dr), ax_rr_F..); the columns start with travel_mm, rack_mm, and the
wheel centre's partials are wc_x_t.., wc_x_tr...

Examples:
  quatspline eval sedan.json --grid -80 80 5 --order 1
  quatspline eval bmw_map.json --at -12.5:20 0:0 --order 0,1
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import numpy as np

from quatspline.cli import CommandError

ORDER = 20
_RATE = {1: ("w", "v"), 2: ("a", "a"), 3: ("j", "j")}


def add_arguments(parser) -> None:
    """Options of ``quatspline eval``."""
    parser.add_argument("spline", metavar="SPLINE.json", help="a file written by `quatspline fit`")
    # Values such as -12.5:20 (a map's pair) are values, not options, as -12.5 is.
    parser._negative_number_matcher = re.compile(r"^-\.?\d")
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument(
        "--at", nargs="+", metavar="T", help="travels (mm); for a map, pairs T:R (mm)"
    )
    where.add_argument(
        "--grid",
        nargs="+",
        metavar="X",
        help="START STOP NUM: NUM travels from START to STOP (mm), both included; for a map "
        "T0 T1 NT R0 R1 NR",
    )
    parser.add_argument(
        "--order",
        default="0",
        metavar="K",
        help="0 orientation (default), 1 angular velocity, 2 acceleration, 3 jerk; for a map "
        "KT,KR: 0,0 1,0 0,1 2,0 1,1 0,2",
    )
    parser.add_argument(
        "--frame",
        choices=("body", "space"),
        default="body",
        help="frame of the angular rates (default body)",
    )
    parser.add_argument(
        "--extrapolate",
        action="store_true",
        help="evaluate a curve's end segments beyond its travel range (a map does not "
        "extrapolate)",
    )
    parser.add_argument("-o", "--output", metavar="OUT.csv", help="write here instead of stdout")


#: The library's advice for a query outside the range, and the command's own flag.
_LIBRARY_ADVICE, _COMMAND_ADVICE = "pass extrapolate=True", "pass --extrapolate"


def _number(text, what) -> float:
    try:
        value = float(text)
    except ValueError:
        raise CommandError(f"{what} must be a number, got {text!r}") from None
    if not np.isfinite(value):
        raise CommandError(f"{what} must be finite, got {text!r}")
    return value


def _count(text, what) -> int:
    try:
        count = int(text)
    except ValueError:
        count = -1
    if count < 1:
        raise CommandError(f"{what} must be a positive integer, got {text!r}")
    return count


def _travels(args) -> np.ndarray:
    if args.at is not None:
        return np.array([_number(v, "--at T") for v in args.at])
    if len(args.grid) != 3:
        raise CommandError(f"--grid takes START STOP NUM, got {len(args.grid)} values")
    start, stop = (_number(v, "--grid START STOP") for v in args.grid[:2])
    return np.linspace(start, stop, _count(args.grid[2], "--grid NUM"))


def _pairs(args) -> tuple[np.ndarray, np.ndarray]:
    if args.at is not None:
        out = []
        for v in args.at:
            t, sep, r = v.partition(":")
            if not sep:
                raise CommandError(f"--at takes pairs T:R for a map, got {v!r}")
            out.append((_number(t, "--at T"), _number(r, "--at R")))
        t, r = np.array(out).T
        return t, r
    if len(args.grid) != 6:
        raise CommandError(f"--grid takes T0 T1 NT R0 R1 NR for a map, got {len(args.grid)} values")
    g = args.grid
    t = np.linspace(_number(g[0], "--grid T0"), _number(g[1], "--grid T1"),
                    _count(g[2], "--grid NT"))  # fmt: skip
    r = np.linspace(_number(g[3], "--grid R0"), _number(g[4], "--grid R1"),
                    _count(g[5], "--grid NR"))  # fmt: skip
    tt, rr = np.meshgrid(t, r, indexing="ij")
    return tt.ravel(), rr.ravel()


def _curve_order(text) -> int:
    if text not in ("0", "1", "2", "3"):
        raise CommandError(f"--order must be 0, 1, 2 or 3 for a curve, got {text!r}")
    return int(text)


_MAP_ORDERS = {"0": (0, 0), "0,0": (0, 0), "1,0": (1, 0), "0,1": (0, 1), "2,0": (2, 0),
               "1,1": (1, 1), "0,2": (0, 2)}  # fmt: skip
_MAP_SUFFIX = {(1, 0): "t", (0, 1): "r", (2, 0): "tt", (1, 1): "tr", (0, 2): "rr"}


def _map_order(text):
    key = text.replace(" ", "")
    if key not in _MAP_ORDERS:
        raise CommandError(
            f"--order for a map must be one of 0,0 1,0 0,1 2,0 1,1 0,2, got {text!r}"
        )
    return _MAP_ORDERS[key]


def map_columns(pose, t, r, order, frame: str, columns=("travel_mm", "rack_mm")):
    """Header and columns of a map's output CSV (see the module docstring)."""
    from quatspline.rotations.quaternion import continuous_signs

    header, cols = list(columns), [t, r]
    if order == (0, 0):
        q = continuous_signs(pose(t, r).as_quat())
        header += ["qx", "qy", "qz", "qw"]
    else:
        q = pose(t, r, order, frame)
        base = "w" if sum(order) == 1 else "a"
        header += [f"{base}{a}_{_MAP_SUFFIX[order]}_{frame}" for a in "xyz"]
    cols += list(q.T)
    if pose.has_position:
        suffix = "" if order == (0, 0) else f"_{_MAP_SUFFIX[order]}"
        header += [f"wc_{a}{suffix}" for a in "xyz"]
        cols += list(pose.wheel_centre(t, r, order).T)
    return header, cols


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


def _is_surface_file(path) -> bool:
    import json

    from quatspline.surface import SURFACE_FORMAT

    try:
        doc = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError, UnicodeDecodeError):
        return False  # the loaders give the message
    return isinstance(doc, dict) and doc.get("format") == SURFACE_FORMAT


def run(args) -> int:
    """Load the spline or map, evaluate, write the CSV."""
    from quatspline.pose import PoseSpline, PoseSurface

    try:
        if _is_surface_file(args.spline):
            pose = PoseSurface.load(args.spline)
            if args.extrapolate:
                raise CommandError(f"{args.spline}: --extrapolate: a map does not extrapolate")
            meta = pose.metadata or {}
            t, r = _pairs(args)
            columns = (meta.get("time_column", "travel_mm"), meta.get("rack_column", "rack_mm"))
            header, cols = map_columns(pose, t, r, _map_order(args.order), args.frame, columns)
        else:
            pose = PoseSpline.load(args.spline)
            if args.extrapolate:
                _extrapolating(pose)
            x = _travels(args)
            time_column = (pose.metadata or {}).get("time_column", "travel_mm")
            header, cols = evaluate_columns(pose, x, _curve_order(args.order), args.frame,
                                            time_column)  # fmt: skip
    except ValueError as exc:
        msg = str(exc).replace(_LIBRARY_ADVICE, _COMMAND_ADVICE)
        raise CommandError(msg if msg.startswith(str(args.spline)) else
                           f"{args.spline}: {msg}") from None  # fmt: skip
    _write(args, header, cols)
    return 0


def _extrapolating(pose) -> None:
    """Let the loaded curve (and its wheel-centre spline) evaluate beyond the travel range."""
    pose.orientation.extrapolate = True
    if pose.position is not None:
        pose.position.extrapolate = True


def _write(args, header, cols) -> None:
    from quatspline.tables import write_rows

    if args.output is None:
        write_rows(sys.stdout, header, cols)
        return
    out = Path(args.output)
    if out.parent != Path("."):
        out.parent.mkdir(parents=True, exist_ok=True)
    with open(out, "w", encoding="utf-8", newline="\n") as fh:
        write_rows(fh, header, cols)
