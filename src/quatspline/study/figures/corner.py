"""A figure of a suspension corner from its geometry file: the hardpoints, labelled.

Reads the file itself (not :class:`~quatspline.suspension.Geometry`), so any
suspension type with named ``hardpoints`` can be drawn; the links between
points are drawn for the pairs the file has. Three orthogonal views in the
vehicle frame (x forward, y left, z up), in mm. Saved with
:func:`~quatspline.study.plotting.save_figure`; the CSV holds the points.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import yaml

from quatspline.study.plotting import save_figure, style
from quatspline.suspension.geometry import UNITS_TO_MM

__all__ = ["LINKS", "corner_points", "corner_figure"]

#: Links drawn between hardpoints (when the file has both ends): (a, b, part).
LINKS = (
    ("upper_arm_front", "upper_ball_joint", "upper wishbone"),
    ("upper_arm_rear", "upper_ball_joint", "upper wishbone"),
    ("lower_arm_front", "lower_ball_joint", "lower wishbone"),
    ("lower_arm_rear", "lower_ball_joint", "lower wishbone"),
    ("tie_rod_inner", "tie_rod_outer", "tie rod"),
    ("upper_ball_joint", "lower_ball_joint", "upright"),
    ("lower_ball_joint", "tie_rod_outer", "upright"),
    ("upper_ball_joint", "tie_rod_outer", "upright"),
    ("lower_ball_joint", "wheel_center", "upright"),
)
_COLORS = {"upper wishbone": "C0", "lower wishbone": "C1", "tie rod": "C2", "upright": "0.3"}
# (horizontal axis, vertical axis, title): the three views.
_VIEWS = ((1, 2, "front view (y-z)"), (0, 1, "top view (x-y)"), (0, 2, "side view (x-z)"))
_AXES = "xyz"


# Label offsets tried in turn (points; alignment), the first that overlaps no placed label wins.
_OFFSETS = (
    ((4, 3), "left", "bottom"),
    ((4, -3), "left", "top"),
    ((-4, 3), "right", "bottom"),
    ((-4, -3), "right", "top"),
    ((4, 12), "left", "bottom"),
    ((4, -12), "left", "top"),
)


def _groups(xyz, h, v):
    """Points of one view as ``(position, names)``; points closer than 12 mm share a label."""
    groups: list[tuple[np.ndarray, list[str]]] = []
    for k, p in xyz.items():
        q = np.array([p[h], p[v]])
        for at, names in groups:
            if np.linalg.norm(at - q) < 12.0:
                names.append(k)
                break
        else:
            groups.append((q, [k]))
    return groups


def _place_labels(fig, ax, groups):
    """Annotate each group of points where its label overlaps no label placed before.

    The figure must have been drawn once (that fixes the limits, so display
    coordinates hold).
    """
    placed = []
    for at, names in groups:
        text = " / ".join(names)
        for (dx, dy), ha, va in _OFFSETS:
            t = ax.annotate(
                text, at, xytext=(dx, dy), textcoords="offset points", fontsize=7, ha=ha, va=va
            )
            box = t.get_window_extent(fig.canvas.get_renderer())
            if not any(box.overlaps(b) for b in placed):
                break
            t.remove()
        else:
            t = ax.annotate(text, at, xytext=(4, 3), textcoords="offset points", fontsize=7)
            box = t.get_window_extent(fig.canvas.get_renderer())
        placed.append(box)


def corner_points(geometry_yaml) -> pd.DataFrame:
    """The file's hardpoints in mm: columns ``point, x_mm, y_mm, z_mm``, in the file's order."""
    data = yaml.safe_load(Path(geometry_yaml).read_text(encoding="utf-8"))
    scale = UNITS_TO_MM[str(data["units"]).strip()]
    rows = [
        {"point": k, "x_mm": v[0] * scale, "y_mm": v[1] * scale, "z_mm": v[2] * scale}
        for k, v in data["hardpoints"].items()
    ]
    return pd.DataFrame(rows, columns=["point", "x_mm", "y_mm", "z_mm"])


def corner_figure(geometry_yaml, stem, title: str | None = None):
    """Three views of the corner with every hardpoint labelled; spin axis at the wheel centre."""
    pts = corner_points(geometry_yaml)
    xyz = {r.point: np.array([r.x_mm, r.y_mm, r.z_mm]) for r in pts.itertuples()}
    data = yaml.safe_load(Path(geometry_yaml).read_text(encoding="utf-8"))
    spin = np.asarray(data.get("spin_axis", [0.0, 1.0, 0.0]), float)
    spin = spin / np.linalg.norm(spin)
    with style():
        fig, axes = plt.subplots(1, 3, figsize=(13.0, 4.8), layout="constrained")
        for ax, (h, v, name) in zip(axes, _VIEWS, strict=True):
            seen = set()
            for a, b, part in LINKS:
                if a in xyz and b in xyz:
                    ax.plot(
                        [xyz[a][h], xyz[b][h]],
                        [xyz[a][v], xyz[b][v]],
                        color=_COLORS[part],
                        linewidth=2.0,
                        label=None if part in seen else part,
                    )
                    seen.add(part)
            if "wheel_center" in xyz:
                c, e = xyz["wheel_center"], xyz["wheel_center"] + 120.0 * spin
                ax.plot([c[h], e[h]], [c[v], e[v]], color="C3", linewidth=1.2, label="spin axis")
                ax.plot(e[h], e[v], "o", color="C3", markersize=3)
            for at, _ in _groups(xyz, h, v):
                ax.plot(at[0], at[1], "o", color="black", markersize=4)
            ax.set_aspect("equal", adjustable="datalim")
            ax.set_xlabel(f"{_AXES[h]} (mm)")
            ax.set_ylabel(f"{_AXES[v]} (mm)")
            ax.set_title(name, fontsize=9)
        axes[0].legend(fontsize=7, loc="lower left")
        fig.suptitle(
            f"{title or Path(geometry_yaml).stem}: hardpoints in mm, vehicle frame (x forward, "
            "y left, z up)",
            fontsize=10,
        )
        fig.canvas.draw()
        for ax, (h, v, _) in zip(axes, _VIEWS, strict=True):
            _place_labels(fig, ax, _groups(xyz, h, v))
        return save_figure(fig, stem, pts)
