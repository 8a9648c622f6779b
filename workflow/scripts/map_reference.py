"""Exact steered truth of one geometry on the maps' grid, and its Exudyn cross-check
(rule map_reference)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import map_reference

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    maps = sm.params.maps
    map_reference(
        sm.input.geometry,
        maps["travel_range"],
        maps["rack_range"],
        maps["truth_grid"],
        dict(sm.params.truth_check_tol),
        sm.output.truth,
        sm.output.truth_check,
    )
