"""Options and helpers shared by the table commands (fit, check): reading a table, fitting it."""

from __future__ import annotations

from quatspline.cli import CommandError
from quatspline.errors import ConvergenceError
from quatspline.fit.end_conditions import BOUNDARIES
from quatspline.spline import SOLVERS
from quatspline.surface import INNER_BOUNDARIES as RACK_BOUNDARIES

__all__ = [
    "add_fit_options", "add_table_options", "fit_map", "fit_pose", "is_map", "map_boundary",
    "read_user_map", "read_user_table", "table_error",
]  # fmt: skip


def add_table_options(parser, what: str = "TABLE.csv") -> None:
    """The table argument and the options naming its columns."""
    parser.add_argument(
        "table",
        metavar=what,
        help="CSV look-up table: a travel column, orientation columns (qx,qy,qz,qw "
        "scalar-last by default, or r11..r33, or Euler angles), optionally wc_x,wc_y,wc_z (mm)",
    )
    g = parser.add_argument_group("table columns")
    g.add_argument(
        "--time-column",
        default="travel_mm",
        metavar="NAME",
        help="the travel column, mm, strictly increasing (default: travel_mm)",
    )
    g.add_argument(
        "--scalar-first",
        action="store_true",
        help="quaternion columns are (w, x, y, z), by default named qw,qx,qy,qz",
    )
    g.add_argument(
        "--quat-columns",
        metavar="A,B,C,D",
        help="names of the four quaternion columns, in the order of --scalar-first "
        "(default qx,qy,qz,qw, or qw,qx,qy,qz with --scalar-first)",
    )
    g.add_argument(
        "--matrix",
        action="store_true",
        help="read the rotation-matrix columns r11..r33 (r_ij: row i, column j) even if "
        "quaternion columns are present",
    )
    g.add_argument(
        "--euler",
        metavar="SEQ",
        help="read Euler angles with scipy sequence SEQ (e.g. ZYX intrinsic, xyz extrinsic)",
    )
    g.add_argument(
        "--euler-columns",
        metavar="A,B,C",
        help="names of the three Euler-angle columns (default euler_1,euler_2,euler_3)",
    )
    g.add_argument(
        "--degrees", action="store_true", help="Euler angles are in degrees (default rad)"
    )
    g.add_argument(
        "--rack-column",
        metavar="NAME",
        help="a steered map's rack-travel column, mm (a table with a rack_mm column is a map "
        "without this option); the rows form a full travel x rack grid in any order",
    )


def add_fit_options(parser) -> None:
    """``--boundary`` and ``--solver``."""
    parser.add_argument(
        "--boundary",
        choices=BOUNDARIES,
        default="not-a-knot",
        help="end condition (default not-a-knot; 'paper' = the paper's eq. 17/19; 'clamped' "
        "needs the columns wx_body,wy_body,wz_body and, with wheel centres, wc_vx,wc_vy,wc_vz)",
    )
    parser.add_argument(
        "--solver",
        choices=SOLVERS,
        default="newton",
        help="control-point solver (default newton; fixed-point = eq. 14, boundary paper only)",
    )
    parser.add_argument(
        "--rack-boundary",
        choices=RACK_BOUNDARIES,
        help="a map's end condition in rack (paper, natural, not-a-knot; default the travel "
        "--boundary where it applies, else not-a-knot); --boundary is then the travel's",
    )


def _names(value, count, option):
    if value is None:
        return None
    names = [c.strip() for c in value.split(",")]
    if len(names) != count or not all(names):
        raise CommandError(f"{option} needs {count} comma-separated column names, got {value!r}")
    return names


def table_reader_options(args) -> dict:
    """Keyword arguments of :func:`quatspline.tables.read_table` from the parsed options."""
    chosen = [
        o
        for o, on in (
            ("--matrix", args.matrix),
            ("--euler", args.euler),
            ("--scalar-first", args.scalar_first),
        )
        if on
    ]
    if len(chosen) > 1:
        raise CommandError(f"{' and '.join(chosen)} exclude each other")
    if args.degrees and not args.euler:
        raise CommandError("--degrees applies only with --euler SEQ")
    if args.euler_columns and not args.euler:
        raise CommandError("--euler-columns applies only with --euler SEQ")
    if args.quat_columns and (args.matrix or args.euler):
        raise CommandError("--quat-columns does not go with --matrix or --euler")
    opts = {"time_column": args.time_column}
    if args.matrix:
        opts["orientation"] = "matrix"
    elif args.euler:
        opts.update(
            euler=args.euler,
            degrees=args.degrees,
            columns=_names(args.euler_columns, 3, "--euler-columns"),
        )
    elif args.scalar_first or args.quat_columns:
        opts.update(
            orientation="quaternion",
            scalar_first=args.scalar_first,
            columns=_names(args.quat_columns, 4, "--quat-columns"),
        )
    return opts


def read_user_table(path, args, **extra):
    """The table at ``path`` read with the column options of ``args``."""
    from quatspline.tables import read_table

    return read_table(path, **table_reader_options(args), **extra)


def table_error(table, exc: Exception) -> CommandError:
    """``exc`` as one line naming the table's file (once)."""
    msg = str(exc)
    return CommandError(msg if msg.startswith(table.path) else f"{table.path}: {msg}")


def fit_pose(table, boundary, solver):
    """:class:`~quatspline.pose.PoseSpline` of ``table``; problems name the file."""
    from quatspline.pose import PoseSpline

    try:
        return PoseSpline.from_table(table, boundary, solver)
    except ConvergenceError as exc:
        raise CommandError(f"{table.path}: the {solver} solver did not converge: {exc}") from None
    except ValueError as exc:
        raise table_error(table, exc) from None


def is_map(path, args) -> bool:
    """Whether the table is a steered map: ``--rack-column`` given, or a ``rack_mm`` column."""
    from quatspline.map_tables import RACK_COLUMN, has_rack_column

    return args.rack_column is not None or has_rack_column(path, RACK_COLUMN)


def read_user_map(path, args):
    """The steered map at ``path`` (:class:`~quatspline.map_tables.MapTable`)."""
    from quatspline.map_tables import RACK_COLUMN, read_map_table

    return read_map_table(path, args.rack_column or RACK_COLUMN, **table_reader_options(args))


def map_boundary(args) -> tuple[str, str]:
    """``(travel, rack)`` end conditions of a map fit from ``--boundary``, ``--rack-boundary``."""
    if args.solver != "newton":
        raise CommandError("a map is fitted with --solver newton only")
    rack = args.rack_boundary
    if rack is None:
        rack = args.boundary if args.boundary in RACK_BOUNDARIES else "not-a-knot"
    return args.boundary, rack


def fit_map(table, boundary):
    """:class:`~quatspline.pose.PoseSurface` of a map; problems name the file."""
    from quatspline.pose import PoseSurface

    try:
        return PoseSurface.from_table(table, boundary)
    except (ConvergenceError, ValueError) as exc:
        raise table_error(table, exc) from None
