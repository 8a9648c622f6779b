"""Fit a look-up table and save the spline (orientation and wheel centre) as JSON.

The table is a CSV with a travel column (mm) and the orientation as
quaternions (qx,qy,qz,qw scalar-last, the suite's own datapoints CSVs load as
they are), rotation matrices (r11..r33) or Euler angles (--euler SEQ). With
wheel-centre columns wc_x,wc_y,wc_z (mm) the positions are fitted too, with a
C2 cubic on the same knots. SPLINE.json is the orientation spline's file
(QuaternionBSpline.load reads it) with the wheel-centre fit and the table's
column layout in its metadata (and with --spin-axis X Y Z the wheel's spin
axis, for the camber and toe of `quatspline export`); `quatspline eval`
evaluates it.

A steered map (a rack_mm column, or --rack-column NAME; rows in any order
forming a full travel x rack grid) is fitted as a QuaternionSurface with the
wheel centre as a C2 bicubic (PoseSurface); --boundary is then the travel end
condition and --rack-boundary the rack's.

Examples:
  quatspline fit results/datapoints/sedan/constant-angle_n33.csv -o sedan.json
  quatspline fit configs/tables/bmw_e90_map.csv -o bmw_map.json
"""

from __future__ import annotations

import math
from pathlib import Path

from quatspline.cli import CommandError
from quatspline.cli._table import (
    add_fit_options,
    add_table_options,
    fit_map,
    fit_pose,
    is_map,
    map_boundary,
    read_user_map,
    read_user_table,
)  # fmt: skip

ORDER = 10


def add_arguments(parser) -> None:
    """Options of ``quatspline fit``."""
    add_table_options(parser)
    parser.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="SPLINE.json",
        help="where to write the fitted spline (JSON)",
    )
    add_fit_options(parser)
    parser.add_argument(
        "--spin-axis", nargs=3, type=float, metavar=("X", "Y", "Z"),
        help="the wheel's spin axis at the design pose (e.g. 0 1 0), stored in the file's "
        "metadata for camber and toe (`quatspline export`)",
    )  # fmt: skip


def _spin_axis(args) -> dict:
    """``{"spin_axis": [x, y, z]}`` for the metadata, or ``{}`` without ``--spin-axis``."""
    if args.spin_axis is None:
        return {}
    if not all(map(math.isfinite, args.spin_axis)) or not any(args.spin_axis):
        raise CommandError(f"--spin-axis must be finite and not zero, got {args.spin_axis}")
    return {"spin_axis": list(args.spin_axis)}


def run(args) -> int:
    """Read, fit, save; one line on stdout says what was written."""
    extra = _spin_axis(args)  # checked before the fit
    if is_map(args.table, args):
        return _run_map(args, extra)
    table = read_user_table(args.table, args)
    pose = fit_pose(table, args.boundary, args.solver)
    meta = {
        "table": str(args.table),
        "time_column": table.time_column,
        "rows": len(table),
        "wheel_centre": pose.has_position,
    } | extra
    out = Path(args.output)
    if out.parent != Path("."):
        out.parent.mkdir(parents=True, exist_ok=True)
    pose.save(out, metadata=meta)
    s = pose.orientation
    extra = f", wheel centre ({pose.position_bc} cubic)" if pose.has_position else ""
    print(
        f"{out}: {len(table)} points, travel [{s.times[0]:g}, {s.times[-1]:g}] mm, boundary "
        f"{s.boundary}, solver {s.solver} ({s.iterations} iterations, residual "
        f"{s.residual:.2g} rad){extra}"
    )
    return 0


def _output(args) -> Path:
    out = Path(args.output)
    if out.parent != Path("."):
        out.parent.mkdir(parents=True, exist_ok=True)
    return out


def _run_map(args, extra) -> int:
    boundary = map_boundary(args)
    table = read_user_map(args.table, args)
    pose = fit_map(table, boundary)
    nt, nr = table.shape
    meta = {
        "table": str(args.table),
        "time_column": table.time_column,
        "rack_column": table.rack_column,
        "rows": nt * nr,
        "wheel_centre": pose.has_position,
    } | extra
    out = _output(args)
    pose.save(out, metadata=meta)
    s = pose.orientation
    extra = ", wheel centre (bicubic)" if pose.has_position else ""
    print(
        f"{out}: {nt} x {nr} map, travel [{s.travel[0]:g}, {s.travel[-1]:g}] mm, rack "
        f"[{s.rack[0]:g}, {s.rack[-1]:g}] mm, boundary {'/'.join(s.boundary)} (residual "
        f"{s.residual:.2g} rad){extra}"
    )
    return 0
