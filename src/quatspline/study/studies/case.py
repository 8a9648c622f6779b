"""One case of the study: every variant fitted for one geometry and one n.

Produces the per-variant tables the pipeline writes under
``results/fits/{geometry}/n{n}/``: summary rows, per-sample errors, control
points and solver residual histories. Error = theta_e of the paper (angle
between exact and interpolated orientation over the mean angle between
successive data points); ``interior`` = between data points ``first`` and
``n - last_from_end``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from quatspline.continuity import knot_jumps
from quatspline.metrics import angle_between, curve_swing
from quatspline.study.studies.error_measure import interior_mask, mean_spacing_angle
from quatspline.study.studies.variants import Fit, fit_variant, rotations_of
from quatspline.study.studies.wheel_centre import wheel_centre_error

__all__ = ["SUMMARY_COLUMNS", "CaseTables", "run_case"]

SUMMARY_COLUMNS = [
    "geometry",
    "n",
    "variant",
    "boundary",
    "solver",
    "sampling",
    "theta_deg",
    "max_err",
    "interior_max_err",
    "rms_err",
    "argmax_travel_mm",
    "max_abs_err_rad",
    "datapoint_max_err",
    "velocity_jump",
    "acceleration_jump",
    "jerk_jump",
    "max_swing_rad",
    "iterations",
    "residual_rad",
    "converged",
    "fit_seconds",
    "wc_max_err_mm",
]


@dataclass
class CaseTables:
    """The tables of one case (``curve``: one variant's orientation at the samples)."""

    summary: pd.DataFrame
    errors: pd.DataFrame
    controls: pd.DataFrame
    diagnostics: pd.DataFrame
    curve: pd.DataFrame


def _jumps(fit: Fit, angular_scale: float) -> list[float]:
    # Max knot jumps of velocity, acceleration, jerk, relative to the largest
    # value of each derivative at the knots (dimensionless); NaN for peers.
    s = fit.spline
    if s is None or s.times.size < 3:
        return [np.nan] * 3
    out = []
    for order in (1, 2, 3):
        scale = np.max(np.linalg.norm(s(s.times, order), axis=1))
        out.append(float(np.max(knot_jumps(s, order)) / max(scale, angular_scale)))
    return out


def _quats_of(interpolant):
    """``t -> unit quaternions (m, 4)`` of an interpolant ``t -> Rotation``."""
    return lambda tq: interpolant(tq).as_quat()


def run_case(
    geometry: str,
    n: int,
    truth: pd.DataFrame,
    datapoints: dict,
    grid,
    tol: float,
    max_iter: dict,
    interior=(3, 4),
    curve_of=None,
) -> CaseTables:
    """Fit and evaluate every variant of ``grid`` for one (geometry, n).

    Parameters
    ----------
    geometry : str
        Geometry name (a column of the summary).
    n : int
        Number of data points.
    truth : DataFrame
        ``truth_table`` (travel_mm and quaternion columns used).
    datapoints : dict
        Sampling name (``constant-angle``, ``uniform``) -> ``datapoints_table``.
    grid : list of Variant
        Variants to fit (:func:`~quatspline.study.studies.variants.variant_grid`).
    tol : float
        Solver tolerance in rad.
    max_iter : dict
        Solver name -> iteration limit.
    interior : (int, int)
        ``(first, last_from_end)`` data-point indices bounding the interior.
    curve_of : (variant, boundary, solver), optional
        Variant whose orientations at the samples go to ``CaseTables.curve``
        (scalar-last quaternions), e.g. for the recordings.
    """
    x = truth["travel_mm"].to_numpy()
    exact = rotations_of(truth)
    rows, errors, controls, diags = [], [], [], []
    curve = pd.DataFrame(columns=["travel_mm", "qx", "qy", "qz", "qw"])
    for spec in grid:
        dp = datapoints[spec.sampling]
        data_rot = rotations_of(dp)
        data_x = dp["travel_mm"].to_numpy()
        theta = mean_spacing_angle(data_rot)
        fit = fit_variant(spec, dp, tol, max_iter)
        row = dict(zip(("variant", "boundary", "solver"), spec.key, strict=True))
        row.update(
            geometry=geometry,
            n=n,
            sampling=spec.sampling,
            theta_deg=np.degrees(theta),
            iterations=fit.iterations,
            residual_rad=fit.residual,
            converged=fit.converged,
            fit_seconds=fit.fit_seconds,
        )
        if fit.converged:
            at_x = fit.interpolant(x)
            err = angle_between(exact, at_x)
            if spec.key == curve_of:
                q = at_x.as_quat()
                curve = pd.DataFrame(
                    {"travel_mm": x, "qx": q[:, 0], "qy": q[:, 1], "qz": q[:, 2], "qw": q[:, 3]}
                )
            te = err / theta
            inner = interior_mask(x, data_x, *interior)
            k = int(np.argmax(te))
            at_data = angle_between(data_rot, fit.interpolant(data_x)) / theta
            vj, aj, jj = _jumps(fit, 0.0)
            swing, _ = curve_swing(data_x, data_rot.as_quat(), _quats_of(fit.interpolant))
            row.update(
                max_err=te.max(),
                interior_max_err=te[inner].max(),
                rms_err=float(np.sqrt(np.mean(te**2))),
                argmax_travel_mm=x[k],
                max_abs_err_rad=err.max(),
                datapoint_max_err=at_data.max(),
                velocity_jump=vj,
                acceleration_jump=aj,
                jerk_jump=jj,
                max_swing_rad=swing,
            )
            wc_err = wheel_centre_error(spec, dp, truth)
            if wc_err is None:
                wc_err = np.full(x.size, np.nan)
            else:
                row["wc_max_err_mm"] = float(wc_err.max())
            errors.append(
                pd.DataFrame(
                    {
                        "variant": spec.variant,
                        "boundary": spec.boundary,
                        "solver": spec.solver,
                        "travel_mm": x,
                        "theta_e": te,
                        "err_rad": err,
                        "wc_err_mm": wc_err,
                    }
                )
            )
            if fit.spline is not None:
                q = fit.spline.control_points.as_quat()
                controls.append(
                    pd.DataFrame(
                        {
                            "variant": spec.variant,
                            "boundary": spec.boundary,
                            "solver": spec.solver,
                            "index": np.arange(-1, q.shape[0] - 1),
                            "qx": q[:, 0],
                            "qy": q[:, 1],
                            "qz": q[:, 2],
                            "qw": q[:, 3],
                        }
                    )
                )
        if fit.history:
            diags.append(
                pd.DataFrame(
                    {
                        "variant": spec.variant,
                        "boundary": spec.boundary,
                        "solver": spec.solver,
                        "iteration": np.arange(len(fit.history)),
                        "residual_rad": fit.history,
                    }
                )
            )
        rows.append(row)
    summary = pd.DataFrame(rows).reindex(columns=SUMMARY_COLUMNS)
    ctrl = pd.concat(controls, ignore_index=True) if controls else pd.DataFrame()
    return CaseTables(
        summary,
        pd.concat(errors, ignore_index=True),
        ctrl,
        pd.concat(diags, ignore_index=True) if diags else pd.DataFrame(),
        curve,
    )
