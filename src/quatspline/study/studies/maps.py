"""The 2-D study: steered kinematic maps (travel x rack) against the interpolants simulators use.

Per geometry, :mod:`~quatspline.study.studies.map_truth` samples the exact
steered truth and cross-checks it against Exudyn. Per (geometry, grid),
:func:`map_fits` builds the grid (its placement per axis:
uniform, or constant-angle in travel computed on the line rack = 0 so the
points form a tensor grid), fits :class:`~quatspline.pose.PoseSurface` with
every end-condition pair and each peer of :mod:`~quatspline.study.studies.map_peers`,
and measures them on the whole truth grid:

* ``max_err_rad``, ``rms_err_rad``: the angle (``2 atan2(|v|, |w|)`` of the
  relative quaternion) between method and truth over every truth sample;
  ``interior_max_err_rad`` outside the first and last three grid lines of
  each axis;
* ``wc_max_err_mm``: the wheel centre's distance. The surface carries its own
  C2 bicubic; a peer's wheel centre is what the same simulator block would do
  with the position columns: bilinear for ``bilinear-slerp``, scipy's
  bicubic ``RectBivariateSpline`` (``s=0``) for the others;
* ``toe_max_err_deg``, ``camber_max_err_deg``: of the alignment angles derived
  from the interpolated rotation (:meth:`alignment_deg`), what an engineer
  reads off a map;
* ``us_per_query``: microseconds per query, 10^4 random pairs (20 for a method
  whose 20 queries take over 5 ms) (a timing, not
  reproducible: excluded from the byte-identity and regression checks).

Travel and rack in mm, angles in rad (degrees for toe and camber only).
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation

from quatspline.metrics import angle_between

__all__ = [
    "SUMMARY_COLUMNS",
    "SURFACE",
    "grid_label",
    "map_fits",
    "map_grid",
    "method_label",
]

SURFACE = "quaternion-surface"
SUMMARY_COLUMNS = [
    "geometry", "grid", "method", "boundary", "max_err_rad", "rms_err_rad",
    "interior_max_err_rad", "wc_max_err_mm", "toe_max_err_deg", "camber_max_err_deg",
    "us_per_query",
]  # fmt: skip
INTERIOR_LINES = 3  # grid lines left out at each end of each axis for the interior error
TIMING_QUERIES = 10_000
SLOW_CALL_S = 0.005  # a method taking longer for 20 queries is timed on 20
TOE_RACKS = (0.0, 0.25, 0.5, 0.75, 1.0)  # fractions of the rack range of the bump-steer lines


def grid_label(nt: int, nr: int) -> str:
    """``"33x17"``: travel points x rack points."""
    return f"{nt}x{nr}"


def method_label(method: str, boundary: str) -> str:
    """The column of a method in ``errors.csv``: ``"quaternion-surface not-a-knot/not-a-knot"``."""
    return method if boundary == "-" else f"{method} {boundary}"


def map_grid(model, nt, nr, placements, travel_range, rack_range):
    """The grid lines (mm) of one map: per axis uniform, or constant-angle in travel at rack 0."""
    from quatspline.suspension import constant_angle_travel

    if placements["travel"] == "constant-angle":
        t = constant_angle_travel(model, int(nt), tuple(map(float, travel_range)))
    else:
        t = np.linspace(*map(float, travel_range), int(nt))
    r = np.linspace(*map(float, rack_range), int(nr))
    return t, r


def _truth_arrays(truth: pd.DataFrame):
    tq, rq = truth.travel_mm.to_numpy(), truth.rack_mm.to_numpy()
    rot = Rotation.from_quat(truth[["qx", "qy", "qz", "qw"]].to_numpy())
    return tq, rq, rot, truth[["wc_x", "wc_y", "wc_z"]].to_numpy()


def _peer_wheel_centre(method, t, r, wc):
    """A peer's wheel centre: bilinear for bilinear-slerp, else scipy's bicubic (s = 0)."""
    from scipy.interpolate import RectBivariateSpline, RegularGridInterpolator

    if method == "bilinear-slerp":
        f = RegularGridInterpolator((t, r), wc, method="linear")
        return lambda tq, rq: f(np.column_stack([tq, rq]))
    splines = [RectBivariateSpline(t, r, wc[..., k], kx=3, ky=3, s=0) for k in range(3)]
    return lambda tq, rq: np.column_stack([s(tq, rq, grid=False) for s in splines])


def _us_per_query(f, t, r, seed=0):
    """Best of three calls on random pairs: 10^4 of them, or 20 for a slow method."""
    rng = np.random.default_rng(seed)
    tq = rng.uniform(t[0], t[-1], TIMING_QUERIES)
    rq = rng.uniform(r[0], r[-1], TIMING_QUERIES)
    n = TIMING_QUERIES
    f(tq[:20], rq[:20])  # first call: lazy tables built outside the timing
    start = time.perf_counter()
    f(tq[:20], rq[:20])
    if time.perf_counter() - start > SLOW_CALL_S:  # e.g. a refit per query: 20 pairs
        n = 20
    best = np.inf
    for _ in range(3):
        start = time.perf_counter()
        f(tq[:n], rq[:n])
        best = min(best, time.perf_counter() - start)
    return 1e6 * best / n


def map_fits(model, geometry: str, truth: pd.DataFrame, grid, placements, boundaries, peers,
             travel_range, rack_range):  # fmt: skip
    """Fit every method on one grid and measure it on the truth (module docstring).

    Returns
    -------
    summary : DataFrame
        One row per (method, boundary), columns :data:`SUMMARY_COLUMNS`.
    errors : DataFrame
        ``travel_mm, rack_mm`` of every truth sample and one angle-error column
        (rad) per method (:func:`method_label`).
    nodes : DataFrame
        The grid the methods interpolate: ``travel_mm, rack_mm, qx..qw, wc_x..wc_z``.
    diagnostics : DataFrame
        Per surface boundary: the residual at the nodes (rad) and the fit time
        (``fit_seconds``, a timing).
    toe : DataFrame
        Bump steer: ``travel_mm, rack_mm, exact`` and one toe column (deg) per
        method, along every truth travel on the :data:`TOE_RACKS` truth lines
        nearest to 0, 1/4, 1/2, 3/4 and 1 of the rack range.
    """
    from quatspline.pose import PoseSurface
    from quatspline.rotations.quaternion import continuous_signs
    from quatspline.study.studies.map_peers import MAP_PEERS

    nt, nr = (int(v) for v in grid)
    label = grid_label(nt, nr)
    t, r = map_grid(model, nt, nr, placements, travel_range, rack_range)
    tt, rr = (a.ravel() for a in np.meshgrid(t, r, indexing="ij"))
    st = model.state(tt, rr)
    rot, wc = st.rotation, st.wheel_center.reshape(nt, nr, 3)
    tq, rq, exact, exact_wc = _truth_arrays(truth)
    interior = ((tq >= t[INTERIOR_LINES]) & (tq <= t[-1 - INTERIOR_LINES])
                & (rq >= r[INTERIOR_LINES]) & (rq <= r[-1 - INTERIOR_LINES]))  # fmt: skip
    toe, camber = truth.toe_deg.to_numpy(), truth.camber_deg.to_numpy()
    rows, errors, diag = [], {"travel_mm": tq, "rack_mm": rq}, []
    lines = np.unique(rq)
    picked = lines[np.unique([np.argmin(np.abs(lines - (lines[0] + f * (lines[-1] - lines[0]))))
                              for f in TOE_RACKS])]  # fmt: skip
    on_lines = np.isin(rq, picked)
    toe_table = {"travel_mm": tq[on_lines], "rack_mm": rq[on_lines], "exact": toe[on_lines]}

    def measure(method, boundary, orientation, position):
        got = orientation(tq, rq)
        err = angle_between(exact, got)
        c, to = model.alignment_deg(got)
        errors[method_label(method, boundary)] = err
        toe_table[method_label(method, boundary)] = to[on_lines]
        rows.append({
            "geometry": geometry, "grid": label, "method": method, "boundary": boundary,
            "max_err_rad": float(err.max()), "rms_err_rad": float(np.sqrt(np.mean(err**2))),
            "interior_max_err_rad": float(err[interior].max()) if interior.any() else np.nan,
            "wc_max_err_mm": float(np.linalg.norm(position(tq, rq) - exact_wc, axis=1).max()),
            "toe_max_err_deg": float(np.abs(to - toe).max()),
            "camber_max_err_deg": float(np.abs(c - camber).max()),
            "us_per_query": _us_per_query(orientation, t, r),
        })  # fmt: skip

    for pair in boundaries:
        bt, br = (str(b) for b in pair)
        kw = {}
        if bt == "clamped":  # the exact end rates of every rack line
            ends = model.state(np.repeat([t[0], t[-1]], nr), np.tile(r, 2))
            w, v = ends.omega_body.reshape(2, nr, 3), ends.wheel_center_velocity.reshape(2, nr, 3)
            kw = dict(start_rates=w[0], end_rates=w[1], start_velocities=v[0], end_velocities=v[1])
        start = time.perf_counter()
        pose = PoseSurface(t, r, rot, wc, (bt, br), **kw)
        seconds = time.perf_counter() - start
        boundary = f"{bt}/{br}"
        diag.append({"geometry": geometry, "grid": label, "boundary": boundary,
                     "node_residual_rad": pose.orientation.residual,
                     "fit_seconds": seconds})  # fmt: skip
        measure(SURFACE, boundary, pose.orientation, pose.wheel_centre)
    for name in peers:
        method = MAP_PEERS[name](t, r, rot)
        measure(name, "-", method, _peer_wheel_centre(name, t, r, wc))
    q = continuous_signs(rot.as_quat())
    nodes = {"travel_mm": tt, "rack_mm": rr}
    nodes.update(zip(("qx", "qy", "qz", "qw"), q.T, strict=True))
    nodes.update(zip(("wc_x", "wc_y", "wc_z"), st.wheel_center.T, strict=True))
    toe_df = pd.DataFrame(toe_table).sort_values(["rack_mm", "travel_mm"], kind="stable")
    return (pd.DataFrame(rows, columns=SUMMARY_COLUMNS), pd.DataFrame(errors),
            pd.DataFrame(nodes), pd.DataFrame(diag), toe_df.reset_index(drop=True))  # fmt: skip
