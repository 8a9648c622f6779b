"""Verdicts on the seed paper's claims (``paper/claims.yaml``) from the study's results.

Each claim names a check; a check turns the results into one number, and the
claim's thresholds turn it into a verdict: ``reproduced``, ``partly`` or
``not``. A check that the grid cannot answer (a partial run without the n,
geometry or solver it needs) gives ``not tested`` with the reason, never
``not``. Checks use the paper's method (config ``paper_method``) on every
geometry, except the error levels, which are the paper geometry's numbers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

__all__ = ["VERDICTS", "Evidence", "Untested", "verdict", "evaluate_claims", "interval_maxima"]

VERDICTS = ("reproduced", "partly", "not", "not tested")


class Untested(Exception):
    """Raised by a check when the grid lacks what it needs; the message says what."""


@dataclass
class Evidence:
    """What the checks read: the summary and, per (geometry, n), errors and data travels."""

    summary: pd.DataFrame
    errors: dict  # (geometry, n) -> DataFrame with variant, boundary, solver, travel_mm, theta_e
    travel: dict  # (geometry, n) -> data-point travels of the paper method's sampling
    paper_method: dict
    paper_geometry: str
    interior: tuple = (3, 4)

    def method_rows(self) -> pd.DataFrame:
        """Summary rows of the paper's method."""
        s = self.summary
        pm = self.paper_method
        return s[
            (s.variant == pm["variant"])
            & (s.boundary == pm["boundary"])
            & (s.solver == pm["solver"])
        ]


def verdict(value: float, reproduced: float, partly: float, higher_is_better=False) -> str:
    """``reproduced`` / ``partly`` / ``not`` for a measured value and two thresholds."""
    if value is None or not np.isfinite(value):
        return "not"
    if higher_is_better:
        return "reproduced" if value >= reproduced else "partly" if value >= partly else "not"
    return "reproduced" if value <= reproduced else "partly" if value <= partly else "not"


def interval_maxima(travel_samples, theta_e, data_travel) -> np.ndarray:
    """Max theta_e of the samples inside each data interval ``[T_j, T_{j+1})``."""
    j = np.clip(
        np.searchsorted(data_travel, travel_samples, side="right") - 1, 0, len(data_travel) - 2
    )
    out = np.full(len(data_travel) - 1, np.nan)
    np.fmax.at(out, j, theta_e)
    return out


def _method_rows(ev):
    rows = ev.method_rows()
    if rows.empty:
        pm = ev.paper_method
        raise Untested(
            f"the paper's method ({pm['variant']}, {pm['boundary']}, {pm['solver']}) is not in "
            "the grid"
        )
    return rows


def _round_off(v: float) -> str:
    """A round-off-level value to one digit: its last digits move with the CPU's kernels."""
    return f"{v:.0e}"


def _datapoint_error(ev, claim):
    rows = _method_rows(ev)
    v = float(rows.datapoint_max_err.max())
    worst = rows.loc[rows.datapoint_max_err.idxmax()]
    where = f"({worst.geometry}, n = {worst.n})"
    return v, f"max theta_e at the data points {_round_off(v)} {where}", False


def _argmax_outside(ev, claim):
    first, last = ev.interior
    hits, total, where = 0, 0, []
    for _, r in _method_rows(ev).iterrows():
        tr = ev.travel[(r.geometry, r.n)]
        inside = tr[first] <= r.argmax_travel_mm <= tr[len(tr) - last]
        hits += not inside
        total += 1
        where.append(f"{r.geometry} n={r.n}: {r.argmax_travel_mm:+.1f} mm")
    frac = hits / total
    return (
        frac,
        f"{hits}/{total} cases with the largest error outside the interior ("
        + "; ".join(where)
        + ")",
        True,
    )


def _interior_flatness(ev, claim):
    first, last = ev.interior
    pm = ev.paper_method
    _method_rows(ev)
    ratios = {}
    for (g, n), e in ev.errors.items():
        e = e[
            (e.variant == pm["variant"])
            & (e.boundary == pm["boundary"])
            & (e.solver == pm["solver"])
        ]
        tr = ev.travel[(g, n)]
        m = interval_maxima(e.travel_mm.to_numpy(), e.theta_e.to_numpy(), tr)
        inner = m[first : len(tr) - last]
        inner = inner[np.isfinite(inner)]
        ratios[(g, n)] = float(inner.max() / inner.min()) if inner.size else np.nan
    worst = max(ratios, key=ratios.get)
    v = ratios[worst]
    return (
        v,
        (
            f"largest/smallest interval max of theta_e in the interior: worst {v:.2f} "
            f"({worst[0]}, n = {worst[1]}), median {np.median(list(ratios.values())):.2f}"
        ),
        False,
    )


