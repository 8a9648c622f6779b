"""The report's section on steered corners (2-D maps): a sentence and a table.

Both from ``results/maps/summary.csv`` (:mod:`quatspline.study.studies.maps`).
"""

from __future__ import annotations

import pandas as pd

__all__ = ["maps_section"]

_SURFACE = ("quaternion-surface", "not-a-knot/not-a-knot")
_BILINEAR = ("bilinear-slerp", "-")
_COLUMNS = {
    "max_err_rad": "max err (rad)",
    "interior_max_err_rad": "interior max (rad)",
    "rms_err_rad": "rms (rad)",
    "wc_max_err_mm": "wheel centre (mm)",
    "toe_max_err_deg": "toe (deg)",
    "camber_max_err_deg": "camber (deg)",
}


def _grid_nodes(label: str) -> int:
    a, b = label.split("x")
    return int(a) * int(b)


def maps_section(summary: pd.DataFrame, geometry: str) -> tuple[str, pd.DataFrame]:
    """Intro and table of the "Steered corners (2-D maps)" section.

    The sentence compares, on every grid, the not-a-knot surface with bilinear
    slerp (what simulator look-up blocks do) over all geometries; the table
    shows every method on ``geometry`` at the middle grid (timings left out:
    ``us_per_query`` is in results/maps/summary.csv).
    """
    parts = []
    for label in sorted(summary.grid.unique(), key=_grid_nodes):
        g = summary[summary.grid == label].set_index(["method", "boundary"])
        if _SURFACE in g.index and _BILINEAR in g.index:
            ratio = g.loc[[_BILINEAR]].max_err_rad.max() / g.loc[[_SURFACE]].max_err_rad.max()
            parts.append(
                f"{label}: max {g.loc[[_SURFACE]].max_err_rad.max():.2g} rad against "
                f"{g.loc[[_BILINEAR]].max_err_rad.max():.2g} ({ratio:.0f}x)"
            )
    grids = sorted(summary.grid.unique(), key=_grid_nodes)
    middle = grids[len(grids) // 2]
    shown = summary[(summary.geometry == geometry) & (summary.grid == middle)]
    names = ", ".join(dict.fromkeys(summary.geometry))
    intro = (
        f"Travel x rack maps of {names} (the config's `maps.geometries`; "
        "`quatspline.QuaternionSurface`, a curve of "
        "curves, against the interpolants simulators use on the same grid), measured on the "
        "exact steered truth (its Exudyn check: results/maps/{geometry}/truth_check.csv). "
        "The not-a-knot surface against bilinear slerp, worst over the geometries: "
        + "; ".join(parts)
        + f". Every method on {geometry} at {middle} (all: results/maps/summary.csv):"
    )
    table = shown[["method", "boundary", *_COLUMNS]].rename(columns=_COLUMNS)
    return intro, table.reset_index(drop=True)
