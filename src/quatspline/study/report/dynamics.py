"""The report's section "What the table buys": a sentence and the table of errors and speed-ups.

From ``results/dynamics/summary.csv`` (:mod:`quatspline.study.studies.dynamics`).
The speed-ups are timings of one run on one machine (measured side by side in
one job); the errors are results.
"""

from __future__ import annotations

import pandas as pd

from quatspline.study.studies.dynamics import speedup_table

__all__ = ["DYNAMICS_TITLE", "dynamics_section", "headline"]

DYNAMICS_TITLE = "What the table buys"
_COLUMNS = {
    "max_travel_err_mm": "travel err (mm)",
    "max_angle_err_rad": "angle err (rad)",
    "max_spring_force_err_N": "spring force err (N)",
    "seconds_per_simulated_second": "s per simulated s",
    "speed_up_over_exact": "speed-up",
}


def headline(summary: pd.DataFrame) -> str:
    """One sentence: each table's speed-up range and its worst travel and angle error."""
    df = speedup_table(summary)
    parts = []
    for name, rows in df[df.kinematics.str.startswith("table:")].groupby("kinematics", sort=False):
        parts.append(
            f"{name[len('table:') :]} {rows.speed_up_over_exact.min():.1f}-"
            f"{rows.speed_up_over_exact.max():.1f}x faster than the exact kinematics, "
            f"trajectory within {rows.max_travel_err_mm.max():.1g} mm and "
            f"{rows.max_angle_err_rad.max():.1g} rad"
        )
    return "; ".join(parts)


def dynamics_section(summary: pd.DataFrame) -> tuple[str, pd.DataFrame]:
    """Intro and table of the "What the table buys" section."""
    ex = summary[summary.kinematics == "exudyn"]
    exudyn = (
        f" Exudyn's full multibody corner (light arms) differs from the reduced exact model by "
        f"at most {ex.max_travel_err_mm.max():.2g} mm (the arm mass's effect; the notes give "
        "both arm masses and the massless limit)."
        if len(ex)
        else ""
    )
    intro = (
        "A corner's dynamics (quatspline.dynamics: one degree of freedom, RK4 at a fixed step) "
        "driven by each table against the same model with the exact kinematics: the largest "
        "travel, orientation and spring-force error of the trajectory and the wall time per "
        "simulated second, measured side by side in one job (timings of this run and machine). "
        f"Tables: {headline(summary)}.{exudyn} Step halving moves each table's effect by less "
        "than 1 % (results/dynamics/summary.csv notes). Figures: Studies, What the table buys."
    )
    table = speedup_table(summary).rename(columns=_COLUMNS)
    return intro, table.reset_index(drop=True)
