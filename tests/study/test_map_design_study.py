"""The maps study's design step: certified grids per tolerance, and their figure."""

from pathlib import Path

import pandas as pd

from quatspline.study.figures.maps import figure_map_design
from quatspline.study.studies.map_design import DESIGN_COLUMNS, map_design_study
from quatspline.suspension import load_model

REPO = Path(__file__).resolve().parents[2]


def test_designs_meet_the_tolerance_and_beat_the_paper_choice(tmp_path):
    model = load_model(REPO / "configs/suspension/sedan.yaml")
    d = map_design_study(model, "sedan", (-80, 80), (-60, 60), [1e-3])
    assert list(d.columns) == DESIGN_COLUMNS and len(d) == 2
    assert (d.max_err_rad <= d.tol_rad).all() and (d.nodes == d.nt * d.nr).all()
    nodes = d.set_index("method").nodes
    assert nodes["design_map"] < nodes["uniform, paper ends"]
    paper = d[d.method == "uniform, paper ends"].iloc[0]
    assert (paper.travel_placement, paper.rack_placement, paper.boundary) == (
        "uniform",
        "uniform",
        "paper/paper",
    )
    out = figure_map_design(d, tmp_path / "map_design")
    again = figure_map_design(d, tmp_path / "again")
    assert [p.read_bytes() for p in out] == [p.read_bytes() for p in again]
    assert pd.read_csv(out[2]).nodes.tolist() == sorted(d.nodes.tolist())
