"""The interpolation error of a look-up table: against a dense truth, or estimated from the table.

Without --truth the error is estimated from the table alone: it is refitted on
about every second and every fourth point, the three fits are compared on a
dense grid, and the differences are extrapolated with the observed order
(Richardson; quatspline.accuracy). On the suite's exact tables (33-98 points,
three geometries, paper and not-a-knot ends) the estimate is within a factor
3 of the true max error (tests/tables/test_accuracy.py). With --truth
DENSE.csv (e.g. the suite's results/truth/*.csv) the error is measured at
every truth sample inside the table's travel range. Prints the max error and the worst data
interval; --json prints an object (estimated_max_error_rad, or max_error_rad
with a truth; the wheel centre's in mm when both files have wc_x,wc_y,wc_z).

A steered map (a rack_mm column, or --rack-column NAME) is checked in both
variables: refitted on about every second and every fourth grid line of each
axis, the three surfaces compared on a dense grid of every cell
(quatspline.map_accuracy; within a factor 1.5 of the true error on the suite's
four corners, tests/tables/test_map_cli.py). Each axis needs at least 13
lines. --truth is then a dense map (e.g. configs/tables/bmw_e90_map_truth.csv),
measured at every node inside the map's rectangle.

Exit status 0, or 1 with --tolerance when the error exceeds it.

Examples:
  quatspline check results/datapoints/sedan/constant-angle_n33.csv --boundary paper
  quatspline check configs/tables/bmw_e90_map.csv --truth configs/tables/bmw_e90_map_truth.csv
"""

from __future__ import annotations

import json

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
    table_error,
)
from quatspline.errors import ConvergenceError

ORDER = 30


def add_arguments(parser) -> None:
    """Options of ``quatspline check``."""
    add_table_options(parser)
    add_fit_options(parser)
    parser.add_argument(
        "--truth",
        metavar="DENSE.csv",
        help="dense truth table: the travel column, qx,qy,qz,qw or r11..r33, "
        "optionally wc_x,wc_y,wc_z (e.g. the suite's results/truth/*.csv)",
    )
    parser.add_argument("--json", action="store_true", help="print a JSON object instead of a line")
    parser.add_argument(
        "--tolerance",
        type=float,
        metavar="RAD",
        help="exit with status 1 if the (estimated) max error exceeds RAD",
    )


def run(args) -> int:
    """Measure or estimate; print; compare with ``--tolerance``."""
    from quatspline.accuracy import estimate_error, measure_error
    from quatspline.tables import read_table

    if is_map(args.table, args):
        return _report(args, *_check_map(args))
    table = read_user_table(args.table, args)
    if args.truth is not None:
        truth = read_table(args.truth, time_column=args.time_column)
        report = measure_error(fit_pose(table, args.boundary, args.solver), truth)
    else:
        report = _estimate(estimate_error, table, args.boundary, args.solver)
    return _report(args, report, f"{len(table)} points, boundary {args.boundary}")


def _estimate(estimate, table, *args):
    """The error estimated from the table alone; a failed refit as one line."""
    try:
        return estimate(table, *args)
    except ConvergenceError as exc:
        raise CommandError(f"{table.path}: a refit did not converge: {exc}") from None
    except ValueError as exc:
        raise table_error(table, exc) from None


def _check_map(args):
    from quatspline.map_accuracy import estimate_map_error, measure_map_error
    from quatspline.map_tables import read_map_table

    boundary = map_boundary(args)
    table = read_user_map(args.table, args)
    if args.truth is not None:
        truth = read_map_table(args.truth, table.rack_column, time_column=args.time_column)
        report = measure_map_error(fit_map(table, boundary), truth)
    else:
        report = _estimate(estimate_map_error, table, boundary)
    nt, nr = table.shape
    return report, f"{nt} x {nr} map, boundary {'/'.join(boundary)}"


def _report(args, report, what: str) -> int:
    if args.json:
        print(json.dumps({"table": str(args.table), **report.as_dict()}, indent=2))
    else:
        print(f"{args.table}: {what}: {report.summary_line()}")
    if args.tolerance is not None and report.max_error_rad > args.tolerance:
        return 1
    return 0
