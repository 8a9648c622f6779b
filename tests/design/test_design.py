"""design_table: certified smallest tables, strategies, end conditions, bad input."""

import subprocess
import sys

import numpy as np
import pytest
from conftest import model_of
from scipy.spatial.transform import Rotation

from quatspline.design import Designer, ToleranceNotMet, design_table, error_along
from quatspline.design.placement import constant_angle, end_refined
from quatspline.design.search import smallest_n
from quatspline.metrics import angle_between, successive_angles
from quatspline.suspension import constant_angle_travel


def _source(model):
    return lambda t: model.pose(t).rotation


@pytest.mark.parametrize(
    "strategy", ["uniform", "constant-angle", "end-refined", "equidistributed", "adaptive"]
)
@pytest.mark.parametrize("boundary", ["paper", "clamped", "not-a-knot"])
def test_smallest_certified_table(designer, strategy, boundary):
    tol = 1e-6
    table = designer.design(tol, strategy, boundary)
    assert table.max_error <= tol
    assert table.travel[0] == -80.0 and table.travel[-1] == 80.0
    assert np.all(np.diff(table.travel) > 0)
    assert table.history[table.n] == table.max_error
    assert table.n == 4 or table.history[table.n - 1] > tol  # one point fewer fails
    assert (table.strategy, table.boundary, table.tol) == (strategy, boundary, tol)
    assert table.spline.boundary == boundary and len(table.spline) == table.n


def test_design_table_defaults_and_rotations(hmmwv):
    table = design_table(_source(hmmwv), (-80.0, 80.0), 1e-7)
    assert table.max_error <= 1e-7 and table.n <= 20
    assert np.max(angle_between(table.rotations, hmmwv.pose(table.travel).rotation)) == 0.0
    # the certificate holds against a 10x denser check of the returned table
    t = table.travel
    dense = (t[:-1, None] + np.diff(t)[:, None] * (np.arange(1, 81) / 81)).ravel()
    assert error_along(table.spline, _as_source(hmmwv), dense).max() <= 1.01 * table.max_error


def _as_source(model):
    from quatspline.design import Source

    return Source(_source(model), (-80.0, 80.0))


@pytest.mark.parametrize("geometry", ["hmmwv_front", "sedan", "generic"])
def test_best_design_needs_ten_times_fewer_points_than_the_paper(geometry):
    m = model_of(geometry)
    d = Designer(_source(m), (-80.0, 80.0), rate=m.angular_velocity)
    paper = d.design(1e-7, "constant-angle", "paper")
    best = d.best(1e-7)
    assert best.n * 10 <= paper.n, (best.n, paper.n)


def test_clamped_end_rates_by_differences_match_the_exact_rates(hmmwv):
    d = Designer(_source(hmmwv), (-80.0, 80.0))
    w0, w1 = d.end_rates()
    exact = hmmwv.angular_velocity(np.array([-80.0, 80.0]))
    # Rounding bound: sum |weights| ~ 10.7 times ~2e-16 rad per log over the 0.16 mm step.
    np.testing.assert_allclose([w0, w1], exact, rtol=0, atol=3e-14)


def test_constant_angle_points_are_the_papers(designer, hmmwv):
    t = constant_angle(designer.source, 33, designer.coordinate, rate=hmmwv.angular_velocity)
    ref = constant_angle_travel(hmmwv, 33, (-80.0, 80.0))
    np.testing.assert_allclose(t, ref, rtol=0, atol=1e-8)
    # without exact rates: differences, the same points
    t2 = constant_angle(designer.source, 33, designer.coordinate)
    phi = successive_angles(hmmwv.pose(t2).rotation)
    assert np.ptp(phi) / phi.mean() < 1e-9


def test_end_refined_grades_the_end_steps(designer):
    t = end_refined(designer.source, 20, designer.coordinate, k=4, ratio=0.5)
    phi = successive_angles(designer.source.rotation(t))
    np.testing.assert_allclose(phi[:4] / phi[4], [1 / 16, 1 / 8, 1 / 4, 1 / 2], rtol=1e-3)
    np.testing.assert_allclose(phi[-4:] / phi[4], [1 / 2, 1 / 4, 1 / 8, 1 / 16], rtol=1e-3)


