"""The design study: points needed per tolerance, strategy and end conditions.

For each geometry, :func:`design_study` runs :meth:`quatspline.design.Designer.design`
for every (strategy, boundary, tol) of the grid on the exact model and returns
three tables (``results/design/{geometry}.csv``, ``..._tables.csv``,
``..._errors.csv``); :mod:`quatspline.study.figures.design` and
:func:`quatspline.study.report.markdown.design_section` turn them into the figures and
the report section.
The paper's method is constant-angle points with the paper's end conditions
(eq. 17/19). Travel in mm, errors in rad.
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

__all__ = [
    "PAPER_DESIGN",
    "RESULT_COLUMNS",
    "TABLE_COLUMNS",
    "ERROR_COLUMNS",
    "design_study",
    "factor_table",
]

#: The paper's method as a design: (strategy, boundary).
PAPER_DESIGN = ("constant-angle", "paper")
RESULT_COLUMNS = ["geometry", "strategy", "boundary", "tol_rad", "n", "max_err_rad"]
TABLE_COLUMNS = ["geometry", "strategy", "boundary", "tol_rad", "n", "travel_mm"]
ERROR_COLUMNS = ["geometry", "strategy", "boundary", "tol_rad", "travel_mm", "err_rad"]


def _model(geometry_yaml):
    from quatspline.suspension import load_model

    return load_model(geometry_yaml)


def design_study(
    geometry_yaml,
    geometry,
    travel_range,
    tolerances,
    strategies,
    boundaries,
    figure_tol,
    max_n,
    error_samples,
    skip=(),
    log=None,
):
    """Points needed for every (strategy, boundary, tol) on one geometry.

    Returns ``(results, tables, errors)`` DataFrames with
    :data:`RESULT_COLUMNS` (every tolerance and ``figure_tol``),
    :data:`TABLE_COLUMNS` (the points of each table at ``figure_tol``) and
    :data:`ERROR_COLUMNS` (their error at ``error_samples`` travels uniform on
    the range). ``skip`` lists
    ``(strategy, boundary)`` pairs left out. ``log`` (a text stream) gets the
    wall and CPU time of each design.
    """
    from quatspline.design import Designer, ToleranceNotMet, error_along

    model = _model(geometry_yaml)
    designer = Designer(
        model.rotation,
        travel_range,
        rate=model.angular_velocity,
        max_n=int(max_n),
    )
    tols = sorted({float(t) for t in tolerances} | {float(figure_tol)}, reverse=True)
    dense = np.linspace(designer.source.t0, designer.source.t1, int(error_samples))
    rows, tables, errors = [], [], []
    for strategy in strategies:
        for boundary in boundaries:
            if (strategy, boundary) in {tuple(p) for p in skip}:
                continue
            for tol in tols:
                start, cpu = time.perf_counter(), time.process_time()
                try:
                    table = designer.design(tol, strategy, boundary)
                except ToleranceNotMet as exc:
                    raise ValueError(f"config key 'design.max_n': {geometry}: {exc}") from exc
                if log is not None:
                    wall, cpu = time.perf_counter() - start, time.process_time() - cpu
                    print(
                        f"{geometry} {strategy} {boundary} tol={tol:.0e}: n={table.n} "
                        f"max_err={table.max_error:.3g} rad wall {wall:.3f} s cpu {cpu:.3f} s",
                        file=log,
                    )
                key = {
                    "geometry": geometry,
                    "strategy": strategy,
                    "boundary": boundary,
                    "tol_rad": tol,
                }
                rows.append({**key, "n": table.n, "max_err_rad": table.max_error})
                if tol == float(figure_tol):
                    tables.append(pd.DataFrame({**key, "n": table.n, "travel_mm": table.travel}))
                    err = error_along(table.spline, designer.source, dense)
                    errors.append(pd.DataFrame({**key, "travel_mm": dense, "err_rad": err}))
    return (
        pd.DataFrame(rows, columns=RESULT_COLUMNS),
        pd.concat(tables, ignore_index=True)[TABLE_COLUMNS],
        pd.concat(errors, ignore_index=True)[ERROR_COLUMNS],
    )


def factor_table(results: pd.DataFrame) -> pd.DataFrame:
    """Per (geometry, tol): the paper method's n, the best design's n and the factor."""
    rows = []
    for (geometry, tol), g in results.groupby(["geometry", "tol_rad"], sort=False):
        paper = g[(g.strategy == PAPER_DESIGN[0]) & (g.boundary == PAPER_DESIGN[1])]
        best = g.sort_values(["n", "max_err_rad"], kind="stable").iloc[0]
        paper_n = int(paper.n.iloc[0]) if len(paper) else np.nan
        rows.append(
            {
                "geometry": geometry,
                "tol_rad": tol,
                "paper_n": paper_n,
                "best_n": int(best.n),
                "best_strategy": best.strategy,
                "best_boundary": best.boundary,
                "factor": paper_n / int(best.n),
            }
        )
    return pd.DataFrame(rows).sort_values(
        ["geometry", "tol_rad"], ascending=[True, False], kind="stable", ignore_index=True
    )
