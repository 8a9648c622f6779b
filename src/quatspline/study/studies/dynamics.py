"""What the table buys: a corner's dynamics driven by tables, against exact and Exudyn.

One case is a (geometry, road) pair of the config's ``dynamics`` block. In one
process, one after the other on the same machine, :func:`dynamics_case` runs

* the reduced corner (:mod:`quatspline.dynamics`) with the **exact**
  kinematics (the reference of every error),
* the same corner with each **table** (``table:NAME``): a
  :class:`~quatspline.pose.PoseSpline` through the exact poses at the table's
  travels (:meth:`~quatspline.dynamics.TableKinematics.from_model`), either
  the paper's constant-angle points (``points: constant-angle``, ``n``) or
  the travels of a design of the pipeline's design study
  (``points: design``: ``results/design/{geometry}_tables.csv`` at
  ``design.figure_tol``, ``strategy`` and ``boundary``),
* **Exudyn**'s full multibody corner (arms with mass) at each arm mass
  ratio, at its own step ``exudyn_dt`` (generalized-alpha is second order)
  read on the reduced models' time grid,

all with the exact model's spring free length, so that the reduced runs
differ only by their kinematics. Every reduced run is repeated at ``dt / 2``:
the change of each table's effect (its difference from exact) under halving
is the integration error of the measured effect
(:func:`~quatspline.dynamics.effect_halving`, without running the ``dt`` runs
twice); it is written to the row's note and must stay below 1 % of the effect.

Outputs: the time series of every run at ``dt`` (Exudyn: the smallest arm
mass) and one summary row per kinematics (:data:`SUMMARY_COLUMNS`).
``seconds_per_simulated_second`` is a timing (wall clock over simulated
time after an untimed warm-up run; the faster of the ``dt`` run and the
``dt / 2`` run per step, scaled to ``dt``; Exudyn's the faster of its arm
masses, at its own step), excluded from the byte-identity and regression checks.
"""

from __future__ import annotations

import sys

import numpy as np
import pandas as pd

from quatspline.dynamics import (
    ROADS,
    CornerDynamics,
    ExactKinematics,
    Run,
    TableKinematics,
    compare,
    load_parameters,
    simulate,
)
from quatspline.dynamics.simulate import _differences, rotation_angle

__all__ = [
    "ERROR_COLUMNS",
    "HALVING_LIMIT",
    "SERIES_COLUMNS",
    "SUMMARY_COLUMNS",
    "build_tables",
    "dynamics_case",
    "speedup_table",
    "trajectory_errors",
]

ERROR_COLUMNS = ["max_travel_err_mm", "max_angle_err_rad", "max_spring_force_err_N"]
SUMMARY_COLUMNS = ["geometry", "road", "kinematics", *ERROR_COLUMNS,
                   "seconds_per_simulated_second", "note"]  # fmt: skip
SERIES_COLUMNS = ["kinematics", "time_s", "travel_mm", "wc_x_mm", "wc_y_mm", "wc_z_mm",
                  "qx", "qy", "qz", "qw", "spring_force_N", "tyre_force_N", "road_mm"]  # fmt: skip
#: The largest accepted change of a table's effect when the step is halved (relative).
HALVING_LIMIT = 1e-2


def build_tables(model, specs, travel_range, rtol=1e-12, design_tables=None) -> list:
    """The :class:`~quatspline.dynamics.TableKinematics` of the config's ``tables`` entries.

    ``specs``: dicts with ``name``, ``points`` (``constant-angle`` with ``n``,
    or ``design`` with ``strategy``), ``boundary``. ``design_tables``: the
    design study's ``{geometry}_tables.csv`` (path or DataFrame), needed by
    ``points: design``.
    """
    from quatspline.suspension import constant_angle_travel

    out = []
    for spec in specs:
        if spec["points"] == "constant-angle":
            travel = constant_angle_travel(model, int(spec["n"]), tuple(travel_range), rtol=rtol)
        else:
            if design_tables is None:
                raise ValueError(f"table {spec['name']!r}: points 'design' needs the design tables")
            d = design_tables
            d = d if isinstance(d, pd.DataFrame) else pd.read_csv(d)
            rows = d[(d.strategy == spec["strategy"]) & (d.boundary == spec["boundary"])]
            if rows.empty:
                raise ValueError(
                    f"table {spec['name']!r}: the design study has no {spec['strategy']} table "
                    f"with boundary {spec['boundary']!r}"
                )
            travel = rows.travel_mm.to_numpy(float)
        out.append(TableKinematics.from_model(model, travel, spec["boundary"], spec["name"]))
    return out


