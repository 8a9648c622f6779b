"""The pipeline's example user table, made independently of the suite's own tables.

``configs/tables/sedan_rig.csv``: the sedan double wishbone's exact
closed-form model (``configs/suspension/sedan.yaml``) sampled at 40
Chebyshev-Lobatto travels on [-80, 80] mm (denser towards the ends, not
constant-angle), written as a rotation matrix ``r11..r33`` (row-major) and the
wheel centre ``wc_x, wc_y, wc_z`` in mm -- a layout different from the suite's
quaternion tables. ``configs/tables/sedan_rig_truth.csv``: 500 exact samples,
uniform on the same range, ``travel_mm, qx, qy, qz, qw, wc_x, wc_y, wc_z``.

Regenerate (byte-identical, tests/tables/test_example_table.py)::

    python -m quatspline.study.studies.example_table configs/tables
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from quatspline.tables import MATRIX_COLUMNS, write_rows

__all__ = ["EXAMPLE", "example_travel", "write_example"]

EXAMPLE = {"table": "sedan_rig.csv", "truth": "sedan_rig_truth.csv"}
GEOMETRY = Path(__file__).resolve().parents[4] / "configs" / "suspension" / "sedan.yaml"
N, TRUTH_SAMPLES, RANGE = 40, 500, (-80.0, 80.0)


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


if __name__ == "__main__":
    for p in write_example(sys.argv[1] if len(sys.argv) > 1 else "configs/tables"):
        print(p)
