r"""Robustness map: where eq. (14), the library's Newton and scipy's RotationSpline fit.

The paper leaves the admissible inputs of eq. (14) open. This module maps
them on synthetic smooth rotation paths (:func:`synthetic_path`) with a
growing angle between successive data points (up to near 180 degrees) and a
growing ratio between neighbouring knot spacings, with the paper's end
conditions, for three methods side by side: ``"fixed-point"`` (the paper's
eq. 14, shortest-arc links), ``"newton"`` (the library's default: Newton with
free links that may exceed pi) and ``"RotationSpline"`` (scipy's, for
reference: its own end conditions). Every case is bounded in time (the
solvers give up with :class:`~quatspline.ConvergenceError` after at most
``max_iter`` iterations, or earlier on a stall or divergence); any other
exception propagates, as a bug. A converged curve is re-checked by
evaluating it at the data (``residual <= 1e-12`` rad), so a wrong curve is
never reported as converged. Angles in rad (degrees in the step column and
the figure only); quaternions scalar-last.
"""

from __future__ import annotations

import warnings

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.colors import ListedColormap
from scipy.spatial.transform import Rotation, RotationSpline

from quatspline.errors import ConvergenceError, CurveWarning
from quatspline.metrics import angle_between, curve_swing
from quatspline.spline import QuaternionBSpline
from quatspline.study.plotting import save_figure, style
from quatspline.study.studies.solver_study import contraction_factor

__all__ = [
    "STATUSES",
    "TABLE_COLUMNS",
    "CURVE_TOL",
    "synthetic_path",
    "solve_case",
    "robustness_table",
    "figure_robustness",
]

#: ``"wrong-curve"`` (solver claims success, curve misses the data) must never occur.
STATUSES = ("converged", "ConvergenceError", "diverged", "wrong-curve")
TABLE_COLUMNS = (
    "step_deg",
    "spacing_ratio",
    "seed",
    "solver",
    "status",
    "iterations",
    "residual_rad",
    "contraction",
    "max_link_rad",
    "max_swing_rad",
)
#: Max angle (rad) between a converged curve and its data points.
CURVE_TOL = 1e-12
_SOLVERS = ("fixed-point", "newton", "RotationSpline")
_TITLES = {
    "fixed-point": "paper eq. (14), shortest arcs",
    "newton": "library Newton, free links",
    "RotationSpline": "scipy RotationSpline",
}
_CONE = np.deg2rad(45.0)  # half-angle of the cone the step axis wanders on
_CMAP = ListedColormap(["#f2a7a0", "#f7e3a1", "#a8d8a0"])  # pale: black text stays legible
_TURN_DEG = (20.0, 40.0)  # range of the axis' azimuth increment per step on the cone


def synthetic_path(n: int, step_rad: float, spacing_ratio: float, seed: int):
    """A smooth, non-commuting rotation path with prescribed steps and spacings.

    ``R_{i+1} = R_i exp(step_rad u_i)`` (body-frame steps), so the angle
    between successive rotations is exactly ``step_rad``; the unit axis
    ``u_i`` wanders smoothly around a cone of half-angle 45 degrees, its
    azimuth advancing by a seeded 20..40 degrees per step (so the axis turns
    by 14..27 degrees between steps whatever ``n``), and successive steps do
    not commute. The knot
    spacings alternate short/long with a seeded jitter and are scaled so
    that ``max(h) / min(h) == spacing_ratio`` exactly (mean spacing 1).

    Parameters
    ----------
    n : int
        Number of data points (>= 3).
    step_rad : float
        Angle between successive data rotations, in (0, pi) rad.
    spacing_ratio : float
        Ratio of the largest to the smallest knot spacing, >= 1.
    seed : int
        Seed of the start rotation, cone orientation, turn rate and jitter.

    Returns
    -------
    times : ndarray, shape (n,)
    rotations : Rotation, length n
    """
    if n < 3:
        raise ValueError(f"n must be >= 3, got {n}")
    if not 0.0 < step_rad < np.pi:
        raise ValueError(f"step_rad must be in (0, pi), got {step_rad!r}")
    if not spacing_ratio >= 1.0:
        raise ValueError(f"spacing_ratio must be >= 1, got {spacing_ratio!r}")
    rng = np.random.default_rng(seed)
    frame = Rotation.random(random_state=rng)
    start = Rotation.random(random_state=rng)
    turn = np.deg2rad(rng.uniform(*_TURN_DEG))  # per step, so the shape does not depend on n
    phi = rng.uniform(0.0, 2.0 * np.pi) + turn * np.arange(n - 1)
    local = np.stack(
        [
            np.full(n - 1, np.cos(_CONE)),
            np.sin(_CONE) * np.cos(phi),
            np.sin(_CONE) * np.sin(phi),
        ],
        axis=1,
    )
    steps = Rotation.from_rotvec(step_rad * frame.apply(local))
    quats = [start]
    for s in steps:  # a path of n data points, not a loop over query points
        quats.append(quats[-1] * s)
    rotations = Rotation.concatenate(quats)

    alt = np.arange(n - 1) % 2 + rng.uniform(-0.25, 0.25, n - 1)
    x = (alt - alt.min()) / (alt.max() - alt.min())
    h = spacing_ratio**x
    times = np.concatenate([[0.0], np.cumsum(h / h.mean())])
    return times, rotations


