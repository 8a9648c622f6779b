"""The pipeline's steps as plain functions of paths and values.

Each ``workflow/scripts/*.py`` is a thin wrapper that calls one of these with
``snakemake.input``/``output``/``params``; they can be run and tested without
Snakemake. All tables are written with :func:`quatspline.study.plotting.write_csv`
(17 significant digits, so a CSV round-trips doubles exactly).
"""

from __future__ import annotations

import json
import platform
from pathlib import Path

import pandas as pd

from quatspline.study.case import SUMMARY_COLUMNS, run_case
from quatspline.study.plotting import write_csv
from quatspline.study.variants import variant_grid

__all__ = ["reference", "fit_case", "collect_summary", "environment"]


def reference(geometry_yaml, travel_range, n_samples, n_points, rtol, truth_csv, datapoint_csvs):
    """Exact truth table and the look-up tables of one geometry.

    ``datapoint_csvs`` maps ``(sampling, n)`` (sampling ``constant-angle`` or
    ``uniform``) to an output path.
    """
    from quatspline.suspension import (
        DoubleWishbone,
        constant_angle_travel,
        datapoints_table,
        load_geometry,
        truth_table,
        uniform_travel,
    )

    model = DoubleWishbone(load_geometry(geometry_yaml))
    write_csv(truth_table(model, travel_range, n_samples), truth_csv)
    for (sampling, n), path in datapoint_csvs.items():
        if sampling == "constant-angle":
            travel = constant_angle_travel(model, n, travel_range, rtol=rtol)
        else:
            travel = uniform_travel(n, travel_range)
        write_csv(datapoints_table(model, travel), path)


def fit_case(
    geometry, n, truth_csv, datapoint_csvs, grid, tol, max_iter, interior, paper_method, outputs
):
    """Fit every variant for one (geometry, n) and write its tables.

    ``datapoint_csvs`` maps sampling -> path; ``grid`` is a dict with keys
    ``variants, boundaries, solvers, peers``; ``outputs`` maps ``summary,
    errors, controls, diagnostics`` and ``curve`` (the paper method's
    orientation at the truth samples, scalar-last) to paths.
    """
    truth = pd.read_csv(truth_csv)
    datapoints = {s: pd.read_csv(p) for s, p in datapoint_csvs.items()}
    specs = variant_grid(grid["variants"], grid["boundaries"], grid["solvers"], grid["peers"])
    pm = (paper_method["variant"], paper_method["boundary"], paper_method["solver"])
    tables = run_case(
        geometry,
        int(n),
        truth,
        datapoints,
        specs,
        tol,
        max_iter,
        (interior["first"], interior["last_from_end"]),
        curve_of=pm,
    )
    for name in ("summary", "errors", "controls", "diagnostics", "curve"):
        write_csv(getattr(tables, name), outputs[name])


def collect_summary(case_summaries, out_csv):
    """Concatenate the per-case summaries in a fixed order into ``results/summary.csv``."""
    df = pd.concat([pd.read_csv(p) for p in case_summaries], ignore_index=True)
    df = df.reindex(columns=SUMMARY_COLUMNS)
    write_csv(df, out_csv)


def environment(out_json):
    """Versions of the interpreter and the study's libraries (and matplotlib's FreeType)."""
    import matplotlib
    import matplotlib.ft2font
    import numpy
    import scipy

    versions = {
        "python": platform.python_version(),
        "implementation": platform.python_implementation(),
        "machine": platform.machine(),
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "pandas": pd.__version__,
        "matplotlib": matplotlib.__version__,
        "freetype": matplotlib.ft2font.__freetype_version__,
    }
    for mod, name in (
        ("snakemake", "snakemake"),
        ("rerun", "rerun-sdk"),
        ("quaternion", "numpy-quaternion"),
        ("quatspline", "quatspline"),
    ):
        try:
            versions[name] = __import__(mod).__version__
        except ImportError:
            versions[name] = None
    from quatspline.suspension import EXTENDED

    versions["suspension_extended_precision"] = bool(EXTENDED)
    Path(out_json).parent.mkdir(parents=True, exist_ok=True)
    Path(out_json).write_text(json.dumps(versions, indent=2, sort_keys=True) + "\n")