def test_equidistribution_evens_the_interval_errors(designer):
    start = designer.candidate("constant-angle", "clamped", 15).certificate.interval_max
    equi = designer.candidate("equidistributed", "clamped", 15).certificate.interval_max
    assert equi.max() / equi.min() < 0.5 * start.max() / start.min()
    assert equi.max() < start.max()


def test_smallest_n_on_a_known_error_model():
    calls = []

    def ev(n):
        calls.append(n)
        return 3.0 * (n - 1) ** -4.0, n

    n, payload, history = smallest_n(ev, 1e-6, 4, 10_000)
    want = next(m for m in range(4, 10_000) if 3.0 * (m - 1) ** -4.0 <= 1e-6)
    assert n == payload == want and len(calls) == len(set(calls)) <= 8
    with pytest.raises(ToleranceNotMet, match=r"best achieved: .* at n = 100") as exc:
        smallest_n(ev, 1e-12, 4, 100, what=" (x)")
    assert exc.value.best_n == 100 and isinstance(exc.value, ValueError)


@pytest.mark.parametrize("tol", [0.0, -1e-7, float("nan"), float("inf"), "abc", None])
def test_bad_tolerance(hmmwv, tol):
    with pytest.raises(ValueError, match="tol must be a positive"):
        design_table(_source(hmmwv), (-80.0, 80.0), tol)


def test_unreachable_range(hmmwv):
    with pytest.raises(ValueError, match=r"cannot be evaluated on the travel range .*reachable"):
        design_table(_source(hmmwv), (-500.0, 80.0), 1e-7)
    with pytest.raises(ValueError, match="t0 < t1"):
        design_table(_source(hmmwv), (80.0, -80.0), 1e-7)


@pytest.mark.parametrize(
    "bad, match",
    [
        (lambda t: Rotation.identity(), r"returned shape \(4,\) for 3 travel values"),
        (lambda t: np.zeros((t.size, 3)), r"returned shape \(3, 3\)"),
        (lambda t: np.full((t.size, 4), np.nan), "non-finite"),
        ("not callable", "must be callable"),
    ],
)
def test_bad_source(bad, match):
    with pytest.raises(ValueError, match=match):
        design_table(bad, (0.0, 1.0), 1e-7)


def test_bad_choices(hmmwv):
    with pytest.raises(ValueError, match="strategy must be one of"):
        design_table(_source(hmmwv), (-80.0, 80.0), 1e-7, strategy="random")
    with pytest.raises(ValueError, match="boundary must be one of"):
        design_table(_source(hmmwv), (-80.0, 80.0), 1e-7, boundary="free")
    with pytest.raises(ValueError, match="max_n must be an integer"):
        design_table(_source(hmmwv), (-80.0, 80.0), 1e-7, max_n=2)


def test_tolerance_beyond_max_n_reports_the_best_achieved(hmmwv):
    msg = r"max_n = 40 .*best achieved: [0-9.e-]+ rad at n = 40"
    with pytest.raises(ToleranceNotMet, match=msg):
        design_table(_source(hmmwv), (-80.0, 80.0), 1e-9, "constant-angle", "paper", max_n=40)


def test_library_imports_without_adaptive_and_the_strategy_says_so():
    code = (
        "import sys; sys.modules['adaptive'] = None\n"
        "import numpy as np\n"
        "from scipy.spatial.transform import Rotation\n"
        "import quatspline.design as d\n"
        "src = lambda t: Rotation.from_rotvec(np.outer(t, [0, 0, 1.0]))\n"
        "print(d.design_table(src, (0, 1), 1e-6).n)\n"
        "try:\n"
        "    d.design_table(src, (0, 1), 1e-6, strategy='adaptive', boundary='paper')\n"
        "except ImportError as e:\n"
        "    print('ERR', e)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert "ERR strategy 'adaptive' needs python-adaptive: pip install adaptive" in out.stdout