def _on_grid(run: Run, every: int, dt: float) -> Run:
    """``run`` read at every ``every``-th step (a finer Exudyn run on the ``dt`` grid)."""
    fields = ("time", "travel", "velocity", "wheel_centre", "quaternion", "spring_force",
              "damper_force", "tyre_force", "road")  # fmt: skip
    return Run(run.kinematics, dt, *(getattr(run, f)[::every] for f in fields), run.wall_time)


def _series(run: Run, kinematics: str) -> pd.DataFrame:
    return pd.DataFrame({
        "kinematics": kinematics, "time_s": run.time, "travel_mm": run.travel,
        "wc_x_mm": run.wheel_centre[:, 0], "wc_y_mm": run.wheel_centre[:, 1],
        "wc_z_mm": run.wheel_centre[:, 2], "qx": run.quaternion[:, 0], "qy": run.quaternion[:, 1],
        "qz": run.quaternion[:, 2], "qw": run.quaternion[:, 3],
        "spring_force_N": run.spring_force, "tyre_force_N": run.tyre_force, "road_mm": run.road,
    })  # fmt: skip


def _halving(table: tuple, exact: tuple) -> float:
    """Largest relative change of the table's effect (travel, rotation, spring force) at dt/2."""
    coarse = _differences(table[0], exact[0])
    fine = _differences(table[1], exact[1], every=2)
    effect = np.abs(coarse).max(axis=0)
    change = np.abs(coarse - fine).max(axis=0)
    return float(np.max(change / np.where(effect > 0.0, effect, np.inf)))


def dynamics_case(parameters_yaml, geometry: str, road: str, duration: float, dt: float,
                  tables, arm_mass_ratios=(), exudyn_dt=None):  # fmt: skip
    """Run one (geometry, road) case; returns ``(series, summary)`` DataFrames.

    ``tables``: :class:`~quatspline.dynamics.TableKinematics` (:func:`build_tables`);
    ``arm_mass_ratios``: Exudyn's arm masses as fractions of the corner's mass
    (none: no Exudyn row); ``exudyn_dt`` its step (default ``dt``; must divide it).
    """
    p = load_parameters(parameters_yaml)
    exact = ExactKinematics(p.model())
    free = CornerDynamics(p, exact).free_length
    profile = ROADS[road]
    sources = [exact, *tables]
    for s in sources:  # one-off set-up (the exact travel -> angle table, caches) left untimed
        simulate(CornerDynamics(p, s, free), profile, 10 * dt, dt)
    runs = {s.name: tuple(simulate(CornerDynamics(p, s, free), profile, duration, h)
                          for h in (dt, 0.5 * dt)) for s in sources}  # fmt: skip
    ref = runs["exact"][0]
    rows, series = [], []
    for s in sources:
        run = runs[s.name][0]
        err = dict.fromkeys(ERROR_COLUMNS, 0.0) if s is exact else compare(run, ref)
        if s is exact:
            note = (f"RK4, dt {dt:g} s, {duration:g} s; travel {run.travel.min():.1f} to "
                    f"{run.travel.max():.1f} mm")  # fmt: skip
        else:
            change = _halving(runs[s.name], runs["exact"])
            if not change < HALVING_LIMIT:
                print(f"warning: {geometry} {road} {s.name}: the table's effect moves "
                      f"{change:.1%} when dt is halved (limit {HALVING_LIMIT:.0%})",
                      file=sys.stderr)  # fmt: skip
            n = s.pose.times.size
            note = f"{n} points; effect moves {change:.1g} (relative) at dt/2"
        # The faster of the two repetitions (the dt / 2 run per step, scaled to dt) against a
        # shared machine's noise.
        fine = runs[s.name][1].seconds_per_simulated_second / 2.0
        rows.append({"geometry": geometry, "road": road, "kinematics": s.name, **err,
                     "seconds_per_simulated_second": min(run.seconds_per_simulated_second, fine),
                     "note": note})  # fmt: skip
        series.append(_series(run, s.name))
    if arm_mass_ratios:
        rows_x, run_x = _exudyn(p, free, profile, duration, dt, exudyn_dt or dt,
                                arm_mass_ratios, ref)  # fmt: skip
        rows.append({"geometry": geometry, "road": road, **rows_x})
        series.append(_series(run_x, "exudyn"))
    summary = pd.DataFrame(rows).reindex(columns=SUMMARY_COLUMNS)
    return pd.concat(series, ignore_index=True).reindex(columns=SERIES_COLUMNS), summary


