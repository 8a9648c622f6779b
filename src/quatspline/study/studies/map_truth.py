"""The exact steered truth of the maps study, and its cross-check against Exudyn.

:func:`map_truth` samples a geometry's exact model on a uniform ``truth_grid``
over the travel x rack rectangle (orientation, wheel centre, toe and camber);
:func:`map_truth_check` solves every 10th truth line of each axis (corners
included) with the Exudyn multibody model. Travel and rack in mm, quaternions
scalar-last, toe and camber in degrees.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = ["TRUTH_CHECK_STRIDE", "map_truth", "map_truth_check"]

TRUTH_CHECK_STRIDE = 10  # every 10th truth line of each axis goes to the Exudyn check


def map_truth(model, travel_range, rack_range, truth_grid) -> pd.DataFrame:
    """The exact truth on a uniform grid, travel-major rows.

    Columns ``travel_mm, rack_mm, qx, qy, qz, qw, wc_x, wc_y, wc_z, toe_deg,
    camber_deg``; the quaternions' signs continuous along the rows.
    """
    from quatspline.rotations.quaternion import continuous_signs

    t = np.linspace(*map(float, travel_range), int(truth_grid[0]))
    r = np.linspace(*map(float, rack_range), int(truth_grid[1]))
    tt, rr = (a.ravel() for a in np.meshgrid(t, r, indexing="ij"))
    st = model.state(tt, rr)
    q = continuous_signs(st.rotation.as_quat())
    camber, toe = model.alignment_deg(st.rotation)
    cols = {"travel_mm": tt, "rack_mm": rr}
    cols.update(zip(("qx", "qy", "qz", "qw"), q.T, strict=True))
    cols.update(zip(("wc_x", "wc_y", "wc_z"), st.wheel_center.T, strict=True))
    cols.update(toe_deg=toe, camber_deg=camber)
    return pd.DataFrame(cols)


def map_truth_check(geometry, truth: pd.DataFrame, tol: dict) -> pd.DataFrame:
    """Exudyn against every 10th truth line of each axis (corners included), one row.

    The row of :func:`quatspline.engines.truth_check.check_truth` (``skipped``
    without exudyn); a failure raises its :class:`TruthCheckError`.
    """
    from quatspline.engines.truth_check import check_truth, raise_on_failure

    t, r = np.unique(truth.travel_mm), np.unique(truth.rack_mm)
    it = np.unique(np.r_[np.arange(0, t.size, TRUTH_CHECK_STRIDE), t.size - 1])
    ir = np.unique(np.r_[np.arange(0, r.size, TRUTH_CHECK_STRIDE), r.size - 1])
    rows = (it[:, None] * r.size + ir[None, :]).ravel()
    row, _ = check_truth(geometry, truth.iloc[rows], float(tol.get("angle_tol_rad", 1e-12)),
                         float(tol.get("wheel_center_tol_mm", 1e-9)))  # fmt: skip
    raise_on_failure(row)
    return row
