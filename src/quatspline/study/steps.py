"""The pipeline's steps as plain functions of paths and values.

Each ``workflow/scripts/*.py`` is a thin wrapper that calls one of these with
``snakemake.input``/``output``/``params``; they can be run and tested without
Snakemake. All tables are written with :func:`quatspline.study.csv_output.write_csv`
(17 significant digits, so a CSV round-trips doubles exactly). One function per
rule, each importing what it needs when called (a job loads only its own
modules). Its length: this is the one door of the workflow scripts.
"""

from __future__ import annotations

import json
import platform
from pathlib import Path

import numpy as np
import pandas as pd

from quatspline.study.csv_output import write_csv

__all__ = [
    "benchmark_tables",
    "collect_summary",
    "collect_truth_check",
    "convergence_study",
    "corner_figure",
    "design",
    "design_figures",
    "design_recording",
    "dynamics",
    "dynamics_summary",
    "environment",
    "fit_case",
    "geometry_comparison",
    "geometry_figures",
    "map_design",
    "map_design_figure",
    "map_figures",
    "map_fit",
    "map_reference",
    "maps_summary",
    "readme",
    "record_config",
    "recording",
    "reference",
    "report",
    "report_landing",
    "report_tables",
    "robustness_study",
    "rule_costs",
    "solver_study",
    "truth_check",
    "user_table",
    "user_table_error_figures",
    "user_table_figures",
    "user_tables_check",
]


def reference(
    geometry_yaml,
    travel_range,
    n_samples,
    n_points,
    rtol,
    truth_csv,
    datapoint_csvs,
    truth_check_csv=None,
    truth_check_tol=None,
):
    """Exact truth table and the look-up tables of one geometry, and the engine cross-check.

    ``datapoint_csvs`` maps ``(sampling, n)`` (sampling ``constant-angle`` or
    ``uniform``) to an output path. With ``truth_check_csv`` the truth is
    cross-checked against the Exudyn model (:mod:`quatspline.engines.truth_check`,
    tolerances ``truth_check_tol = {"angle_tol_rad", "wheel_center_tol_mm"}``)
    and a disagreement raises :class:`~quatspline.engines.truth_check.TruthCheckError`.
    """
    from quatspline.suspension import (
        constant_angle_travel,
        datapoints_table,
        load_model,
        truth_table,
        uniform_travel,
    )

    model = load_model(geometry_yaml)
    truth = truth_table(model, travel_range, n_samples)
    write_csv(truth, truth_csv)
    if truth_check_csv is not None:
        truth_check(model.geometry, truth, truth_check_tol or {}, truth_check_csv)
    for (sampling, n), path in datapoint_csvs.items():
        if sampling == "constant-angle":
            travel = constant_angle_travel(model, n, travel_range, rtol=rtol)
        else:
            travel = uniform_travel(n, travel_range)
        write_csv(datapoints_table(model, travel), path)


def truth_check(geometry, truth, tol, out_csv):
    """Exudyn cross-check of one geometry's truth table; see :func:`reference`."""
    import sys

    from quatspline.engines.truth_check import TruthCheckError, check_truth, raise_on_failure

    row, seconds = check_truth(
        geometry,
        truth,
        float(tol.get("angle_tol_rad", 1e-12)),
        float(tol.get("wheel_center_tol_mm", 1e-9)),
    )
    r = row.iloc[0]
    print(
        f"truth check {geometry.name}: {r.status}, {r.travels_checked} travels, max angle "
        f"{r.max_angle_diff_rad:.3g} rad, max wheel centre {r.max_wheel_center_diff_mm:.3g} mm, "
        f"{seconds:.3f} s",
        file=sys.stderr,
    )
    try:
        raise_on_failure(row)
    except TruthCheckError as exc:  # the job log gets the message, then the job fails
        print(f"TruthCheckError: {exc}", file=sys.stderr)
        raise
    write_csv(row, out_csv)


