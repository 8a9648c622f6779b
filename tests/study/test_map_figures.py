"""The figures of the 2-D maps study, on small synthetic tables (no study run needed)."""

import numpy as np
import pandas as pd
import pytest

from quatspline.study.figures.maps import (
    DEFAULT_TOE_METHODS,
    figure_bump_steer,
    figure_map_convergence,
    figure_map_error,
    short_label,
)

SURF = "quaternion-surface not-a-knot/not-a-knot"


def _errors_and_nodes(tmp_path):
    t, r = np.linspace(-80, 80, 21), np.linspace(-60, 60, 11)
    tt, rr = (a.ravel() for a in np.meshgrid(t, r, indexing="ij"))
    errors = pd.DataFrame(
        {
            "travel_mm": tt,
            "rack_mm": rr,
            SURF: 1e-7 * (1 + np.sin(tt / 7.0) ** 2),
            "bilinear-slerp": 1e-4 * np.abs(np.cos(rr / 9.0)),  # exact zeros do not break log10
        }
    )
    tn, rn = np.meshgrid(t[::5], r[::5], indexing="ij")
    nodes = pd.DataFrame({"travel_mm": tn.ravel(), "rack_mm": rn.ravel(), "qw": 1.0})
    e, n = tmp_path / "errors.csv", tmp_path / "nodes.csv"
    errors.to_csv(e, index=False)
    nodes.to_csv(n, index=False)
    return e, n, errors


def _summary(tmp_path, seed=0):
    rows = []
    for geometry, scale in (("sedan", 1.0), ("bmw", 3.0)):
        for nt, nr in ((9, 5), (17, 9), (33, 17)):
            h = 1.0 / np.sqrt(nt * nr)
            for method, boundary, p in (
                (SURF.split()[0], SURF.split()[1], 4.0),
                ("bilinear-slerp", "-", 2.0),
            ):
                rows.append(
                    {
                        "geometry": geometry,
                        "grid": f"{nt}x{nr}",
                        "method": method,
                        "boundary": boundary,
                        "max_err_rad": scale * h**p,
                        "rms_err_rad": 0.0,
                        "us_per_query": float(
                            np.random.default_rng(seed).uniform(1, 9)
                        ),  # a timing
                    }
                )
    path = tmp_path / f"summary{seed}.csv"
    pd.DataFrame(rows).to_csv(path, index=False)
    return path


def _toe(tmp_path, methods=(SURF, "bilinear-slerp", "bicubic-quat", "bicubic-rotvec")):
    travel = np.linspace(-80, 80, 41)
    rows = []
    for rack in (-60.0, 0.0, 60.0):
        exact = -0.1 * travel + rack / 3.0
        d = {"travel_mm": travel, "rack_mm": rack, "exact": exact}
        for k, m in enumerate(methods):
            d[m] = exact + 10.0 ** -(k + 3) * np.sin(travel / 5.0)
        rows.append(pd.DataFrame(d))
    path = tmp_path / "toe.csv"
    pd.concat(rows[::-1], ignore_index=True).to_csv(path, index=False)  # unsorted on purpose
    return path


def _assert_identical(a, b):
    assert [p.suffix for p in a] == [".png", ".pdf", ".csv"]
    for pa, pb in zip(a, b, strict=True):
        assert pa.stat().st_size > 0
        assert pa.read_bytes() == pb.read_bytes(), pa.name


def test_short_label():
    assert short_label("quaternion-surface natural/natural") == "surface natural/natural"
    assert short_label("bicubic-quat") == "bicubic-quat"


def test_map_error_is_deterministic_and_writes_the_sorted_errors(tmp_path):
    e, n, errors = _errors_and_nodes(tmp_path)
    shuffled = errors.sample(frac=1.0, random_state=3)
    a = figure_map_error(e, n, tmp_path / "a" / "err", "synthetic")
    b = figure_map_error(shuffled, n, tmp_path / "b" / "err", "synthetic")  # row order irrelevant
    _assert_identical(a, b)
    csv = pd.read_csv(a[2])
    assert list(csv.columns) == list(errors.columns)
    np.testing.assert_allclose(csv.to_numpy(), errors.to_numpy(), rtol=1e-15, atol=0)