def _exudyn(p, free, profile, duration, dt, exudyn_dt, ratios, ref):
    """Exudyn's row (its smallest arm mass) and run; the note gives every mass and the limit."""
    from quatspline.engines.exudyn_dynamics import ExudynCornerDynamics, massless_limit

    every = int(round(dt / exudyn_dt))
    ratios = sorted(ratios, reverse=True)
    runs, errs = [], []
    for ratio in ratios:
        full = ExudynCornerDynamics(p, free, ratio * p.mass).simulate(profile, duration, exudyn_dt)
        runs.append(_on_grid(full, every, dt))
        errs.append(compare(runs[-1], ref))
    travel = [e["max_travel_err_mm"] for e in errs]
    parts = [
        f"arm mass {r:g} m: travel diff {d:.2g} mm" for r, d in zip(ratios, travel, strict=True)
    ]
    if len(ratios) > 1:
        limit = massless_limit([r * p.mass for r in ratios[-2:]], travel[-2:])
        parts.append(f"massless limit {limit:.1g} mm")
    parts.append(f"generalized-alpha, dt {exudyn_dt:g} s")
    row = {"kinematics": "exudyn", **errs[-1],
           "seconds_per_simulated_second": min(r.seconds_per_simulated_second for r in runs),
           "note": "; ".join(parts)}  # fmt: skip
    return row, runs[-1]


def speedup_table(summary: pd.DataFrame) -> pd.DataFrame:
    """The report's table: errors and the speed-up over exact (a timing) per row."""
    df = summary.copy()
    exact = df[df.kinematics == "exact"].set_index(["geometry", "road"])
    base = exact.seconds_per_simulated_second
    keys = pd.MultiIndex.from_frame(df[["geometry", "road"]])
    df["speed_up_over_exact"] = base.reindex(keys).to_numpy() / df.seconds_per_simulated_second
    return df[["geometry", "road", "kinematics", *ERROR_COLUMNS, "seconds_per_simulated_second",
               "speed_up_over_exact"]]  # fmt: skip


def trajectory_errors(series: pd.DataFrame) -> pd.DataFrame:
    """Per kinematics but exact, the absolute travel, angle and spring-force error at each time."""
    ref = series[series.kinematics == "exact"]
    out = []
    for name, run in series.groupby("kinematics", sort=False):
        if name == "exact":
            continue
        q = ["qx", "qy", "qz", "qw"]
        out.append(pd.DataFrame({
            "kinematics": name, "time_s": run.time_s.to_numpy(),
            "travel_err_mm": np.abs(run.travel_mm.to_numpy() - ref.travel_mm.to_numpy()),
            "angle_err_rad": rotation_angle(run[q].to_numpy(), ref[q].to_numpy()),
            "spring_force_err_N": np.abs(run.spring_force_N.to_numpy()
                                         - ref.spring_force_N.to_numpy()),
        }))  # fmt: skip
    return pd.concat(out, ignore_index=True)
