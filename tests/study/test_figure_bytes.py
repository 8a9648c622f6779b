import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from quatspline.study.plotting import save_figure, style


def _draw(stem):
    with style():
        fig, ax = plt.subplots()
        x = np.linspace(0, 1, 50)
        ax.semilogy(x, 1e-6 + x**2, label="curve")
        ax.legend()
        return save_figure(fig, stem, pd.DataFrame({"x": x, "y": 1e-6 + x**2}))


def test_figures_are_byte_identical_and_carry_no_version_or_date(tmp_path):
    a = _draw(tmp_path / "a" / "fig")
    b = _draw(tmp_path / "b" / "fig")
    for pa, pb in zip(a, b, strict=True):
        assert pa.read_bytes() == pb.read_bytes(), pa.name
    png = a[0].read_bytes()
    assert b"matplotlib" not in png.lower() and b"Software" not in png
    pdf = a[1].read_bytes()
    assert b"CreationDate" not in pdf and b"matplotlib" not in pdf.lower()
    csv = a[2].read_text()
    assert csv.startswith("x,y\n") and "\r" not in csv
