"""Paths the spline tests share (the suspension configs of the repository)."""

from pathlib import Path

CONFIG_DIR = Path(__file__).resolve().parents[2] / "configs" / "suspension"


def load_bmw():
    from quatspline.suspension.models import load_model

    return load_model(CONFIG_DIR / "bmw_e90_front.yaml")
