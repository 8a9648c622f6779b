"""Design the smallest look-up table of a suspension geometry for a tolerance.

Writes the table in the suite's data-point format (travel_mm, qx, qy, qz, qw,
angle_to_next_rad, exact rates, wheel centre wc_x/wc_y/wc_z, camber, toe) and
prints n, strategy, boundary and the certified max angle error (rad) of the
table's quaternion spline against the exact kinematics over the whole range.

Example:
  quatspline design configs/suspension/sedan.yaml --tol 1e-7 --range -80 80 -o table.csv
"""

from __future__ import annotations

import argparse

ORDER = 40

_STRATEGIES = ("auto", "uniform", "constant-angle", "end-refined", "equidistributed", "adaptive")
_BOUNDARIES = ("auto", "paper", "natural", "clamped", "not-a-knot")


def _model(geometry_yaml):
    from quatspline.suspension import load_model

    return load_model(geometry_yaml)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``quatspline design``."""
    parser.add_argument("geometry", help="suspension geometry YAML (configs/suspension/*.yaml)")
    parser.add_argument(
        "--tol", type=float, required=True, help="max angle error of the table's spline (rad)"
    )
    parser.add_argument(
        "--range",
        nargs=2,
        type=float,
        default=(-80.0, 80.0),
        metavar=("MIN", "MAX"),
        help="travel range in mm (default: -80 80)",
    )
    parser.add_argument(
        "--strategy",
        choices=_STRATEGIES,
        default="auto",
        help="point placement (default: auto, the fewest points)",
    )
    parser.add_argument(
        "--boundary",
        choices=_BOUNDARIES,
        default="auto",
        help="spline end conditions (default: auto, the fewest points)",
    )
    parser.add_argument(
        "--max-n", type=int, default=5000, help="largest table allowed (default: 5000)"
    )
    parser.add_argument("-o", "--output", required=True, help="output CSV")


def run(args: argparse.Namespace) -> int:
    """Design the table, write it, print its summary."""
    from quatspline.design import design_table
    from quatspline.suspension import datapoints_table

    model = _model(args.geometry)
    table = design_table(
        model.rotation,
        tuple(args.range),
        args.tol,
        strategy=args.strategy,
        boundary=args.boundary,
        rate=model.angular_velocity,
        max_n=args.max_n,
    )
    # 17 significant digits: the CSV round-trips the doubles (as the pipeline's tables)
    datapoints_table(model, table.travel).to_csv(
        args.output, index=False, float_format="%.17g", lineterminator="\n"
    )
    print(f"n = {table.n}")
    print(f"strategy = {table.strategy}")
    print(f"boundary = {table.boundary}")
    print(f"max_error_rad = {table.max_error:.6g} (certified, tol {table.tol:.6g})")
    print(f"wrote {args.output}")
    return 0
