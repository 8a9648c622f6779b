"""The recordings' time panel holds the cursor at mid-travel (a played 1 um loop selection)."""

import pytest
import rerun as rr
from rrd_readback import blueprint_fields

from quatspline.study.recordings.time_panel import FPS, start_um, time_panel

_PLAYING = 2  # rerun.blueprint.components.PlayState.Playing
_LOOP_SELECTION = 2  # rerun.blueprint.components.LoopMode.Selection


def assert_time_panel_holds_cursor(panel, lo_um, hi_um, want_start):
    """``panel``: the ``/time_panel`` blueprint fields read back from an ``.rrd``.

    The viewer (rerun 0.41), while playing with a loop selection, moves the
    cursor ``fps * dt`` per frame and sends a time past the selection's end back
    to its start. The cursor is held at the start if every frame's step
    overshoots the selection (checked for frames as short as 1/240 s), and it
    gets there from the start of travel within 5 s.
    """
    assert panel["timeline"] == ["travel_um"]
    assert panel["play_state"] == [_PLAYING]
    assert panel["loop_mode"] == [_LOOP_SELECTION]
    (selection,) = panel["time_selection"]
    (fps,) = panel["fps"]
    assert selection["min"] == want_start
    assert lo_um <= selection["min"] < selection["max"] <= hi_um
    assert selection["max"] - selection["min"] < fps / 240.0
    assert (selection["min"] - lo_um) / fps <= 5.0


def test_start_is_the_design_position_or_the_middle():
    assert start_um(-80_000, 80_000) == 0
    assert start_um(-10_000, 70_000) == 0
    assert start_um(0, 50_000) == 0
    assert start_um(10_000, 50_000) == 30_000
    assert start_um(-50_000, -10_001) == -30_001


@pytest.mark.parametrize("lo, hi", [(5, 5), (10, -10)])
def test_an_empty_travel_range_is_refused(lo, hi):
    with pytest.raises(ValueError, match="lo_um < hi_um"):
        start_um(lo, hi)


def _panel_fields(tmp_path, panel):
    rec = rr.RecordingStream("time-panel-test", recording_id="time-panel-test")
    path = tmp_path / "panel.rrd"
    rec.save(path, default_blueprint=rr.blueprint.Blueprint(panel))
    rec.set_time("travel_um", sequence=0)
    rec.log("x", rr.Scalars(1.0))
    rec.flush()
    rec.disconnect()
    fields = blueprint_fields(path).get("/time_panel", {})
    assert fields, "no /time_panel in the blueprint"
    return fields


def test_time_panel_holds_the_cursor_at_the_start(tmp_path):
    fields = _panel_fields(tmp_path, time_panel("travel_um", 10_000, 50_000))
    assert_time_panel_holds_cursor(fields, 10_000, 50_000, want_start=30_000)
    assert fields["fps"] == [FPS]
    assert fields["state"] == [2]  # PanelState.Collapsed by default


def test_a_paused_panel_does_not_hold_the_cursor(tmp_path):
    # The check can fail: rerun's plain paused panel opens at the start of travel.
    paused = rr.blueprint.TimePanel(timeline="travel_um", play_state="paused")
    fields = _panel_fields(tmp_path, paused)
    with pytest.raises(AssertionError):
        assert_time_panel_holds_cursor(fields, -80_000, 80_000, want_start=0)
