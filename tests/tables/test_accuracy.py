import numpy as np
import pytest

from quatspline.accuracy import _grid, coarse_indices, estimate_error, measure_error
from quatspline.metrics import angle_between
from quatspline.pose import PoseSpline
from quatspline.suspension import constant_angle_travel, uniform_travel
from quatspline.tables import Table, read_table

# The target: on the suite's tables the estimate is within a factor 3 of the true max.
FACTOR = 3.0


def _table(model, sampling, n):
    t = constant_angle_travel(model, n) if sampling == "constant-angle" else uniform_travel(n)
    p = model.pose(t)
    return Table("suite", t, p.rotation, p.wheel_center)


@pytest.mark.parametrize("boundary", ["paper", "not-a-knot"])
@pytest.mark.parametrize("sampling", ["constant-angle", "uniform"])
@pytest.mark.parametrize("geometry", ["hmmwv_front", "sedan", "generic"])
def test_estimate_within_factor_3_of_the_exact_error(models, geometry, sampling, boundary):
    m = models[geometry]
    for n in (33, 49, 98):
        table = _table(m, sampling, n)
        est = estimate_error(table, boundary)
        fit = PoseSpline.from_table(table, boundary)
        x, _ = _grid(table.travel, 64)  # the exact truth, 64 samples per data interval
        exact = m.pose(x)
        true = angle_between(exact.rotation, fit(x)).max()
        true_wc = np.linalg.norm(exact.wheel_center - fit.wheel_centre(x), axis=1).max()
        assert 1 / FACTOR < est.max_error_rad / true < FACTOR, (n, est.max_error_rad, true)
        assert 1 / FACTOR < est.max_wheel_centre_error_mm / true_wc < FACTOR, n
        # the worst interval is where the exact error peaks, or next to it
        k_true = int(
            np.searchsorted(table.travel, x[np.argmax(angle_between(exact.rotation, fit(x)))]) - 1
        )
        assert abs(est.worst_interval[0] - k_true) <= 1


def test_estimate_has_the_observed_order_of_each_end_condition(models):
    table = _table(models["hmmwv_front"], "constant-angle", 49)
    # paper (eq. 17/19) ends: second order; not-a-knot: nearly fourth
    assert 1.8 < estimate_error(table, "paper").order < 2.2
    assert 3.3 < estimate_error(table, "not-a-knot").order < 4.2


def test_measured_error_against_a_truth_file(suite_files):
    table, truth = (read_table(p) for p in suite_files)
    fit = PoseSpline.from_table(table, "paper")
    rep = measure_error(fit, truth)
    err = angle_between(truth.rotation, fit(truth.travel))
    assert rep.max_error_rad == err.max()
    k, lo, hi = rep.worst_interval
    assert lo <= rep.worst_travel_mm <= hi and (lo, hi) == tuple(table.travel[k : k + 2])
    dist = np.linalg.norm(fit.wheel_centre(truth.travel) - truth.wheel_centre, axis=1)
    assert rep.max_wheel_centre_error_mm == dist.max()
    assert rep.as_dict()["max_error_rad"] == rep.max_error_rad
    assert "estimated_max_error_rad" in estimate_error(table).as_dict()


def test_truth_must_overlap(suite_files):
    table, truth = (read_table(p) for p in suite_files)
    far = Table("far.csv", truth.travel + 1000.0, truth.rotation)
    with pytest.raises(ValueError, match="far.csv: no truth sample inside"):
        measure_error(PoseSpline.from_table(table), far)


@pytest.mark.parametrize("n", [13, 14, 33, 49, 98, 100])
@pytest.mark.parametrize("factor", [2, 4])
def test_coarse_indices(n, factor):
    i = coarse_indices(n, factor)
    assert i[0] == 0 and i[-1] == n - 1 and np.all(np.diff(i) >= 1)
    assert np.all(np.diff(i) <= factor) and i.size == int(np.ceil((n - 1) / factor)) + 1


def test_too_few_rows_for_an_estimate(suite_files):
    table = read_table(suite_files[0])
    with pytest.raises(ValueError, match="12 rows; .* needs at least 13"):
        estimate_error(table.subset(np.arange(12)))
