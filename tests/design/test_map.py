"""design_map: certified smallest tensor grids of a two-input map, bad input."""

import time
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from quatspline import QuaternionSurface
from quatspline.design import MapDesigner, certify_map, design_map
from quatspline.metrics import angle_between

REPO = Path(__file__).resolve().parents[2]
T, R = (-80.0, 80.0), (-60.0, 60.0)


def field(t, r):
    """A smooth analytic rotation field (cheap), of a steered wheel's size."""
    t, r = np.asarray(t, dtype=float) / 80.0, np.asarray(r, dtype=float) / 60.0
    rv = np.stack(
        [0.05 * t + 0.02 * np.sin(2.0 * r), 0.4 * r + 0.03 * t**2 * r, 0.1 * np.sin(1.5 * t + r)],
        axis=-1,
    )
    return Rotation.from_rotvec(rv)


def dense_max(surface, source, n=200_000, seed=1):
    rng = np.random.default_rng(seed)
    t = rng.uniform(surface.travel[0], surface.travel[-1], n)
    r = rng.uniform(surface.rack[0], surface.rack[-1], n)
    return float(np.max(angle_between(surface(t, r), source(t, r))))


@pytest.fixture(scope="module")
def e90():
    from quatspline.suspension import load_model

    return load_model(REPO / "configs" / "suspension" / "bmw_e90_front.yaml")


@pytest.fixture(scope="module")
def analytic():
    return design_map(field, T, R, 1e-6)


def test_designed_surface_meets_tol_on_a_dense_random_sample(analytic):
    d = analytic
    assert d.max_error <= d.tol == 1e-6
    dense = dense_max(d.surface, field)
    assert dense <= d.tol
    # the certificate is not an under-estimate: a dense random check stays below it
    assert dense <= 1.001 * d.max_error, (dense, d.max_error)
    assert d.max_error <= 1.05 * dense  # and it is the max, not a loose bound
    assert d.travel[0] == T[0] and d.travel[-1] == T[1] and d.rack[0] == R[0]
    assert (d.nt, d.nr) == (d.travel.size, d.rack.size) and d.nodes == d.nt * d.nr
    assert d.surface.boundary == d.boundary == ("not-a-knot", "not-a-knot")
    assert d.cell_max.shape == (d.nt - 1, d.nr - 1) and d.cell_max.max() == d.max_error
    tm, rm = d.where
    assert float(angle_between(d.surface(tm, rm), field(tm, rm))) == pytest.approx(d.max_error)


def test_one_node_fewer_on_either_axis_fails(analytic):
    d = analytic
    mine = [c for c in d.candidates if (c.travel_placement, c.rack_placement) ==
            (d.travel_placement, d.rack_placement)]  # fmt: skip
    # What the search guarantees: each of the two smaller grids is certified failing, or a
    # certified failing grid has at least as many points on both axes.
    assert any(not c.passed and c.nt >= d.nt - 1 and c.nr >= d.nr for c in mine)
    assert any(not c.passed and c.nt >= d.nt and c.nr >= d.nr - 1 for c in mine)
    # ...and on this smooth field the smaller grids do fail when certified directly.
    designer = MapDesigner(field, T, R)
    for nt, nr in ((d.nt - 1, d.nr), (d.nt, d.nr - 1)):
        assert designer.grid(d.travel_placement, d.rack_placement, nt, nr)[3].max_error > d.tol


def test_no_grid_with_fewer_nodes_passes_along_the_frontier():
    # Brute force on a small case: for every nt the smallest passing nr (certified), and no
    # grid with fewer nodes than the design's passes.
    tol = 2e-5
    d = design_map(field, T, R, tol, placement=("uniform", "uniform"))
    designer = MapDesigner(field, T, R)
    for nt in range(4, 2 * d.nt):
        cap = (d.nodes - 1) // nt
        if cap >= 4:
            assert designer.grid("uniform", "uniform", nt, cap)[3].max_error > tol, (nt, cap)


