"""The rerun recordings of every n of one geometry (rule recording)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import recordings

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    geometry = sm.wildcards.geometry
    cases = [
        {
            "curve_csv": curve,
            "errors_csv": errors,
            "out_rrd": out,
            "title": f"quatspline {geometry} n={n}",
            "datapoints_csv": points,
        }
        for n, curve, errors, points, out in zip(
            sm.params.n_points, sm.input.curves, sm.input.errors, sm.input.datapoints, sm.output,
            strict=True,
        )
    ]
    recordings(sm.input.geometry, cases, paper_method=sm.params.paper_method)