def test_map_error_rejects_bad_tables(tmp_path):
    e, n, errors = _errors_and_nodes(tmp_path)
    with pytest.raises(ValueError, match="rack_mm"):
        figure_map_error(errors.drop(columns="rack_mm"), n, tmp_path / "x", "t")
    with pytest.raises(ValueError, match="travel_mm"):
        figure_map_error(e, pd.read_csv(n).drop(columns="travel_mm"), tmp_path / "x", "t")
    with pytest.raises(ValueError, match="no method"):
        figure_map_error(errors[["travel_mm", "rack_mm"]], n, tmp_path / "x", "t")
    with pytest.raises(ValueError, match="complete"):
        figure_map_error(errors.iloc[:-1], n, tmp_path / "x", "t")


def test_map_convergence_fits_the_order_and_leaves_timings_out(tmp_path):
    a = figure_map_convergence(_summary(tmp_path, 1), tmp_path / "a" / "conv")
    b = figure_map_convergence(_summary(tmp_path, 2), tmp_path / "b" / "conv")  # other timings
    _assert_identical(a, b)
    csv = pd.read_csv(a[2])
    cols = ["geometry", "grid", "nodes", "method", "boundary", "max_err_rad", "order"]
    assert list(csv.columns) == cols
    assert len(csv) == 12
    assert set(csv.nodes) == {45, 153, 561}
    surf = csv[csv.method == "quaternion-surface"]
    np.testing.assert_allclose(surf.order, 4.0, rtol=1e-10)
    np.testing.assert_allclose(csv[csv.method == "bilinear-slerp"].order, 2.0, rtol=1e-10)


def test_map_convergence_rejects_bad_summaries(tmp_path):
    df = pd.read_csv(_summary(tmp_path))
    with pytest.raises(ValueError, match="max_err_rad"):
        figure_map_convergence(df.drop(columns="max_err_rad"), tmp_path / "x")
    with pytest.raises(ValueError, match="33x17"):
        figure_map_convergence(df.assign(grid="coarse"), tmp_path / "x")


def test_map_convergence_order_is_nan_for_a_single_grid(tmp_path):
    df = pd.read_csv(_summary(tmp_path))
    paths = figure_map_convergence(df[df.grid == "17x9"], tmp_path / "one")
    assert pd.read_csv(paths[2]).order.isna().all()


def test_bump_steer_defaults_to_three_methods_and_writes_the_errors(tmp_path):
    toe = _toe(tmp_path)
    a = figure_bump_steer(toe, tmp_path / "a" / "toe", "synthetic")
    b = figure_bump_steer(toe, tmp_path / "b" / "toe", "synthetic")
    _assert_identical(a, b)
    csv = pd.read_csv(a[2])
    assert list(csv.columns) == [
        "rack_mm",
        "travel_mm",
        "exact_toe_deg",
        "method",
        "toe_deg",
        "toe_err_deg",
    ]
    assert list(dict.fromkeys(csv.method)) == list(DEFAULT_TOE_METHODS)
    assert len(csv) == 3 * 3 * 41
    np.testing.assert_allclose(csv.toe_err_deg, csv.toe_deg - csv.exact_toe_deg, atol=1e-12)
    first = csv[csv.method == SURF]
    assert first.rack_mm.is_monotonic_increasing
    np.testing.assert_allclose(np.abs(first.toe_err_deg).max(), 1e-3, rtol=1e-2)


def test_bump_steer_methods_argument_and_errors(tmp_path):
    toe = _toe(tmp_path)
    paths = figure_bump_steer(toe, tmp_path / "one", "t", methods=["bicubic-rotvec"])
    assert set(pd.read_csv(paths[2]).method) == {"bicubic-rotvec"}
    with pytest.raises(ValueError, match="nope"):
        figure_bump_steer(toe, tmp_path / "x", "t", methods=["nope"])
    with pytest.raises(ValueError, match="exact"):
        figure_bump_steer(pd.read_csv(toe).drop(columns="exact"), tmp_path / "x", "t")
    with pytest.raises(ValueError, match="default methods"):
        figure_bump_steer(_toe(tmp_path, methods=("other",)), tmp_path / "x", "t")
    with pytest.raises(ValueError, match="empty"):
        figure_bump_steer(toe, tmp_path / "x", "t", methods=[])