def collect_truth_check(check_csvs, out_csv):
    """``results/truth_check.csv``: the per-geometry truth-check rows, in the given order."""
    from quatspline.engines.truth_check import TRUTH_CHECK_COLUMNS, raise_on_failure

    df = pd.concat([pd.read_csv(p) for p in check_csvs], ignore_index=True)
    df = df.reindex(columns=list(TRUTH_CHECK_COLUMNS))
    raise_on_failure(df)
    write_csv(df, out_csv)


def fit_case(
    geometry, n, truth_csv, datapoint_csvs, grid, tol, max_iter, interior, paper_method, outputs
):
    """Fit every variant for one (geometry, n) and write its tables.

    ``datapoint_csvs`` maps sampling -> path; ``grid`` is a dict with keys
    ``variants, boundaries, solvers, peers``; ``outputs`` maps ``summary,
    errors, controls, diagnostics`` and ``curve`` (the paper method's
    orientation at the truth samples, scalar-last) to paths.
    """
    from quatspline.study.studies.case import run_case
    from quatspline.study.studies.variants import variant_grid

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


def fit_cases(
    geometry, ns, truth_csv, datapoint_csvs, grid, tol, max_iter, interior, paper_method, outputs
):
    """:func:`fit_case` for every ``n`` of one geometry (one job: one interpreter start).

    ``datapoint_csvs`` maps (sampling, n) -> path; ``outputs`` maps each table
    name to a list of paths in the order of ``ns``.
    """
    for k, n in enumerate(ns):
        fit_case(
            geometry,
            n,
            truth_csv,
            {s: p for (s, m), p in datapoint_csvs.items() if m == n},
            grid,
            tol,
            max_iter,
            interior,
            paper_method,
            {name: paths[k] for name, paths in outputs.items()},
        )


def collect_summary(case_summaries, out_csv):
    """Concatenate the per-case summaries in a fixed order into ``results/summary.csv``."""
    from quatspline.study.studies.case import SUMMARY_COLUMNS

    df = pd.concat([pd.read_csv(p) for p in case_summaries], ignore_index=True)
    df = df.reindex(columns=SUMMARY_COLUMNS)
    write_csv(df, out_csv)


def environment(out_json):
    """Versions of the interpreter and the study's libraries (and matplotlib's FreeType)."""
    import importlib.metadata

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
    # The installed distributions' versions, read without importing them (exudyn, numba
    # and rerun would take seconds to import).
    for name in ("snakemake", "rerun-sdk", "numpy-quaternion", "exudyn", "numba", "quatspline"):
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = None
    from quatspline.fit import compiled
    from quatspline.suspension import EXTENDED

    versions["suspension_extended_precision"] = bool(EXTENDED)
    versions["compiled_solves"] = compiled.enabled()  # numba (quatspline.fit.compiled)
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
    from quatspline.study.figures import case_figures

    out = Path(out_dir)
    dps = {k: pd.read_csv(p) for k, p in datapoint_csvs.items()}
    errors = {n: pd.read_csv(p) for n, p in error_csvs.items()}
    diags = {n: pd.read_csv(p) for n, p in diagnostic_csvs.items()}
    summ = pd.concat([pd.read_csv(p) for p in summary_csvs.values()], ignore_index=True)
    sampling = "uniform" if paper_method["variant"] == "uniform-travel" else "constant-angle"
    travel = {n: dps[(sampling, n)]["travel_mm"].to_numpy() for n in errors}
    pm = {k: paper_method[k] for k in ("variant", "boundary", "solver")}
    case_figures.fig2_spacing(dps, out / "fig2_spacing", geometry)
    case_figures.fig3_error(errors, travel, out / "fig3_error", geometry, pm)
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
    case_figures.fig3_error(
        errors,
        travel,
        out / "fig4_error_zoom",
        geometry,
        pm,
        zoom=float(sel.interior_max_err.max()),
    )
    case_figures.boundary_conditions(errors, out / "boundary_conditions", geometry)
    case_figures.knots(errors, out / "knots", geometry)
    case_figures.solver_convergence(diags, out / "solver_convergence", geometry)
    if peer_names and peer_n in errors:
        case_figures.peers(errors[peer_n], out / "peers", geometry, peer_n, pm, peer_names)


