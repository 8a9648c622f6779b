r"""Convergence-order study: error versus number of data points, for every method.

For each ``n`` the look-up table is sampled from the exact suspension model
(constant angle between successive points, as in the paper, or uniform in
travel), every method is fitted, and its error against the exact rotation is
measured on ``n_samples`` travels uniform on ``travel_range``: the absolute
angle (rad, ``2 atan2(|v|, |w|)``) and the paper's relative
:math:`\theta_e` (that angle over the mean data spacing angle), over the whole
range and over the interior (:func:`~quatspline.study.studies.error_measure.interior_mask`).

The paper's interior (outside the first and last k = 4 data points) still
lies in the boundary layer of the end conditions, which decays only by a
constant factor per data interval (about 2 - sqrt(3) = 0.27 for cubic
interpolation), so its order is that of the end condition.
``core_max_abs_err_rad``, the max over the middle half of ``travel_range``,
is geometrically far from the ends: on the default geometry it no longer
depends on the end condition for n >= 65 and shows the order of the curve
itself.

Orders of convergence are least-squares slopes of ``-log(err)`` versus
``log(n)``. With near-constant spacing angle :math:`\bar\theta \propto 1/n`,
so the order of :math:`\theta_e` is that of the absolute error minus one.
Travel in mm, angles in rad (degrees only in figure labels).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from quatspline.metrics import angle_between
from quatspline.study.plotting import save_figure, style
from quatspline.study.studies.error_measure import interior_mask, mean_spacing_angle
from quatspline.study.studies.methods import QUATSPLINE, fit_method
from quatspline.study.studies.peers import PEERS
from quatspline.suspension import constant_angle_travel, uniform_travel

__all__ = [
    "DEFAULT_NS",
    "DEFAULT_METHODS",
    "SAMPLINGS",
    "TABLE_COLUMNS",
    "ORDER_COLUMNS",
    "ORDER_N_MIN",
    "ROUNDOFF_FLOOR_RAD",
    "data_travel",
    "convergence_table",
    "convergence_orders",
    "figure_convergence",
]

DEFAULT_NS = (9, 17, 33, 49, 65, 98, 129, 257, 513)
#: (method, boundary) pairs: the paper's curve with every end condition, then the peers.
DEFAULT_METHODS = (
    (QUATSPLINE, "paper"),
    (QUATSPLINE, "natural"),
    (QUATSPLINE, "clamped"),
    (QUATSPLINE, "not-a-knot"),
    *((p, None) for p in PEERS),
)
SAMPLINGS = ("constant-angle", "uniform")
TABLE_COLUMNS = (
    "method",
    "boundary",
    "n",
    "max_theta_e",
    "interior_max_theta_e",
    "max_abs_err_rad",
    "interior_max_abs_err_rad",
    "core_max_abs_err_rad",
)
ORDER_COLUMNS = (
    "method",
    "boundary",
    "order_max",
    "order_interior",
    "order_abs",
    "order_interior_abs",
    "order_core_abs",
    "n_fit",
)
#: Smallest n used in the order fits (coarser tables are pre-asymptotic).
ORDER_N_MIN = 33
#: Errors at or below this (rad) are round-off, not truncation: excluded from fits.
ROUNDOFF_FLOOR_RAD = 1e-14


def data_travel(model, n: int, travel_range=(-80.0, 80.0), sampling="constant-angle"):
    """Look-up-table travels (mm): constant angle between points, or uniform."""
    if sampling == "constant-angle":
        return constant_angle_travel(model, n, travel_range)
    if sampling == "uniform":
        return uniform_travel(n, travel_range)
    raise ValueError(f"unknown sampling {sampling!r}; expected one of {SAMPLINGS}")


def _method_pairs(methods):
    pairs = []
    for m in methods:
        method, boundary = (m, None) if isinstance(m, str) else m
        pairs.append((method, boundary))
    return pairs


def _fit(model, method, boundary, travel, data):
    rates = {}
    if method == QUATSPLINE and boundary == "clamped":
        # exact body-frame end rates (rad/mm) of the model
        w = model.angular_velocity(travel[[0, -1]], frame="body")
        rates = {"start_rate": w[0], "end_rate": w[1]}
    return fit_method(method, travel, data, boundary=boundary, **rates)


def convergence_table(
    model,
    ns=DEFAULT_NS,
    travel_range=(-80.0, 80.0),
    n_samples: int = 500,
    sampling: str = "constant-angle",
    methods=DEFAULT_METHODS,
    interior=(3, 4),
) -> pd.DataFrame:
    """Max and interior errors of every method for every number of data points.

    Parameters
    ----------
    model : DoubleWishbone
        Exact kinematics (ground truth and data points).
    ns : sequence of int
        Numbers of data points.
    travel_range : (float, float)
        Travel interval (mm) of the table and of the samples.
    n_samples : int
        Error samples uniform on ``travel_range`` (the paper uses 500).
    sampling : {"constant-angle", "uniform"}
        Placement of the data points.
    methods : sequence
        ``(method, boundary)`` pairs or bare method names (boundary None:
        ``"paper"`` for quatspline, the fixed one for peers). The clamped
        quatspline uses the model's exact body-frame rates at the ends.
    interior : (int, int)
        ``(first, last_from_end)`` of :func:`~quatspline.study.studies.error_measure.interior_mask`.

    Returns
    -------
    pandas.DataFrame
        :data:`TABLE_COLUMNS`: ``method, boundary, n, max_theta_e,
        interior_max_theta_e`` (dimensionless), ``max_abs_err_rad,
        interior_max_abs_err_rad`` (rad) and ``core_max_abs_err_rad`` (rad,
        middle half of ``travel_range``).

    Notes
    -----
    Errors are maxima over the ``n_samples`` samples only. Once the data
    spacing approaches the sample spacing (n near ``n_samples``) a sample
    rarely hits an error peak and the max is underestimated; use
    ``n_samples`` of about ten times the largest n for clean orders.
    """
    lo, hi = (float(x) for x in travel_range)
    samples = np.linspace(lo, hi, n_samples)
    truth = model.rotation(samples)
    core = np.abs(samples - 0.5 * (lo + hi)) <= 0.25 * (hi - lo)
    pairs = _method_pairs(methods)
    rows = []
    for n in ns:
        travel = data_travel(model, int(n), (lo, hi), sampling)
        data = model.rotation(travel)
        mask = interior_mask(samples, travel, *interior)
        spacing = mean_spacing_angle(data)
        for method, boundary in pairs:
            f = _fit(model, method, boundary, travel, data)
            err = angle_between(truth, f(samples))
            inner = float(np.max(err[mask])) if mask.any() else np.nan
            rows.append(
                {
                    "method": method,
                    "boundary": f.boundary,
                    "n": int(n),
                    "max_theta_e": float(np.max(err)) / spacing,
                    "interior_max_theta_e": inner / spacing,
                    "max_abs_err_rad": float(np.max(err)),
                    "interior_max_abs_err_rad": inner,
                    "core_max_abs_err_rad": float(np.max(err[core])),
                }
            )
    df = pd.DataFrame(rows, columns=list(TABLE_COLUMNS))
    df.attrs.update({"sampling": sampling, "n_samples": n_samples, "travel_range": (lo, hi)})
    return df


def _slope(n, err):
    return float(np.polyfit(np.log(n), -np.log(err), 1)[0]) if n.size >= 2 else np.nan


def convergence_orders(
    df: pd.DataFrame, n_min: int = ORDER_N_MIN, floor_rad: float = ROUNDOFF_FLOOR_RAD
) -> pd.DataFrame:
    """Fitted orders of convergence per method and boundary.

    The order is the least-squares slope of ``-log(err)`` versus ``log(n)``
    over the asymptotic range ``n >= n_min`` (default 33, i.e. 33..513 for the
    default grid). A table whose interior absolute error is at or below
    ``floor_rad`` (default 1e-14 rad, a few tens of ulps of the angle) -- or
    whose core error is -- is at the round-off floor and is left out of all
    fits of its row, so the slope measures truncation error only. Fewer than
    two usable ``n`` give NaN.

    Returns
    -------
    pandas.DataFrame
        :data:`ORDER_COLUMNS`: ``method, boundary``, ``order_max`` and
        ``order_interior`` (of max / interior theta_e), ``order_abs`` and
        ``order_interior_abs`` (of the absolute errors), ``order_core_abs``
        (middle half of the range; NaN if the column is absent) and ``n_fit``,
        the n used (comma-separated).
    """
    rows = []
    for (method, boundary), g in df.groupby(["method", "boundary"], sort=False):
        floor = g["interior_max_abs_err_rad"]
        if "core_max_abs_err_rad" in g:
            floor = np.minimum(floor, g["core_max_abs_err_rad"])
        g = g[(g["n"] >= n_min) & (floor > floor_rad)].sort_values("n")
        n = g["n"].to_numpy(dtype=float)
        core = g["core_max_abs_err_rad"].to_numpy() if "core_max_abs_err_rad" in g else None
        rows.append(
            {
                "method": method,
                "boundary": boundary,
                "order_max": _slope(n, g["max_theta_e"].to_numpy()),
                "order_interior": _slope(n, g["interior_max_theta_e"].to_numpy()),
                "order_abs": _slope(n, g["max_abs_err_rad"].to_numpy()),
                "order_interior_abs": _slope(n, g["interior_max_abs_err_rad"].to_numpy()),
                "order_core_abs": np.nan if core is None else _slope(n, core),
                "n_fit": ",".join(str(int(k)) for k in n),
            }
        )
    out = pd.DataFrame(rows, columns=list(ORDER_COLUMNS))
    out.attrs.update({"n_min": n_min, "floor_rad": floor_rad})
    return out


_PEER_STYLE = {
    "scipy-rotationspline": ("#d62728", "s", "-"),
    "scipy-slerp": ("#000000", "v", ":"),
    "squad": ("#2ca02c", "^", "-"),
    "quat-cubic": ("#ff7f0e", "D", "--"),
    "rotvec-cubic-natural": ("#9467bd", "<", "-."),
    "rotvec-cubic-not-a-knot": ("#8c564b", ">", "--"),
}
_QS_STYLE = {  # the paper's curve: blue family, one marker per end condition
    "paper": ("#1f77b4", "o", "-"),
    "natural": ("#17becf", "x", "-"),
    "clamped": ("#0b3d91", "+", "-"),
    "not-a-knot": ("#6baed6", "*", "-"),
}


def _style_of(method, boundary):
    if method == QUATSPLINE:
        return _QS_STYLE.get(boundary, ("#1f77b4", "o", "-"))
    return _PEER_STYLE.get(method, ("k", ".", "-"))


def _label(method, boundary):
    if method == QUATSPLINE:
        return f"quatspline ({boundary})"
    return method


def figure_convergence(df: pd.DataFrame, stem):
    """Log-log figure of the interior max absolute error versus n.

    One line per (method, boundary) of a :func:`convergence_table` frame;
    wide pale guide lines show slopes n^-2 and n^-4. Saved with
    :func:`~quatspline.study.plotting.save_figure` (PNG, PDF and the frame as CSV).
    """
    with style():
        fig, ax = plt.subplots(figsize=(7.6, 4.4), layout="constrained")
        for (method, boundary), g in df.groupby(["method", "boundary"], sort=False):
            g = g.sort_values("n")
            color, marker, ls = _style_of(method, boundary)
            ax.loglog(
                g["n"],
                g["interior_max_abs_err_rad"],
                color=color,
                marker=marker,
                linestyle=ls,
                markersize=5,
                label=_label(method, boundary),
            )
        n = np.array([df["n"].min(), df["n"].max()], dtype=float)
        top = float(df["interior_max_abs_err_rad"].max())
        for p in (2, 4):
            ax.loglog(n, top * (n / n[0]) ** -p, color="0.75", lw=2.5, alpha=0.6, zorder=0)
            ax.annotate(
                f"$n^{{-{p}}}$",
                (n[1], top * (n[1] / n[0]) ** -p),
                xytext=(-2, -5),
                textcoords="offset points",
                fontsize=8,
                color="0.35",
                ha="right",
                va="top",
            )
        ax.set_xlabel("number of data points n")
        ax.set_ylabel("interior max angle error [rad]")
        ax.set_title("Convergence: interior max error vs n (log-log)")
        ax.set_xticks(sorted(df["n"].unique()), [str(k) for k in sorted(df["n"].unique())])
        ax.minorticks_off()
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
        return save_figure(fig, stem, df)
