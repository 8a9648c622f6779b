"""Cross-check of the exact truth against a multibody engine (Exudyn).

For every truth sample (travel, quaternion, wheel centre of
``results/truth/{geometry}.csv``) the engine solves the pose independently and
the largest differences are recorded: the angle between the rotations
(``2 atan2(|v|, |w|)`` of the relative quaternion, rad) and the wheel-centre
distance (mm). The check passes when both are within the tolerances; a
failure raises :class:`TruthCheckError` naming the geometry and the numbers.
Without exudyn the row says ``skipped`` and carries no numbers: a skipped
check is never reported as passed.
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation

from quatspline.metrics import angle_between
from quatspline.suspension.geometry import Geometry

__all__ = ["TRUTH_CHECK_COLUMNS", "TruthCheckError", "check_truth", "raise_on_failure"]

#: Columns of a truth-check row, in order.
TRUTH_CHECK_COLUMNS = (
    "geometry",
    "mechanism",
    "status",
    "max_angle_diff_rad",
    "max_wheel_center_diff_mm",
    "travels_checked",
    "travel_min_mm",
    "travel_max_mm",
    "angle_tol_rad",
    "wheel_center_tol_mm",
    "engine",
)


class TruthCheckError(ValueError):
    """The exact truth and the multibody engine disagree beyond the tolerances."""


def check_truth(
    geometry: Geometry, truth: pd.DataFrame, angle_tol: float, wheel_center_tol: float
) -> tuple[pd.DataFrame, float]:
    """Compare the truth table of ``geometry`` with Exudyn poses at its travels.

    Parameters
    ----------
    geometry : Geometry
        The corner the truth was computed for.
    truth : DataFrame
        Columns ``travel_mm, qx, qy, qz, qw, wc_x, wc_y, wc_z`` (mm, scalar-last),
        and ``rack_mm`` for a steered truth (``travels_checked`` then counts
        the (travel, rack) nodes).
    angle_tol, wheel_center_tol : float
        Pass bounds in rad and mm.

    Returns
    -------
    row : DataFrame
        One row, columns :data:`TRUTH_CHECK_COLUMNS`; ``status`` is ``passed``,
        ``failed`` or ``skipped`` (exudyn not installed: numbers NaN, 0 travels).
    seconds : float
        Wall-clock time of the engine solves (NaN when skipped).
    """
    from quatspline.engines import exudyn as engine

    travel = truth["travel_mm"].to_numpy(dtype=float)
    row = {
        "geometry": geometry.name,
        "mechanism": geometry.mechanism,
        "travel_min_mm": float(travel.min()),
        "travel_max_mm": float(travel.max()),
        "angle_tol_rad": float(angle_tol),
        "wheel_center_tol_mm": float(wheel_center_tol),
    }
    if not engine.available():
        row.update(
            status="skipped",
            max_angle_diff_rad=np.nan,
            max_wheel_center_diff_mm=np.nan,
            travels_checked=0,
            engine="exudyn not installed",
        )
        return pd.DataFrame([row], columns=list(TRUTH_CHECK_COLUMNS)), float("nan")
    start = time.perf_counter()
    rack = truth["rack_mm"].to_numpy(dtype=float) if "rack_mm" in truth else None
    poses = engine.ExudynCorner(geometry).solve(travel, rack)
    seconds = time.perf_counter() - start
    exact = Rotation.from_quat(truth[["qx", "qy", "qz", "qw"]].to_numpy(dtype=float))
    angle = float(np.max(angle_between(exact, poses.rotation)))
    wc = truth[["wc_x", "wc_y", "wc_z"]].to_numpy(dtype=float)
    dist = float(np.max(np.linalg.norm(poses.wheel_center - wc, axis=1)))
    ok = angle <= angle_tol and dist <= wheel_center_tol
    row.update(
        status="passed" if ok else "failed",
        max_angle_diff_rad=angle,
        max_wheel_center_diff_mm=dist,
        travels_checked=int(travel.size),
        engine=f"exudyn {engine.version()}",
    )
    return pd.DataFrame([row], columns=list(TRUTH_CHECK_COLUMNS)), seconds


def raise_on_failure(table: pd.DataFrame) -> None:
    """Raise :class:`TruthCheckError` if any row of a truth-check table has status ``failed``.

    Parameters
    ----------
    table : pandas.DataFrame
        Rows of :data:`TRUTH_CHECK_COLUMNS` (e.g. ``results/truth_check.csv``).

    Raises
    ------
    TruthCheckError
        Naming each failed geometry, its differences and tolerances.
    """
    bad = table[table.status == "failed"]
    if bad.empty:
        return
    lines = [
        f"{r.geometry} ({r.mechanism}): max angle difference {r.max_angle_diff_rad:.3g} rad "
        f"(tolerance {r.angle_tol_rad:g}), max wheel-centre difference "
        f"{r.max_wheel_center_diff_mm:.3g} mm (tolerance {r.wheel_center_tol_mm:g})"
        for r in bad.itertuples()
    ]
    raise TruthCheckError(
        "the exact truth and the Exudyn multibody model disagree: " + "; ".join(lines)
    )