def geometry_comparison(error_csvs, summary_csv, stem, n, paper_method, labels=None, first=None):
    """``results/figures/geometries``: ``error_csvs`` maps geometry -> errors at ``n``.

    ``labels`` maps geometry -> display name; ``first`` is drawn on top.
    """
    from quatspline.study.figures import case_figures

    pm = {k: paper_method[k] for k in ("variant", "boundary", "solver")}
    errors = {g: pd.read_csv(p) for g, p in error_csvs.items()}
    case_figures.geometries(errors, pd.read_csv(summary_csv), stem, n, pm, labels, first)


def recording(
    geometry_yaml, curve_csv, errors_csv, out_rrd, title, datapoints_csv=None, paper_method=None,
    model=None, pose=None, curve=None,
):  # fmt: skip
    """The rerun recording of one (geometry, n) case (:mod:`quatspline.study.recordings.fit_case`).

    ``curve_csv`` holds the paper method's orientation at the truth samples
    (``travel_mm, qx, qy, qz, qw``), written by :func:`fit_case`;
    ``datapoints_csv`` the paper method's look-up points (marked on the plot),
    ``paper_method`` its ``variant, boundary, solver`` (named in the text panel).
    ``model``, its ``pose`` at the truth samples and the read ``curve``, when the
    caller has them (:func:`recordings`).
    """
    from quatspline.study.recordings.fit_case import write_recording
    from quatspline.suspension import load_model

    curve = pd.read_csv(curve_csv) if curve is None else curve
    errors = pd.read_csv(errors_csv)
    nu = errors[(errors.variant == "nonuniform") & (errors.solver == "newton")]
    model = load_model(geometry_yaml) if model is None else model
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
        pose=pose,
    )


def recordings(geometry_yaml, cases, paper_method=None):
    """The recordings of every n of one geometry: the exact linkage computed once.

    ``cases``: one dict per recording with the keys ``curve_csv, errors_csv,
    out_rrd, title, datapoints_csv`` of :func:`recording`. Every case samples
    the same truth travels, so the exact poses are shared.
    """
    from quatspline.suspension import load_model

    model = load_model(geometry_yaml)
    pose = travel = None
    for case in cases:
        curve = pd.read_csv(case["curve_csv"])
        t = curve.travel_mm.to_numpy()
        if travel is None or not np.array_equal(t, travel):
            travel, pose = t, model.pose(t)
        recording(geometry_yaml, **case, paper_method=paper_method, model=model, pose=pose,
                  curve=curve)  # fmt: skip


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
    overrides=None,
    truth_check_csv=None,
    design_csvs=(),
    maps_csv=None,
    dynamics_csv=None,
):
    """Claims verdicts (``out_claims_csv``) and ``results/report.md``.

    ``error_csvs`` and ``datapoint_csvs`` map ``(geometry, n)`` to the case's
    errors and the paper method's data points; ``extra_tables`` maps a section
    title to ``(intro, csv path)`` for tables of the further studies;
    ``truth_check_csv`` (``results/truth_check.csv``) adds the "truth vs
    engine" section.
    ``design_csvs`` are the design study's ``results/design/{geometry}.csv``;
    ``maps_csv`` (``results/maps/summary.csv``) adds the steered corners' section,
    ``dynamics_csv`` (``results/dynamics/summary.csv``) "What the table buys".
    """
    import yaml

    from quatspline.study.report.claims import Evidence, evaluate_claims
    from quatspline.study.report.markdown import write_report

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
    from quatspline.study.report.markdown import convergence_statement, robustness_pivot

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
    if truth_check_csv is not None:
        from quatspline.study.report.markdown import truth_check_section

        extra["Truth vs engine (Exudyn)"] = truth_check_section(pd.read_csv(truth_check_csv))
    if design_csvs:
        from quatspline.study.report.markdown import design_section

        results = pd.concat([pd.read_csv(p) for p in design_csvs], ignore_index=True)
        extra["Look-up table design for a tolerance"] = design_section(
            results, float(config["design"]["figure_tol"])
        )
    if maps_csv is not None:
        from quatspline.study.report.maps import maps_section

        maps = pd.read_csv(maps_csv)
        geometry = (config["paper_geometry"] if config["paper_geometry"] in set(maps.geometry)
                    else maps.geometry.iloc[0])  # fmt: skip
        extra["Steered corners (2-D maps)"] = maps_section(maps, geometry)
    if dynamics_csv is not None:
        from quatspline.study.report.dynamics import DYNAMICS_TITLE, dynamics_section

        extra[DYNAMICS_TITLE] = dynamics_section(pd.read_csv(dynamics_csv))
    with open(environment_json, encoding="utf-8") as fh:
        env = json.load(fh)
    write_report(out_md, verdicts, summary, config, env, extra, overrides)