def solve_case(times, rotations, solver: str, max_iter: int | None = None) -> dict:
    """Fit the paper's curve with one solver; classify the outcome.

    Returns
    -------
    dict
        ``status`` (one of :data:`STATUSES`), ``iterations``, ``residual_rad``
        (for a converged fit the max angle between the curve and the data,
        else the solver's last residual), ``contraction`` (per sweep, from
        :func:`~quatspline.study.studies.solver_study.contraction_factor`;
        fixed-point only, else NaN), ``max_link_rad`` (longest link vector
        ``|w_c|`` of a converged curve, else NaN; pi is the limit of the
        shortest-arc eq. 14, free links may exceed it; NaN for scipy),
        ``max_swing_rad`` (how far a fitted curve wanders from the shortest
        arcs between neighbouring data, :func:`quatspline.metrics.curve_swing`,
        for scipy's curve too; NaN without a curve) and ``history``
        (residuals, rad).

    Notes
    -----
    A :class:`~quatspline.ConvergenceError` is ``"diverged"`` if the
    solver reports divergence, its last residual is not finite, or (fixed
    point) its last residual is above the initial one -- eq. (14) moving
    away from the data, which the solver reports as a stall because the
    residual saturates near pi instead of growing without bound. Otherwise
    (iteration limit, slow stall, stagnating Newton) it is
    ``"ConvergenceError"``. Newton's line search decreases the 2-norm of the
    residual at every step, so it never moves away from the data; its
    max-norm history may still rise, which is not divergence.
    """
    if solver == "RotationSpline":
        spline = RotationSpline(times, rotations)
        with np.errstate(invalid="ignore"):
            residual = float(np.max(angle_between(spline(times), rotations)))
        ok = np.isfinite(residual) and residual <= CURVE_TOL
        swing, _ = curve_swing(times, rotations.as_quat(), lambda tq: spline(tq).as_quat())
        return {
            "status": "converged" if ok else "wrong-curve",
            "iterations": -1,
            "residual_rad": residual,
            "contraction": np.nan,
            "max_link_rad": np.nan,
            "max_swing_rad": swing,
            "history": [],
        }
    try:
        with warnings.catch_warnings():  # a swinging curve warns; its swing is recorded
            warnings.simplefilter("ignore", CurveWarning)
            s = QuaternionBSpline(
                times, rotations, boundary="paper", solver=solver, max_iter=max_iter
            )
    except ConvergenceError as err:
        hist = list(err.history)
        last = hist[-1] if hist else np.nan
        grew = solver == "fixed-point" and bool(hist) and last > hist[0]
        diverged = "diverged" in str(err) or not np.isfinite(last) or grew
        status = "diverged" if diverged else "ConvergenceError"
        iterations = err.iterations
        residual = err.residual if err.residual is not None else last
        max_link = swing = np.nan
    else:
        hist = list(s.residual_history)
        status = "converged" if s.residual <= CURVE_TOL else "wrong-curve"
        iterations, residual = s.iterations, s.residual
        max_link = float(np.max(np.linalg.norm(s.links, axis=1)))
        swing = s.max_swing
    rho = contraction_factor(hist) if solver == "fixed-point" else np.nan
    return {
        "status": status,
        "iterations": int(iterations) if iterations is not None else -1,
        "residual_rad": float(residual) if residual is not None else np.nan,
        "contraction": rho,
        "max_link_rad": max_link,
        "max_swing_rad": swing,
        "history": hist,
    }


