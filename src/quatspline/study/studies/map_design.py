"""Map design in the maps study: grid nodes needed per tolerance, against the paper's choice.

For one geometry and each tolerance of the ``maps`` block,
:func:`~quatspline.design.design_map` designs the smallest certified tensor
grid twice: with ``placement="auto"`` and not-a-knot ends (the library's
choice), and with uniform points on both axes and the paper's end conditions
(what a user of the paper's method would tabulate). Each row records the grid,
its node count and the certified max error (rad, ``2 atan2(|v|, |w|)`` of the
relative quaternion) with its location (mm).
"""

from __future__ import annotations

import pandas as pd

__all__ = ["DESIGN_COLUMNS", "MAP_DESIGNS", "map_design_study"]

#: (method label, placement, boundary) of the two designs.
MAP_DESIGNS = (
    ("design_map", "auto", ("not-a-knot", "not-a-knot")),
    ("uniform, paper ends", ("uniform", "uniform"), ("paper", "paper")),
)
DESIGN_COLUMNS = [
    "geometry", "tol_rad", "method", "travel_placement", "rack_placement", "boundary", "nt",
    "nr", "nodes", "max_err_rad", "where_travel_mm", "where_rack_mm",
]  # fmt: skip


def map_design_study(model, geometry: str, travel_range, rack_range, tolerances) -> pd.DataFrame:
    """One row per (tolerance, design) of :data:`MAP_DESIGNS`, columns :data:`DESIGN_COLUMNS`."""
    from quatspline.design import design_map

    rows = []
    for tol in sorted(float(x) for x in tolerances):
        for method, placement, boundary in MAP_DESIGNS:
            d = design_map(model.rotation, travel_range, rack_range, tol, placement=placement,
                           boundary=boundary)  # fmt: skip
            rows.append({
                "geometry": geometry, "tol_rad": tol, "method": method,
                "travel_placement": d.travel_placement, "rack_placement": d.rack_placement,
                "boundary": "/".join(d.boundary), "nt": d.nt, "nr": d.nr, "nodes": d.nt * d.nr,
                "max_err_rad": d.max_error, "where_travel_mm": d.where[0],
                "where_rack_mm": d.where[1],
            })  # fmt: skip
    return pd.DataFrame(rows, columns=DESIGN_COLUMNS)