def geometry_figures(
    geometry,
    datapoint_csvs,
    error_csvs,
    diagnostic_csvs,
    summary_csvs,
    out_dir,
    paper_method,
    peer_names,
    peer_n,
):
    """The figure set of one geometry in ``out_dir``.

    ``datapoint_csvs`` maps ``(sampling, n)`` -> path; ``error_csvs``,
    ``diagnostic_csvs``, ``summary_csvs`` map n -> path.
    """
    from quatspline.study import figures

    out = Path(out_dir)
    dps = {k: pd.read_csv(p) for k, p in datapoint_csvs.items()}
    errors = {n: pd.read_csv(p) for n, p in error_csvs.items()}
    diags = {n: pd.read_csv(p) for n, p in diagnostic_csvs.items()}
    summ = pd.concat([pd.read_csv(p) for p in summary_csvs.values()], ignore_index=True)
    sampling = "uniform" if paper_method["variant"] == "uniform-travel" else "constant-angle"
    travel = {n: dps[(sampling, n)]["travel_mm"].to_numpy() for n in errors}
    pm = {k: paper_method[k] for k in ("variant", "boundary", "solver")}
    figures.fig2_spacing(dps, out / "fig2_spacing", geometry)
    figures.fig3_error(errors, travel, out / "fig3_error", geometry, pm)
    sel = summ[
        (summ.variant == pm["variant"])
        & (summ.boundary == pm["boundary"])
        & (summ.solver == pm["solver"])
    ]
    if sel.empty:
        raise ValueError(
            f"config key 'paper_method': {pm} is not in the grid (variants, boundaries, "
            "solvers); the figures need it. Add it, or run only results/fits/ targets."
        )
    figures.fig3_error(
        errors,
        travel,
        out / "fig4_error_zoom",
        geometry,
        pm,
        zoom=float(sel.interior_max_err.max()),
    )
    figures.boundary_conditions(errors, out / "boundary_conditions", geometry)
    figures.knots(errors, out / "knots", geometry)
    figures.solver_convergence(diags, out / "solver_convergence", geometry)
    if peer_names and peer_n in errors:
        figures.peers(errors[peer_n], out / "peers", geometry, peer_n, pm, peer_names)


def geometry_comparison(error_csvs, summary_csv, stem, n, paper_method):
    """``results/figures/geometries``: ``error_csvs`` maps geometry -> errors at ``n``."""
    from quatspline.study import figures

    pm = {k: paper_method[k] for k in ("variant", "boundary", "solver")}
    errors = {g: pd.read_csv(p) for g, p in error_csvs.items()}
    figures.geometries(errors, pd.read_csv(summary_csv), stem, n, pm)


def recording(
    geometry_yaml, curve_csv, errors_csv, out_rrd, title, datapoints_csv=None, paper_method=None
):
    """The rerun recording of one (geometry, n) case (see :mod:`quatspline.study.recording`).

    ``curve_csv`` holds the paper method's orientation at the truth samples
    (``travel_mm, qx, qy, qz, qw``), written by :func:`fit_case`;
    ``datapoints_csv`` the paper method's look-up points (marked on the plot),
    ``paper_method`` its ``variant, boundary, solver`` (named in the text panel).
    """
    from quatspline.study.recording import write_recording
    from quatspline.suspension import DoubleWishbone, load_geometry

    curve = pd.read_csv(curve_csv)
    errors = pd.read_csv(errors_csv)
    nu = errors[(errors.variant == "nonuniform") & (errors.solver == "newton")]
    model = DoubleWishbone(load_geometry(geometry_yaml))
    data_travel = None if datapoints_csv is None else pd.read_csv(datapoints_csv).travel_mm
    method = "the paper method"
    if paper_method is not None:
        method += ": {variant}, {boundary} ends, {solver}".format(**paper_method)
    write_recording(
        out_rrd,
        model,
        curve.travel_mm.to_numpy(),
        curve[["qx", "qy", "qz", "qw"]].to_numpy(),
        nu[["boundary", "travel_mm", "theta_e"]],
        title,
        geometry=model.geometry.name,
        n=None if data_travel is None else len(data_travel),
        data_travel=data_travel,
        method=method,
    )