def robustness_table(
    steps_deg=(5, 15, 30, 45, 60, 90, 120, 150, 170, 178),
    ratios=(1, 2, 5, 10, 100),
    n: int = 12,
    seeds=(0, 1),
    max_iter_fixed: int = 2000,
) -> pd.DataFrame:
    """Outcome of the three methods over a grid of step angles and spacing ratios.

    Each of ``len(steps_deg) * len(ratios) * len(seeds)`` paths
    (:func:`synthetic_path`) is fitted with ``"fixed-point"`` (at most
    ``max_iter_fixed`` sweeps), ``"newton"`` (default step limit), paper
    end conditions, and scipy's ``"RotationSpline"``. The defaults (n = 12,
    two seeds) take about 25 s on a 2-core box (``results/benchmarks/rules.csv``),
    mostly Newton's path following on the cases where no curve is found
    (spacing ratio 100). The
    converged region of eq. (14) does not depend on ``n`` (checked for n =
    10, 20, 40), since the path's per-step shape does not.

    Returns
    -------
    pandas.DataFrame
        :data:`TABLE_COLUMNS`: ``step_deg`` (angle between successive data
        points, deg), ``spacing_ratio``, ``seed``, ``solver``, ``status``,
        ``iterations``, ``residual_rad`` (rad), ``contraction`` (per sweep,
        fixed-point only), ``max_link_rad`` (converged cases).
    """
    rows = []
    for step in steps_deg:
        for ratio in ratios:
            for seed in seeds:
                times, rotations = synthetic_path(n, np.deg2rad(step), float(ratio), seed)
                for solver in _SOLVERS:
                    out = solve_case(
                        times,
                        rotations,
                        solver,
                        max_iter_fixed if solver == "fixed-point" else None,
                    )
                    out.pop("history")
                    rows.append(
                        {"step_deg": step, "spacing_ratio": ratio, "seed": seed, "solver": solver}
                        | out
                    )
    df = pd.DataFrame(rows, columns=list(TABLE_COLUMNS))
    df.attrs.update({"n": n, "max_iter_fixed": max_iter_fixed})
    return df


def figure_robustness(df: pd.DataFrame, stem):
    """Three heat maps (eq. 14, library Newton, scipy): fraction of seeds fitted.

    Rows: spacing ratio; columns: step angle (deg). Each cell is annotated
    with the converged fraction, the median swing ``s`` of the fitted curves
    (deg, :func:`quatspline.metrics.curve_swing`), the median iterations
    ``k`` of the converged seeds and, for fixed-point, the median measured
    contraction factor per sweep ``rho`` (> 1: moving away from the data). Saved with
    :func:`~quatspline.study.plotting.save_figure` (the table as CSV).
    """
    steps = sorted(df["step_deg"].unique())
    ratios = sorted(df["spacing_ratio"].unique())
    with style():
        fig, axes = plt.subplots(1, 3, figsize=(17.0, 4.9), layout="constrained", sharey=True)
        for ax, solver in zip(axes, _SOLVERS, strict=True):
            d = df[df["solver"] == solver]
            conv = (
                d.assign(ok=d["status"] == "converged")
                .pivot_table(index="spacing_ratio", columns="step_deg", values="ok", aggfunc="mean")
                .reindex(index=ratios, columns=steps)
            )
            rho = d.pivot_table(
                index="spacing_ratio", columns="step_deg", values="contraction", aggfunc="median"
            ).reindex(index=ratios, columns=steps)
            its = (
                d[d["status"] == "converged"]
                .pivot_table(
                    index="spacing_ratio", columns="step_deg", values="iterations", aggfunc="median"
                )
                .reindex(index=ratios, columns=steps)
            )
            swing = (
                d[d["status"] == "converged"]
                .pivot_table(
                    index="spacing_ratio", columns="step_deg", values="max_swing_rad",
                    aggfunc="median",
                )
                .reindex(index=ratios, columns=steps)
            )  # fmt: skip
            im = ax.imshow(conv.to_numpy(float), cmap=_CMAP, vmin=0, vmax=1, aspect="auto")
            for i in range(len(ratios)):
                for j in range(len(steps)):
                    text = f"{conv.iat[i, j]:.2f}"
                    if np.isfinite(swing.iat[i, j]):
                        text += f"\ns={np.degrees(swing.iat[i, j]):.0f}\u00b0"
                    if np.isfinite(its.iat[i, j]) and its.iat[i, j] >= 0:  # scipy: no count
                        text += f"\nk={its.iat[i, j]:.0f}"
                    if solver == "fixed-point" and np.isfinite(rho.iat[i, j]):
                        text += f"\n\u03c1={rho.iat[i, j]:.2f}"
                    ax.text(j, i, text, ha="center", va="center", fontsize=7)
            ax.set_xticks(range(len(steps)), [f"{s:g}" for s in steps])
            ax.set_yticks(range(len(ratios)), [f"{r:g}" for r in ratios])
            ax.set_xlabel("angle between successive data points [deg]")
            ax.set_title(f"{_TITLES[solver]}: fraction fitted")
            ax.grid(False)
        axes[0].set_ylabel("knot spacing ratio max h / min h")
        fig.colorbar(im, ax=axes, label="fraction of seeds fitted", shrink=0.9)
        fig.supxlabel(
            "In each cell: the fraction of seeds fitted (interpolating to 1e-12 rad); "
            "s = median swing of the fitted curves (largest angle from the shortest arc between "
            "neighbouring data points);\nk = median iterations of the fitted seeds; "
            "\u03c1 = median contraction factor of "
            "the residual per fixed-point sweep (\u03c1 < 1 converges, \u03c1 > 1 moves away "
            "from the data).",
            fontsize=8,
        )
        return save_figure(fig, stem, df)