def record_config(config, overrides, out_yaml):
    """``results/config.yaml``: the config the results come from, and its overrides.

    The regression tests read it to tell results of another config from a
    regression.
    """
    import yaml

    Path(out_yaml).parent.mkdir(parents=True, exist_ok=True)
    text = yaml.safe_dump(
        {"config": dict(config), "overrides": dict(overrides)}, sort_keys=True, allow_unicode=True
    )
    Path(out_yaml).write_text(text, encoding="utf-8")


def convergence_study(
    geometry_yaml, ns, travel_range, n_samples, interior, out_table, out_orders, figure_stem
):
    """Convergence-order study on one geometry: table, fitted orders and figure."""
    from quatspline.study.studies.convergence import (
        convergence_orders,
        convergence_table,
        figure_convergence,
    )
    from quatspline.suspension import load_model

    model = load_model(geometry_yaml)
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
    """Where each solver converges (:mod:`quatspline.study.studies.robustness`)."""
    from quatspline.study.studies.robustness import figure_robustness, robustness_table

    table = robustness_table(tuple(steps_deg), tuple(spacing_ratios), int(n), tuple(seeds))
    write_csv(table, out_table)
    figure_robustness(table, figure_stem)


def solver_study(summary_csv, diagnostic_csvs, out_csv):
    """Fixed-point vs Newton on every case of the grid with the paper's end conditions.

    ``diagnostic_csvs`` maps ``(geometry, n)`` to the case's residual histories.
    """
    from quatspline.study.studies.solver_study import contraction_factor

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
    from quatspline.study.studies.benchmarks import benchmarks_table, figure_benchmarks

    table = benchmarks_table(json_path)
    write_csv(table, out_csv)
    figure_benchmarks(table, figure_stem)


def corner_figure(geometry_yaml, out_png, label):
    """``figures/{geometry}/corner``: the hardpoints of a geometry file, labelled."""
    from quatspline.study.figures.corner import corner_figure as draw

    draw(geometry_yaml, Path(out_png).with_suffix(""), label)


def design(geometry_yaml, geometry, travel_range, design, outputs, log=None):
    """``results/design/{geometry}{,_tables,_errors}.csv``: the design study of one geometry.

    ``design`` is the config's ``design`` block; ``outputs`` maps ``results``,
    ``tables``, ``errors`` to paths; ``log`` a text stream for progress.
    """
    from quatspline.study.studies.design import design_study

    results, tables, errors = design_study(
        geometry_yaml,
        geometry,
        travel_range,
        design["tolerances"],
        design["strategies"],
        design["boundaries"],
        design["figure_tol"],
        design["max_n"],
        design["error_samples"],
        skip=design["skip"],
        log=log,
    )
    write_csv(results, outputs["results"])
    write_csv(tables, outputs["tables"])
    write_csv(errors, outputs["errors"])


