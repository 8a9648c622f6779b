"""The pipeline's example user table, made independently of the suite's own tables.

``configs/tables/sedan_rig.csv``: the sedan double wishbone's exact
closed-form model (``configs/suspension/sedan.yaml``) sampled at 40
Chebyshev-Lobatto travels on [-80, 80] mm (denser towards the ends, not
constant-angle), written as a rotation matrix ``r11..r33`` (row-major) and the
wheel centre ``wc_x, wc_y, wc_z`` in mm -- a layout different from the suite's
quaternion tables. ``configs/tables/sedan_rig_truth.csv``: 500 exact samples,
uniform on the same range, ``travel_mm, qx, qy, qz, qw, wc_x, wc_y, wc_z``.

``configs/tables/bmw_e90_map.csv``: a steered map, the BMW E90 front strut's
exact model (``configs/suspension/bmw_e90_front.yaml``) on a uniform 25 x 13
grid of travel x rack (+-80 mm x +-60 mm), quaternions scalar-last and the
wheel centre, the rows in rack-major order (a map's rows may come in any
order); ``bmw_e90_map_truth.csv``: the same on the 49 x 25 grid through every
node and every cell's midlines.

Regenerate (byte-identical, tests/tables/test_example_table.py)::

    python -m quatspline.study.studies.example_table configs/tables
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from quatspline.tables import MATRIX_COLUMNS, write_rows

__all__ = ["EXAMPLE", "EXAMPLE_MAP", "example_travel", "write_example", "write_example_map"]

EXAMPLE = {"table": "sedan_rig.csv", "truth": "sedan_rig_truth.csv"}
GEOMETRY = Path(__file__).resolve().parents[4] / "configs" / "suspension" / "sedan.yaml"
N, TRUTH_SAMPLES, RANGE = 40, 500, (-80.0, 80.0)
EXAMPLE_MAP = {"table": "bmw_e90_map.csv", "truth": "bmw_e90_map_truth.csv"}
MAP_GEOMETRY = GEOMETRY.with_name("bmw_e90_front.yaml")
MAP_GRID, MAP_RACK_RANGE = (25, 13), (-60.0, 60.0)


def example_travel(n: int = N, travel_range=RANGE) -> np.ndarray:
    """Chebyshev-Lobatto travels (mm): ``mid - half cos(pi k / (n - 1))``, ends exact."""
    lo, hi = travel_range
    t = 0.5 * (lo + hi) - 0.5 * (hi - lo) * np.cos(np.pi * np.arange(n) / (n - 1))
    t[0], t[-1] = lo, hi
    return t


def write_example(out_dir, geometry_yaml=GEOMETRY) -> list[Path]:
    """Write the example table and its truth to ``out_dir``; returns the two paths."""
    from quatspline.suspension import DoubleWishbone, load_geometry
    from quatspline.suspension.sampling import continuous_quaternions

    model = DoubleWishbone(load_geometry(geometry_yaml))
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    table, truth = out / EXAMPLE["table"], out / EXAMPLE["truth"]
    how = "python -m quatspline.study.studies.example_table configs/tables"
    t = example_travel()
    pose = model.pose(t)
    m = pose.rotation.as_matrix().reshape(-1, 9)
    with open(table, "w", encoding="utf-8", newline="\n") as fh:
        fh.write(
            "# Example user table: sedan double wishbone (configs/suspension/sedan.yaml), exact\n"
            f"# closed-form model at {N} Chebyshev-Lobatto travels, rotation matrix r11..r33\n"
            f"# (row-major) and wheel centre (mm). Made by: {how}\n"
        )
        write_rows(
            fh,
            ["travel_mm", *MATRIX_COLUMNS, "wc_x", "wc_y", "wc_z"],
            [t, *m.T, *pose.wheel_center.T],
        )
    x = np.linspace(*RANGE, TRUTH_SAMPLES)
    dense = model.pose(x)
    q = continuous_quaternions(x, dense.rotation)
    with open(truth, "w", encoding="utf-8", newline="\n") as fh:
        fh.write(
            f"# Dense exact truth of {EXAMPLE['table']}: {TRUTH_SAMPLES} samples. Made by: {how}\n"
        )
        write_rows(
            fh,
            ["travel_mm", "qx", "qy", "qz", "qw", "wc_x", "wc_y", "wc_z"],
            [x, *q.T, *dense.wheel_center.T],
        )
    return [table, truth]


def write_example_map(out_dir, geometry_yaml=MAP_GEOMETRY) -> list[Path]:
    """Write the example steered map and its truth to ``out_dir``; returns the two paths."""
    from quatspline.rotations.quaternion import continuous_signs
    from quatspline.suspension import load_model

    model = load_model(geometry_yaml)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    how = "python -m quatspline.study.studies.example_table configs/tables"
    header = ["travel_mm", "rack_mm", "qx", "qy", "qz", "qw", "wc_x", "wc_y", "wc_z"]
    paths = []
    for key, (nt, nr), what in (
        ("table", MAP_GRID, "uniform grid, rows in rack-major order"),
        ("truth", (2 * MAP_GRID[0] - 1, 2 * MAP_GRID[1] - 1), "truth: every node and midline"),
    ):
        t, r = np.linspace(*RANGE, nt), np.linspace(*MAP_RACK_RANGE, nr)
        rr, tt = (a.ravel() for a in np.meshgrid(r, t, indexing="ij"))  # rack-major rows
        state = model.state(tt, rr)
        q = continuous_signs(state.rotation.as_quat())
        path = out / EXAMPLE_MAP[key]
        with open(path, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(
                "# Example steered map: BMW E90 front strut (configs/suspension/bmw_e90_front"
                f".yaml), exact model,\n# {nt} x {nr} travel x rack, {what}; quaternions "
                f"scalar-last, wheel centre mm. Made by: {how}\n"
            )
            write_rows(fh, header, [tt, rr, *q.T, *state.wheel_center.T])
        paths.append(path)
    return paths


if __name__ == "__main__":
    target = sys.argv[1] if len(sys.argv) > 1 else "configs/tables"
    for p in write_example(target) + write_example_map(target):
        print(p)
