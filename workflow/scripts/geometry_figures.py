"""The figure set of one geometry and its labelled hardpoints (rule geometry_figures)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import corner_figure, geometry_figures

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    ns = [int(n) for n in sm.params.n_points]
    keys = [(s, n) for s in sm.params.samplings for n in ns]
    geometry_figures(
        sm.params.label,  # figure titles
        dict(zip(keys, sm.input.datapoints, strict=True)),
        dict(zip(ns, sm.input.errors, strict=True)),
        dict(zip(ns, sm.input.diagnostics, strict=True)),
        dict(zip(ns, sm.input.summaries, strict=True)),
        sm.params.out_dir,
        sm.params.paper_method,
        sm.params.peers,
        int(sm.params.peer_n),
    )
    corner_figure(sm.input.geometry, sm.output.corner, sm.params.label)