def design_figures(result_csvs, error_csvs, table_csvs, labels, points_png, errors_png, tol):
    """``figures/design_points_vs_tolerance`` and ``figures/design_errors`` of all geometries."""
    from quatspline.study.figures.design import figure_errors, figure_points_vs_tolerance

    def stack(paths):
        return pd.concat([pd.read_csv(p) for p in paths], ignore_index=True)

    results, errors, tables = stack(result_csvs), stack(error_csvs), stack(table_csvs)
    figure_points_vs_tolerance(results, Path(points_png).with_suffix(""), labels)
    figure_errors(errors, tables, results, Path(errors_png).with_suffix(""), float(tol), labels)


def design_recording(tables_csv, errors_csv, out_rrd, title):
    """``rerun/design/{geometry}.rrd``: the chosen points and their errors."""
    from quatspline.study.recordings.design import write_design_recording

    write_design_recording(out_rrd, pd.read_csv(tables_csv), pd.read_csv(errors_csv), title)


def readme(
    claims_csv, figure, corner, out_claims, out_figure, out_corner, copies=None,
    readme_md="README.md",
):  # fmt: skip
    """``docs/readme/`` copies and the claims table in ``readme_md`` from results.

    ``copies`` maps further figures of results/ to their copies (``docs/figures/``).
    """
    import shutil

    for made, copy in (copies or {}).items():
        shutil.copyfile(made, copy)
    from quatspline.study.report.markdown import claims_markdown, readme_block

    table = claims_markdown(pd.read_csv(claims_csv))
    Path(out_claims).write_text(table + "\n", encoding="utf-8")
    shutil.copyfile(figure, out_figure)
    shutil.copyfile(corner, out_corner)
    path = Path(readme_md)
    path.write_text(readme_block(path.read_text(encoding="utf-8"), table), encoding="utf-8")


def report_landing(claims_csv, figures, captions, config, overrides, out_rst, costs_csv=None):
    """``report/landing.rst``: the claims, the headline figures with their captions (files).

    ``costs_csv``: ``benchmarks/rules.csv``, summed per rule in the provenance section.
    """
    from quatspline.study.report.html import landing_rst
    from quatspline.study.report.markdown import provenance
    from quatspline.study.studies.rule_costs import rule_costs_summary

    texts = [" ".join(Path(c).read_text().split()) for c in captions]
    costs = None if costs_csv is None else rule_costs_summary(pd.read_csv(costs_csv))
    landing_rst(
        claims_csv,
        list(zip(figures, texts, strict=True)),
        provenance(config, overrides),
        out_rst,
        costs=costs,
    )


def report_tables(table_csvs, out_pages, titles, intros):
    """``report/tables/*.html``: each CSV as a report page."""
    from quatspline.study.report.html import table_page

    for args in zip(table_csvs, out_pages, titles, intros, strict=True):
        table_page(*args)


def user_table(entry, grid, tol, max_iter, interior, outputs):
    """``results/tables/{name}/``: one user table through the study's variants."""
    from quatspline.study.studies.user_tables import user_table as run

    run(entry, grid, tol, max_iter, interior, outputs)


def user_table_figures(entry, boundaries, diagnostics_csv, out_dir):
    """The ``check`` and ``solver_convergence`` figures of one user table."""
    from quatspline.study.figures.tables import user_table_figures as draw

    draw(entry, boundaries, diagnostics_csv, out_dir)


def user_table_error_figures(entry, errors_csv, out_dir, paper_method, peers):
    """The error figures of a user table with a truth."""
    from quatspline.study.figures.tables import user_table_error_figures as draw

    draw(entry, errors_csv, out_dir, paper_method, peers)


def user_tables_check(check_csvs, out_csv):
    """``results/tables.csv``: the estimated and measured errors of every user table."""
    from quatspline.study.studies.user_tables import collect_checks

    collect_checks(check_csvs, out_csv)


