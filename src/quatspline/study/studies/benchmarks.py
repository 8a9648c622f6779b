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
    "design": "table points designed",
    "refusal": "data points (no tame curve: the time to refuse)",
    "surface_evaluate": "query pairs (the surface) or times (the curves)",
    "surface_point": "query pairs or times per call",
    "surface_fit": "grid nodes (travel x rack)",
    "export_query": "table points (each call: 1000 single queries; the C in a C loop)",
}
COLUMNS = ["group", "method", "n", "median_s", "min_s", "rounds", "ratio_vs_scipy"]
# One colour per method (numpy-path twins share it) across the panels, in the
# style's colour cycle order.
_COLORS = [
    "QuaternionBSpline",
    "QuaternionBSpline newton paper",
    "QuaternionBSpline newton natural",
    "QuaternionBSpline newton clamped",
    "QuaternionBSpline newton not-a-knot",
    "QuaternionBSpline fixed-point",
    "Slerp",
    "SQUAD",
    "RotationSpline",
]
NUMPY = " [numpy]"  # method suffix of the numpy path (tests/benchmarks)


def _short(method: str) -> str:
    """Legend label: ``newton natural`` for ``QuaternionBSpline newton natural``."""
    if method.startswith("QuaternionBSpline "):
        return method.removeprefix("QuaternionBSpline ")
    return method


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
    In the fit panels a colour is a solver and end condition: solid with filled
    markers the default (compiled when numba is installed), dotted with open
    markers the numpy path (methods ending in ``[numpy]``). Saved with
    :func:`~quatspline.study.plotting.save_figure` (PNG, PDF and the table as CSV).
    """
    data = df[COLUMNS].reset_index(drop=True)
    plain = FuncFormatter(lambda v, _: f"{v:g}")
    with style():
        cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        colors = dict(zip(_COLORS, cycle * 2, strict=False))
        colors[REFERENCE] = "0.15"  # scipy in near-black everywhere
        fig, axes = plt.subplots(1, 3, figsize=(10.5, 4.5))
        ax_eval, ax_fit, ax_per = axes
        fit_handles = {}
        for (group, method), g in data.groupby(["group", "method"], sort=False):
            g = g.sort_values("n")
            base = method.removesuffix(NUMPY)
            color = colors.get(base)
            numpy_path = method.endswith(NUMPY)
            if group in ("evaluate", "angular_velocity") and method != REFERENCE:
                what = "orientation" if group == "evaluate" else "angular velocity"
                ls = "-" if group == "evaluate" else "--"
                ax_eval.plot(
                    g.n, g.ratio_vs_scipy, "o" + ls, color=color, label=f"{method}, {what}"
                )
            elif group == "fit":
                kw = {"color": color, "label": _short(method), "marker": "o", "ls": "-"}
                if numpy_path:
                    kw.update(ls=":", markerfacecolor="none")
                if method != REFERENCE:
                    ax_fit.plot(g.n, g.ratio_vs_scipy, **kw)
                (line,) = ax_per.plot(g.n, 1e6 * g.median_s / g.n, **kw)
                fit_handles[method] = line
        for ax in axes:
            ax.set_xscale("log")
            ax.set_yscale("log")
        for ax in (ax_eval, ax_fit):
            ax.axhline(1.0, color="0.3", lw=0.8, ls=":")
            ax.set_ylabel(f"throughput / {REFERENCE}'s (same run)")
        ax_eval.set_ylim(ax_eval.get_ylim()[0] / 4.0, ax_eval.get_ylim()[1] * 1.3)
        ax_eval.legend(loc="lower right")
        for ax in axes:
            ax.yaxis.set_major_locator(LogLocator(base=10.0, subs=(1.0, 2.0, 5.0)))
            ax.yaxis.set_major_formatter(plain)
            ax.yaxis.set_minor_formatter(NullFormatter())
        if fit_handles:
            # One legend for both fit panels, below them: default methods, then numpy twins.
            order = sorted(fit_handles, key=lambda m: (m.endswith(NUMPY), m != REFERENCE, m))
            fig.legend(
                [fit_handles[m] for m in order],
                [_short(m) for m in order],
                loc="lower center",
                bbox_to_anchor=(0.67, 0.0),
                ncol=3,
                fontsize="small",
                title="fit: solid = default (compiled with numba), dotted = numpy path",
                title_fontsize="small",
            )
        ax_eval.set_xlabel("query times per call")
        ax_eval.set_title("Evaluation")
        ax_fit.set_xlabel("data points")
        ax_fit.set_title("Fit (construction)")
        ax_per.set_xlabel("data points")
        ax_per.set_ylabel("fit time per data point (µs)")
        ax_per.set_title("Fit cost per point (flat = linear)")
        fig.tight_layout(rect=(0.0, 0.22 if fit_handles else 0.0, 1.0, 1.0))
        return save_figure(fig, stem, data)
