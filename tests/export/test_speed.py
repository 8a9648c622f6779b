"""The speed harness (tests/export/export_speed.py) runs; no timing is asserted."""

import math

from export_build import needs_cc, smooth_path
from export_speed import c_ns_per_query

from quatspline import QuaternionBSpline
from quatspline.pose import PoseSurface


@needs_cc
def test_the_c_harness_times_curves_and_maps(map_file):
    for spline in (QuaternionBSpline(*smooth_path(33)), PoseSurface.load(map_file).orientation):
        rotation_ns, rate_ns = c_ns_per_query(spline, calls=10_000)
        assert math.isfinite(rotation_ns) and rotation_ns > 0.0
        assert math.isfinite(rate_ns) and rate_ns > 0.0
