"""The recordings' time panel: open with the time cursor at mid-travel.

rerun 0.41's time-panel blueprint has no field for the cursor position, and a
paused recording opens at the start of its timeline (full rebound, where the
linkage is at one end). The viewer does move the cursor by itself in one case:
while *playing* with ``loop_mode="selection"``, a time past the selection's end
jumps back to the selection's start. So the panel plays a 1 um loop selection
``[start, start + 1]`` at the design position (travel 0, or the middle of the
travel if 0 is outside it) at ``FPS`` steps (um) per second: the cursor sweeps
from the start of travel to ``start`` in about 2 s and is then held
there (every step overshoots the 1 um selection and jumps back to its start).

This is a workaround, not a cursor setting: the viewer stays in "playing"
(it redraws every frame), and to explore the travel one pauses first (Space or
the pause button), then clicks or drags in the time panel or the plot; while
playing, a click is pulled back to ``start``. Checked by screenshots of the
web viewer (``tools/screenshot_rrd.py``); the native viewer shares the viewer's
time control but could not be run on the software renderer here.
"""

from __future__ import annotations

__all__ = ["FPS", "start_um", "time_panel"]

FPS = 40_000.0  # um per second while playing: 40 mm/s, a 160 mm travel in 4 s


def start_um(lo_um: int, hi_um: int) -> int:
    """Where the cursor is held (um): travel 0 if inside ``[lo_um, hi_um]``, else the middle."""
    lo, hi = int(lo_um), int(hi_um)
    if hi <= lo:
        raise ValueError(f"travel range must have lo_um < hi_um, got [{lo}, {hi}]")
    return 0 if lo <= 0 <= hi else (lo + hi) // 2


def time_panel(timeline: str, lo_um: int, hi_um: int, state: str = "collapsed"):
    """``rrb.TimePanel`` on ``timeline`` that holds the cursor at :func:`start_um`."""
    import rerun.blueprint as rrb

    start = start_um(lo_um, hi_um)
    return rrb.TimePanel(
        timeline=timeline,
        state=state,
        play_state="playing",
        loop_mode="selection",
        time_selection=rrb.components.AbsoluteTimeRange(start, start + 1),
        fps=FPS,
    )