def rule_costs(bench_dir, out_csv, exclude=(), jobs=None):
    """``benchmarks/rules.csv``: every job's wall and CPU time and memory.

    The report's own jobs (``exclude``) run after it and cannot be in it;
    ``jobs`` (``rule/stem``) are the current ones, other benchmark files stale.
    """
    from quatspline.study.studies.rule_costs import rule_costs_table

    write_csv(rule_costs_table(bench_dir, exclude, jobs), out_csv)


def map_reference(geometry_yaml, travel_range, rack_range, truth_grid, tol, truth_csv, check_csv):
    """``results/maps/{geometry}/truth.csv`` and its Exudyn cross-check ``truth_check.csv``.

    A disagreement beyond ``tol`` (``angle_tol_rad``, ``wheel_center_tol_mm``)
    raises :class:`~quatspline.engines.truth_check.TruthCheckError` (the job
    log has its message).
    """
    import sys

    from quatspline.study.studies.map_truth import map_truth, map_truth_check
    from quatspline.suspension import load_model

    model = load_model(geometry_yaml)
    truth = map_truth(model, travel_range, rack_range, truth_grid)
    write_csv(truth, truth_csv)
    row = map_truth_check(model.geometry, truth, tol or {})
    r = row.iloc[0]
    print(f"map truth check {model.geometry.name}: {r.status}, {r.travels_checked} nodes, max "
          f"angle {r.max_angle_diff_rad:.3g} rad, max wheel centre "
          f"{r.max_wheel_center_diff_mm:.3g} mm", file=sys.stderr)  # fmt: skip
    write_csv(row, check_csv)


def map_fit(geometry_yaml, geometry, truth_csv, grid, maps, outputs):
    """One (geometry, grid) of the maps study: ``summary, errors, nodes, diagnostics, toe``.

    ``maps`` is the config's ``maps`` block; ``outputs`` maps the four names to paths.
    """
    from quatspline.study.studies.maps import map_fits
    from quatspline.suspension import load_model

    tables = map_fits(
        load_model(geometry_yaml), geometry, pd.read_csv(truth_csv), grid, maps["placements"],
        maps["boundaries"], maps["peers"], maps["travel_range"], maps["rack_range"],
    )  # fmt: skip
    names = ("summary", "errors", "nodes", "diagnostics", "toe")
    for name, table in zip(names, tables, strict=True):
        write_csv(table, outputs[name])


def maps_summary(summaries, out_csv, convergence_stem):
    """``results/maps/summary.csv`` and the figure ``map_convergence``.

    The per-(geometry, grid) summaries are concatenated in a fixed order.
    """
    from quatspline.study.figures.maps import figure_map_convergence
    from quatspline.study.studies.maps import SUMMARY_COLUMNS

    df = pd.concat([pd.read_csv(p) for p in summaries], ignore_index=True)
    write_csv(df.reindex(columns=SUMMARY_COLUMNS), out_csv)
    figure_map_convergence(df, convergence_stem)


def map_figures(geometry_yaml, errors_csv, nodes_csv, toe_csv, label, grid, error_stem,
                bump_stem, recording=None, maps=None):  # fmt: skip
    """Figures ``map_error_{geometry}``, ``bump_steer_{geometry}`` of one grid; its recording.

    With ``recording`` (a path) and ``maps`` (the config's block), the rerun
    recording of the corner along a path over the rectangle: the exact frame,
    the not-a-knot surface of the grid's nodes and bilinear slerp.
    """
    from quatspline.study.figures.maps import figure_bump_steer, figure_map_error

    figure_map_error(errors_csv, nodes_csv, error_stem,
                     f"{label}, grid {grid}: angle error of the interpolants")
    figure_bump_steer(toe_csv, bump_stem, f"{label}, grid {grid}: bump steer")  # fmt: skip
    if recording is None:
        return
    from scipy.spatial.transform import Rotation

    from quatspline.study.recordings.maps import map_path, write_map_recording
    from quatspline.study.studies.map_peers import MAP_PEERS
    from quatspline.surface import QuaternionSurface
    from quatspline.suspension import load_model

    nodes = pd.read_csv(nodes_csv)
    t, r = np.unique(nodes.travel_mm.to_numpy()), np.unique(nodes.rack_mm.to_numpy())
    rot = Rotation.from_quat(nodes[["qx", "qy", "qz", "qw"]].to_numpy())
    pt, pr = map_path(maps["travel_range"], maps["rack_range"])
    methods = {"surface not-a-knot": QuaternionSurface(t, r, rot)(pt, pr),
               "bilinear-slerp": MAP_PEERS["bilinear-slerp"](t, r, rot)(pt, pr)}  # fmt: skip
    model = load_model(geometry_yaml)
    write_map_recording(recording, model, pt, pr, methods, f"quatspline maps {model.geometry.name}",
                        geometry=model.geometry.name, grid=grid)  # fmt: skip


