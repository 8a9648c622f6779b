"""The table-design recording, on synthetic frames of the design rule's format, read back."""

import numpy as np
import pandas as pd
import pytest
from rrd_readback import blueprint_fields, entity_batches, timed
from test_time_panel import assert_time_panel_holds_cursor

from quatspline.study.recordings.design import TIMELINE, write_design_recording

DESIGNS = [
    ("constant-angle", "paper", 1e-6, np.linspace(-80.0, 80.0, 9)),
    ("adaptive", "natural", 1e-6, np.array([-80.0, -70.0, -40.0, 0.0, 40.0, 70.0, 80.0])),
    ("adaptive", "natural", 1e-7, np.linspace(-80.0, 80.0, 13)),
]


def _frames():
    tables, errors = [], []
    dense = np.linspace(-80.0, 80.0, 101)
    for k, (strategy, boundary, tol, pts) in enumerate(DESIGNS):
        base = dict(geometry="hmmwv_front", strategy=strategy, boundary=boundary, tol_rad=tol)
        tables.append(pd.DataFrame({**base, "n": len(pts), "travel_mm": pts}))
        err = tol * (0.5 + 0.1 * k) * np.abs(np.sin(np.pi * dense / 40.0))
        errors.append(pd.DataFrame({**base, "travel_mm": dense, "err_rad": err}))
    return pd.concat(tables, ignore_index=True), pd.concat(errors, ignore_index=True)


def _timed(batches, suffix):
    """(travel_um, scalar values) of a scalar series, sorted by time."""
    t, rows = timed(batches, suffix)
    return t, np.array([v[0] for v in rows])


@pytest.fixture(scope="module")
def design_rrd(tmp_path_factory):
    tables, errors = _frames()
    path = tmp_path_factory.mktemp("design") / "hmmwv_front_design.rrd"
    write_design_recording(path, tables, errors, "design hmmwv_front")
    return path, tables, errors


def test_points_of_each_design_on_their_lane(design_rrd):
    path, tables, _ = design_rrd
    chunks = entity_batches(path)
    lanes = sorted(k for k in chunks if k.startswith("/points/"))
    assert len(lanes) == len(DESIGNS)
    for k, (strategy, boundary, tol, pts) in enumerate(DESIGNS):
        (ent,) = [e for e in lanes if e.startswith(f"/points/{strategy}_{boundary}_tol_{tol:.0e}")]
        t, v = _timed(chunks[ent], "Scalars:scalars")
        np.testing.assert_array_equal(t, np.round(pts * 1000).astype(int))
        np.testing.assert_array_equal(v, k + 1)


def test_error_curves_and_tolerances(design_rrd):
    path, _, errors = design_rrd
    chunks = entity_batches(path)
    for strategy, boundary, tol, _ in DESIGNS:
        g = errors[
            (errors.strategy == strategy) & (errors.boundary == boundary) & (errors.tol_rad == tol)
        ]
        t, v = _timed(chunks[f"/error/{strategy}_{boundary}_tol_{tol:.0e}"], "Scalars:scalars")
        np.testing.assert_array_equal(t, np.round(g.travel_mm * 1000).astype(int))
        np.testing.assert_allclose(v, np.log10(np.maximum(g.err_rad, 1e-16)), rtol=1e-12)
    for tol in (1e-6, 1e-7):
        t, v = _timed(chunks[f"/error/tolerance_{tol:.0e}"], "Scalars:scalars")
        np.testing.assert_array_equal(t, [-80000, 80000])
        np.testing.assert_allclose(v, np.log10(tol))


def test_text_panel_lists_every_design(design_rrd):
    path, *_ = design_rrd
    (batch,) = [b for b in entity_batches(path)["/description"]]
    text = batch.column(next(n for n in batch.schema.names if n.endswith("text"))).to_pylist()[0][0]
    assert "`hmmwv_front`" in text and "2 atan2" in text
    assert "| 1 | constant-angle | paper | tol 1e-06 rad | 9 |" in text
    assert "| 2 | adaptive | natural | tol 1e-06 rad | 7 |" in text
    assert "| 3 | adaptive | natural | tol 1e-07 rad | 13 |" in text


def test_blueprint_shows_the_whole_travel(design_rrd):
    path, *_ = design_rrd
    bp = blueprint_fields(path)
    ranges = [f["ranges"] for f in bp.values() if "ranges" in f]
    classes = [c for f in bp.values() for c in f.get("class_identifier", [])]
    panel = bp["/time_panel"]
    assert sorted(classes) == ["TextDocument", "TimeSeries", "TimeSeries"]
    want = [{"timeline": TIMELINE, "range": {"start": -80000, "end": 80000}}]
    assert ranges == [want, want]
    assert_time_panel_holds_cursor(panel, -80000, 80000, want_start=0)


def test_the_drawn_error_can_fail(design_rrd, tmp_path):
    # A perturbed error frame gives a different curve: the read-back test above can fail.
    _, tables, errors = design_rrd
    bad = errors.copy()
    bad.loc[bad.index[5], "err_rad"] *= 10.0
    path = tmp_path / "bad.rrd"
    write_design_recording(path, tables, bad, "bad")
    s, b, tol, _ = DESIGNS[0]
    _, v = _timed(entity_batches(path)[f"/error/{s}_{b}_tol_{tol:.0e}"], "Scalars:scalars")
    g = errors[(errors.strategy == s) & (errors.boundary == b) & (errors.tol_rad == tol)]
    assert not np.allclose(v, np.log10(np.maximum(g.err_rad, 1e-16)))


@pytest.mark.parametrize(
    "breaks,match",
    [
        (lambda t, e: (t.drop(columns="n"), e), "tables lacks columns"),
        (lambda t, e: (t, e.drop(columns="err_rad")), "errors lacks columns"),
        (lambda t, e: (t, e[e.tol_rad != 1e-7]), "no curve for designs"),
        (lambda t, e: (t.assign(n=3), e), "does not match"),
        (lambda t, e: (t, e.assign(err_rad=-1.0)), "finite and >= 0"),
        (lambda t, e: (t.iloc[:0], e), "tables is empty"),
    ],
)
def test_bad_frames_are_refused(tmp_path, breaks, match):
    tables, errors = breaks(*_frames())
    with pytest.raises(ValueError, match=match):
        write_design_recording(tmp_path / "x.rrd", tables, errors, "x")


def test_a_design_without_tolerance_is_drawn(tmp_path):
    tables, errors = _frames()
    tables["tol_rad"] = tables.tol_rad.where(tables.strategy != "constant-angle")
    errors["tol_rad"] = errors.tol_rad.where(errors.strategy != "constant-angle")
    path = tmp_path / "x.rrd"
    write_design_recording(path, tables, errors, "x")
    assert "/points/constant-angle_paper_no_tol" in entity_batches(path)