def report(
    config,
    summary_csv,
    claims_yaml,
    error_csvs,
    datapoint_csvs,
    environment_json,
    out_md,
    out_claims_csv,
    extra_tables=None,
):
    """Claims verdicts (``out_claims_csv``) and ``results/report.md``.

    ``error_csvs`` and ``datapoint_csvs`` map ``(geometry, n)`` to the case's
    errors and the paper method's data points; ``extra_tables`` maps a section
    title to ``(intro, csv path)`` for tables of the further studies.
    """
    import yaml

    from quatspline.study.claims import Evidence, evaluate_claims
    from quatspline.study.report import write_report

    summary = pd.read_csv(summary_csv)
    with open(claims_yaml, encoding="utf-8") as fh:
        claims = yaml.safe_load(fh)["claims"]
    evidence = Evidence(
        summary=summary,
        errors={k: pd.read_csv(p) for k, p in error_csvs.items()},
        travel={k: pd.read_csv(p).travel_mm.to_numpy() for k, p in datapoint_csvs.items()},
        paper_method=config["paper_method"],
        paper_geometry=config["paper_geometry"],
        interior=(config["interior"]["first"], config["interior"]["last_from_end"]),
    )
    verdicts = evaluate_claims(claims, evidence)
    write_csv(verdicts, out_claims_csv)
    from quatspline.study.report import convergence_statement, robustness_pivot

    extra = {t: (intro, pd.read_csv(p)) for t, (intro, p) in (extra_tables or {}).items()}
    for title, (intro, table) in list(extra.items()):
        if "method" in table and "order_core_abs" in table:
            extra[title] = (intro + "\n\n" + convergence_statement(table), table)
        if "status" in table and "step_deg" in table:
            extra[title] = (
                intro + " Fraction of seeds that converged (1 = all):",
                robustness_pivot(table),
            )
    peers = summary[
        (summary.geometry == config["paper_geometry"])
        & (
            summary.variant.isin(config["peers"])
            | (
                (summary.variant == config["paper_method"]["variant"])
                & (summary.boundary == config["paper_method"]["boundary"])
                & (summary.solver == config["paper_method"]["solver"])
            )
        )
    ]
    if config["peers"]:
        extra = {
            "Peer methods (same data points, same truth)": (
                f"{config['paper_geometry']}, constant-angle data points; the first rows are the "
                "paper's method.",
                peers[
                    ["n", "variant", "max_err", "interior_max_err", "rms_err", "max_abs_err_rad"]
                ].sort_values(["n"], kind="stable"),
            ),
            **extra,
        }
    with open(environment_json, encoding="utf-8") as fh:
        env = json.load(fh)
    write_report(out_md, verdicts, summary, config, env, extra)


def convergence_study(
    geometry_yaml, ns, travel_range, n_samples, interior, out_table, out_orders, figure_stem
):
    """Convergence-order study on one geometry: table, fitted orders and figure."""
    from quatspline.study.convergence import (
        convergence_orders,
        convergence_table,
        figure_convergence,
    )
    from quatspline.suspension import DoubleWishbone, load_geometry

    model = DoubleWishbone(load_geometry(geometry_yaml))
    table = convergence_table(
        model,
        [int(n) for n in ns],
        travel_range,
        n_samples,
        interior=(interior["first"], interior["last_from_end"]),
    )
    write_csv(table, out_table)
    write_csv(convergence_orders(table), out_orders)
    figure_convergence(table, figure_stem)


def robustness_study(steps_deg, spacing_ratios, n, seeds, out_table, figure_stem):
    """Where each solver converges: table and figure (:mod:`quatspline.study.robustness`)."""
    from quatspline.study.robustness import figure_robustness, robustness_table

    table = robustness_table(tuple(steps_deg), tuple(spacing_ratios), int(n), tuple(seeds))
    write_csv(table, out_table)
    figure_robustness(table, figure_stem)


def solver_study(summary_csv, diagnostic_csvs, out_csv):
    """Fixed-point vs Newton on every case of the grid with the paper's end conditions.

    ``diagnostic_csvs`` maps ``(geometry, n)`` to the case's residual histories.
    """
    from quatspline.study.solver_study import contraction_factor

    summary = pd.read_csv(summary_csv)
    rows = []
    for (g, n), path in diagnostic_csvs.items():
        diag = pd.read_csv(path)
        for variant, d in diag[diag.boundary == "paper"].groupby("variant", sort=False):
            row = {"geometry": g, "n": n, "variant": variant}
            for solver, h in d.groupby("solver"):
                s = summary[
                    (summary.geometry == g)
                    & (summary.n == n)
                    & (summary.variant == variant)
                    & (summary.boundary == "paper")
                    & (summary.solver == solver)
                ].iloc[0]
                key = "fixed_point" if solver == "fixed-point" else solver
                row[f"{key}_iterations"] = int(s.iterations)
                row[f"{key}_residual_rad"] = float(s.residual_rad)
                row[f"{key}_converged"] = bool(s.converged)
                if solver == "fixed-point":
                    row["fixed_point_contraction"] = contraction_factor(h.residual_rad.to_numpy())
            rows.append(row)
    write_csv(pd.DataFrame(rows), out_csv)


def benchmark_tables(json_path, out_csv, figure_stem):
    """``results/benchmarks.csv`` and its figure from pytest-benchmark JSON."""
    from quatspline.study.benchmarks import benchmarks_table, figure_benchmarks

    table = benchmarks_table(json_path)
    write_csv(table, out_csv)
    figure_benchmarks(table, figure_stem)