def test_placements_and_a_clamped_travel_end():
    d = design_map(field, T, R, 1e-5, placement=("constant-angle", "end-refined"),
                   boundary=("clamped", "paper"))  # fmt: skip
    assert (d.travel_placement, d.rack_placement) == ("constant-angle", "end-refined")
    assert d.surface.boundary == ("clamped", "paper")
    assert d.max_error <= 1e-5 and dense_max(d.surface, field, 50_000) <= 1e-5
    steps = angle_between(field(d.travel[:-1], 0.0), field(d.travel[1:], 0.0))
    assert np.ptp(steps) / steps.mean() < 1e-6  # equal angles along r = 0


def test_certificate_against_a_seven_times_denser_grid(e90):
    def src(t, r):
        return e90.pose(t, r).rotation

    t, r = np.linspace(*T, 9), np.linspace(*R, 7)
    tt, rr = np.meshgrid(t, r, indexing="ij")
    s = QuaternionSurface(t, r, src(tt.ravel(), rr.ravel()))
    cert = certify_map(s, src)
    ts, rs = np.linspace(*T, 8 * 20 + 1), np.linspace(*R, 6 * 20 + 1)
    tt, rr = np.meshgrid(ts, rs, indexing="ij")
    dense = angle_between(s(tt.ravel(), rr.ravel()), src(tt.ravel(), rr.ravel()))
    assert dense.max() <= 1.001 * cert.max_error
    assert cert.max_error <= 1.01 * dense.max()


def test_bmw_e90_at_a_loose_tolerance_is_fast(e90):
    def src(t, r):
        return e90.pose(t, r).rotation

    t0 = time.perf_counter()
    d = design_map(src, T, R, 1e-4, placement=("constant-angle", "constant-angle"))
    elapsed = time.perf_counter() - t0
    assert d.max_error <= 1e-4 and d.nodes <= 100
    assert dense_max(d.surface, src, 10_000) <= 1e-4
    assert elapsed < 10.0


@pytest.mark.parametrize("tol", [0.0, -1e-6, float("nan"), float("inf"), "abc", None])
def test_bad_tolerance(tol):
    with pytest.raises(ValueError, match="tol must be a positive"):
        design_map(field, T, R, tol)


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"travel_range": (80.0, -80.0)}, r"travel range must be finite with t0 < t1"),
        ({"rack_range": (0.0, np.nan)}, r"rack range must be finite with t0 < t1"),
        ({"rack_range": "ab"}, r"rack range must be two numbers"),
        ({"placement": ("uniform", "random")}, "rack placement must be one of"),
        ({"placement": "uniform"}, "placement must be 'auto' or a pair"),
        ({"boundary": ("free", "paper")}, "travel boundary must be one of"),
        ({"boundary": ("paper", "clamped")}, "rack boundary must be one of"),
        ({"boundary": "paper"}, r"boundary must be a pair \(travel, rack\)"),
        ({"max_n": 3}, "max_n must be an integer >= 4"),
    ],
)
def test_bad_choices(kw, match):
    args = {"travel_range": T, "rack_range": R, **kw}
    with pytest.raises(ValueError, match=match):
        design_map(field, args.pop("travel_range"), args.pop("rack_range"), 1e-5, **args)


@pytest.mark.parametrize(
    "bad, match",
    [
        (lambda t, r: Rotation.identity(), r"returned shape \(4,\) for 4 \(travel, rack\) pairs"),
        (lambda t, r: np.zeros((t.size, 3)), r"returned shape \(4, 3\)"),
        (lambda t, r: np.full((t.size, 4), np.inf), "non-finite"),
        (lambda t, r: 1 / 0, r"cannot be evaluated on the rectangle .*ZeroDivisionError"),
        ("not callable", "must be callable"),
    ],
)
def test_bad_source(bad, match):
    with pytest.raises(ValueError, match=match):
        design_map(bad, T, R, 1e-5)


def test_unreachable_rectangle(e90):
    with pytest.raises(ValueError, match="cannot be evaluated on the rectangle"):
        design_map(lambda t, r: e90.pose(t, r).rotation, (-500.0, 80.0), R, 1e-4)


def test_tolerance_beyond_max_n():
    with pytest.raises(ValueError, match=r"not met by any grid .*best achieved"):
        design_map(field, T, R, 1e-13, placement=("uniform", "uniform"), max_n=12)