def map_design(geometry_yaml, geometry, maps, out_csv):
    """``results/maps/{geometry}/design.csv``: map design per tolerance of the ``maps`` block."""
    from quatspline.study.studies.map_design import map_design_study
    from quatspline.suspension import load_model

    table = map_design_study(load_model(geometry_yaml), geometry, maps["travel_range"],
                             maps["rack_range"], maps["tolerances"])  # fmt: skip
    write_csv(table, out_csv)


def map_design_figure(design_csvs, stem):
    """The figure ``map_design`` over every geometry's design table."""
    from quatspline.study.figures.maps import figure_map_design

    figure_map_design(pd.concat([pd.read_csv(p) for p in design_csvs], ignore_index=True), stem)


def dynamics(parameters_yaml, geometry, road, dynamics_cfg, travel_range, rtol, series_csv,
             summary_csv, design_tables_csv=None):  # fmt: skip
    """One (geometry, road) of the dynamics study: its time series and summary rows.

    ``dynamics_cfg`` is the config's ``dynamics`` block; ``travel_range`` and
    ``rtol`` (``constant_angle_rtol``) place the constant-angle tables;
    ``design_tables_csv`` is ``results/design/{geometry}_tables.csv`` where a
    table takes a design's travels.
    """
    from quatspline.dynamics import load_parameters
    from quatspline.study.studies.dynamics import build_tables, dynamics_case

    model = load_parameters(parameters_yaml).model()
    tables = build_tables(model, dynamics_cfg["tables"], travel_range, rtol, design_tables_csv)
    series, summary = dynamics_case(
        parameters_yaml, geometry, road, dynamics_cfg["durations_s"][road],
        dynamics_cfg["dt_s"][road], tables, dynamics_cfg["exudyn_arm_mass_ratios"],
        dynamics_cfg["exudyn_dt_s"],
    )  # fmt: skip
    write_csv(series, series_csv)
    write_csv(summary, summary_csv)


def dynamics_summary(case_summaries, series_csvs, cases, out_csv, speedup_csv, figure_dir):
    """``results/dynamics/summary.csv``, the report's speed-up table and the figures.

    ``cases`` lists ``(geometry, road)`` of ``series_csvs`` (same order):
    figures ``response_{geometry}_{road}``, ``error_{geometry}_{road}`` and
    ``cost`` in ``figure_dir``.
    """
    from quatspline.study.figures.dynamics import figure_cost, figure_errors, figure_response
    from quatspline.study.studies.dynamics import SUMMARY_COLUMNS, speedup_table

    df = pd.concat([pd.read_csv(p) for p in case_summaries], ignore_index=True)
    df = df.reindex(columns=SUMMARY_COLUMNS)
    write_csv(df, out_csv)
    write_csv(speedup_table(df), speedup_csv)
    figure_dir = Path(figure_dir)
    for (geometry, road), path in zip(cases, series_csvs, strict=True):
        series = pd.read_csv(path)
        title = f"{geometry}, road {road}"
        figure_response(series, figure_dir / f"response_{geometry}_{road}", title)
        figure_errors(series, figure_dir / f"error_{geometry}_{road}", title)
    figure_cost(df, figure_dir / "cost")