def _paper_level(ev, n):
    rows = _method_rows(ev)
    r = rows[(rows.geometry == ev.paper_geometry) & (rows.n == n)]
    if r.empty:
        grid = sorted(set(rows[rows.geometry == ev.paper_geometry].n))
        raise Untested(f"n = {n} is not in the grid (n_points {grid}, {ev.paper_geometry})")
    return float(r.interior_max_err.iloc[0]), rows


def _interior_level(ev, claim):
    n, expected = claim["n"], float(claim["expected"])
    v, rows = _paper_level(ev, n)
    factor = max(v / expected, expected / v) if np.isfinite(v) and v > 0 else np.nan
    others = rows[rows.n == n]
    detail = ", ".join(f"{r.geometry} {r.interior_max_err:.2e}" for _, r in others.iterrows())
    return (
        factor,
        (
            f"interior max theta_e at n = {n}: {v:.2e} on {ev.paper_geometry} vs "
            f"{expected:.0e} in the paper (factor {factor:.2f}); all: {detail}"
        ),
        False,
    )


def _interior_below(ev, claim):
    n, ref = claim["n"], claim["reference_n"]
    v, _ = _paper_level(ev, n)
    r, _ = _paper_level(ev, ref)
    ratio = v / r
    return (
        ratio,
        (
            f"interior max theta_e at n = {n}: {v:.2e}, {ratio:.3f} x the n = {ref} "
            f"level {r:.2e} ({ev.paper_geometry})"
        ),
        False,
    )


def _c2(ev, claim):
    rows = _method_rows(ev)
    v = float(np.nanmax(rows[["velocity_jump", "acceleration_jump"]].to_numpy()))
    j = float(np.nanmin(rows.jerk_jump))
    return (
        v,
        (
            f"max relative jump at the knots: velocity/acceleration {_round_off(v)}; the jerk "
            f"jumps by at least {j:.2f} (so the check can see a jump)"
        ),
        False,
    )


def _fixed_point(ev, claim):
    s = ev.summary[ev.summary.solver == "fixed-point"]
    if s.empty:
        raise Untested("no fixed-point fits in the grid (config key 'solvers')")
    ok = s.converged.astype(bool)
    frac = float(ok.mean()) if len(s) else np.nan
    its = s[ok].iterations
    detail = (
        (
            f"{int(ok.sum())}/{len(s)} fixed-point fits converged from q_i = Q_i "
            f"({its.min()}-{its.max()} sweeps)"
        )
        if len(its)
        else "no fixed-point fits"
    )
    return frac, detail, True


_CHECKS = {
    "datapoint_error": _datapoint_error,
    "argmax_outside_interior": _argmax_outside,
    "interior_flatness": _interior_flatness,
    "interior_level": _interior_level,
    "interior_below": _interior_below,
    "c2_continuity": _c2,
    "fixed_point_converges": _fixed_point,
}


def evaluate_claims(claims: list[dict], evidence: Evidence) -> pd.DataFrame:
    """One row per claim: ``id, check, measured, verdict, detail, quote``."""
    rows = []
    for c in claims:
        if c["check"] not in _CHECKS:
            raise ValueError(
                f"claim {c['id']!r}: unknown check {c['check']!r}; "
                f"expected one of {sorted(_CHECKS)}"
            )
        try:
            value, detail, higher = _CHECKS[c["check"]](evidence, c)
            result = verdict(value, float(c["reproduced"]), float(c["partly"]), higher)
        except Untested as why:
            value, detail, result = np.nan, f"not tested: {why}", "not tested"
        rows.append(
            {
                "id": c["id"],
                "check": c["check"],
                "measured": value,
                "verdict": result,
                "detail": detail,
                "quote": c["quote"],
            }
        )
    return pd.DataFrame(rows)
