"""Claims verdicts and results/report.md (rule report)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import report

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    cases = [(g, int(n)) for g, n in sm.params.cases]
    extra = {
        "Convergence order (default geometry)": (
            "Least-squares slope of -log(error) vs log(n) over the listed n; columns: theta_e "
            "(max, interior), absolute error (whole range, interior, middle half = core). "
            "Data: results/convergence.csv.",
            sm.input.orders,
        ),
        "Solver study: fixed-point (eq. 14) vs Newton": (
            "Iterations and measured contraction factor per sweep, boundary paper.",
            sm.input.solver_study,
        ),
        "Robustness of the solvers": (
            "Synthetic smooth paths (wandering axis) with growing angle between successive data "
            "points and growing knot-spacing ratio; per case results/robustness.csv. "
            "`fixed-point` is the paper's eq. (14) with shortest-arc links, `newton` the "
            "library's default (free links, which may exceed pi), `RotationSpline` scipy's "
            "spline on the same data; a fit counts when the curve evaluated at the data is "
            "within 1e-12 rad.",
            sm.input.robustness,
        ),
    }
    if sm.input.tables:
        extra["Your own tables: estimated and measured error"] = (
            "Users' look-up tables (config key `tables`), Newton fits per end condition: the max "
            "error estimated from the table alone (`quatspline check`: refits on every second "
            "and fourth point, extrapolated with the observed order), the measured one against "
            "the table's dense truth where it has one (n/a without), estimate / measured, and "
            "the wheel-centre error (mm). Per table: results/tables/{name}/, figures in "
            "results/figures/tables/{name}/.",
            sm.input.tables[0],
        )
    report(
        sm.params.config,
        sm.input.summary,
        sm.input.claims,
        dict(zip(cases, sm.input.errors, strict=True)),
        dict(zip(cases, sm.input.datapoints, strict=True)),
        sm.input.environment,
        sm.output.report,
        sm.output.claims,
        extra,
        sm.params.overrides,
        truth_check_csv=sm.input.truth_check,
        design_csvs=list(sm.input.design),
        maps_csv=sm.input.maps[0] if sm.input.maps else None,
        dynamics_csv=sm.input.dynamics[0] if sm.input.dynamics else None,
    )
