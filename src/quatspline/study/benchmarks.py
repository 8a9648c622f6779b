"""Benchmark table and figure from pytest-benchmark JSON (``tests/benchmarks``).

Every ratio compares two methods timed in the same run: ``ratio_vs_scipy``
is scipy's ``RotationSpline`` median divided by the method's median in the
same group (task and size), so values above 1 mean faster than scipy, and for
the same number of query times or data points it is also the ratio of
throughputs. Times are wall-clock seconds.
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

from quatspline.study.plotting import save_figure, style

__all__ = ["REFERENCE", "GROUPS", "COLUMNS", "benchmarks_table", "figure_benchmarks"]

REFERENCE = "RotationSpline"
# Tasks of tests/benchmarks, in table order, and what their n counts.
GROUPS = {
    "evaluate": "query times",
    "angular_velocity": "query times",
    "fit": "data points",
    "fit_random": "data points",
    "point_rotation": "query times per call",
    "point_rate": "query times per call",
}
COLUMNS = ["group", "method", "n", "median_s", "min_s", "rounds", "ratio_vs_scipy"]
# One colour per method across the panels (style's colour cycle, in this order).
_COLORS = [
    "QuaternionBSpline",
    "QuaternionBSpline fixed-point",
    "Slerp",
    "SQUAD",
    "QuaternionBSpline newton",
    "RotationSpline",
]


def _labels(bench: dict) -> tuple[str, str, int]:
    """``(group, method, n)`` of one benchmark, from ``extra_info`` or its group name."""
    extra = bench.get("extra_info") or {}
    if {"kind", "method", "n"} <= extra.keys():
        return str(extra["kind"]), str(extra["method"]), int(extra["n"])
    # Fallback: group "<kind> n=<n>"; the method is then the test's name.
    kind, _, size = (bench.get("group") or "").partition(" n=")
    method = bench["name"]
    if not size:
        raise ValueError(
            f"benchmark {bench['name']!r} has neither extra_info nor a '<kind> n=<n>' group"
        )
    return kind, str(method), int(size)


def benchmarks_table(json_path) -> pd.DataFrame:
    """One row per benchmark: ``group, method, n, median_s, min_s, rounds, ratio_vs_scipy``.

    Parameters
    ----------
    json_path : path-like
        Output of ``pytest tests/benchmarks --benchmark-only --benchmark-json=...``.

    Returns
    -------
    pandas.DataFrame
        ``group`` is the task (``evaluate``, ``angular_velocity``, ``fit``),
        ``n`` the query times or data points, ``median_s`` and ``min_s`` in
        seconds per call, ``ratio_vs_scipy`` the ``RotationSpline`` median over
        this median for the same group and ``n`` (NaN without a reference
        row). Sorted by task, ``n`` and method.
    """
    doc = json.loads(Path(json_path).read_text())
    rows = []
    for bench in doc.get("benchmarks", []):
        group, method, n = _labels(bench)
        stats = bench["stats"]
        rows.append(
            {
                "group": group,
                "method": method,
                "n": n,
                "median_s": float(stats["median"]),
                "min_s": float(stats["min"]),
                "rounds": int(stats["rounds"]),
            }
        )
    df = pd.DataFrame(rows, columns=COLUMNS[:-1])
    ref = df[df.method == REFERENCE].set_index(["group", "n"])["median_s"]
    if ref.index.has_duplicates:
        raise ValueError(f"more than one {REFERENCE} benchmark in a group")
    keys = pd.MultiIndex.from_frame(df[["group", "n"]])
    df["ratio_vs_scipy"] = ref.reindex(keys).to_numpy() / df["median_s"].to_numpy()
    order = {g: k for k, g in enumerate(GROUPS)}
    df["_order"] = df["group"].map(order).fillna(len(order))
    df = df.sort_values(["_order", "group", "n", "method"], kind="stable")
    return df.drop(columns="_order").reset_index(drop=True)[COLUMNS]


def figure_benchmarks(df: pd.DataFrame, stem):
    """Throughput ratios against ``RotationSpline`` vs n, and fit time per data point.

    Left: evaluation (orientation, solid; angular velocity, dashed) per query
    time; middle: fit per data point; both as the method's throughput over
    ``RotationSpline``'s in the same run (log axes; 1 = as fast as scipy).
    Right: fit time per data point (microseconds), flat for linear growth.
    Saved with :func:`~quatspline.study.plotting.save_figure` (PNG, PDF and
    the table as CSV).
    """
    data = df[COLUMNS].reset_index(drop=True)
    plain = FuncFormatter(lambda v, _: f"{v:g}")
    with style():
        colors = dict(zip(_COLORS, plt.rcParams["axes.prop_cycle"].by_key()["color"], strict=False))
        fig, axes = plt.subplots(1, 3, figsize=(10.5, 3.6))
        ax_eval, ax_fit, ax_per = axes
        for (group, method), g in data.groupby(["group", "method"], sort=False):
            g = g.sort_values("n")
            color = colors.get(method)
            if group in ("evaluate", "angular_velocity") and method != REFERENCE:
                what = "orientation" if group == "evaluate" else "angular velocity"
                ls = "-" if group == "evaluate" else "--"
                ax_eval.plot(
                    g.n, g.ratio_vs_scipy, "o" + ls, color=color, label=f"{method}, {what}"
                )
            elif group == "fit":
                if method != REFERENCE:
                    ax_fit.plot(g.n, g.ratio_vs_scipy, "o-", color=color, label=method)
                ax_per.plot(g.n, 1e6 * g.median_s / g.n, "o-", color=color, label=method)
        for ax in axes:
            ax.set_xscale("log")
            ax.set_yscale("log")
        for ax in (ax_eval, ax_fit):
            ax.axhline(1.0, color="0.3", lw=0.8, ls=":")
            ax.set_ylabel(f"throughput / {REFERENCE}'s (same run)")
            lo, hi = ax.get_ylim()
            ax.set_ylim(lo / 4.0, hi * 1.3)  # room for the legend below the curves
            ax.yaxis.set_major_locator(LogLocator(base=10.0, subs=(1.0, 2.0, 5.0)))
            ax.legend(loc="lower right")
        for ax in axes:
            ax.yaxis.set_major_formatter(plain)
            ax.yaxis.set_minor_formatter(NullFormatter())
        ax_per.legend()
        ax_eval.set_xlabel("query times per call")
        ax_eval.set_title("Evaluation")
        ax_fit.set_xlabel("data points")
        ax_fit.set_title("Fit (construction)")
        ax_per.set_xlabel("data points")
        ax_per.set_ylabel("fit time per data point (µs)")
        ax_per.set_title("Fit cost per point (flat = linear)")
        fig.tight_layout()
        return save_figure(fig, stem, data)
