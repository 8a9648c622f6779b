from pathlib import Path

import pytest

from quatspline.study.csv_output import write_csv
from quatspline.suspension import (
    DoubleWishbone,
    constant_angle_travel,
    datapoints_table,
    load_geometry,
    truth_table,
)

REPO = Path(__file__).resolve().parents[2]
GEOMETRIES = ("hmmwv_front", "sedan", "generic")


@pytest.fixture(scope="session")
def models():
    return {
        g: DoubleWishbone(load_geometry(REPO / "configs" / "suspension" / f"{g}.yaml"))
        for g in GEOMETRIES
    }


@pytest.fixture(scope="session")
def suite_files(models, tmp_path_factory):
    """The suite's own datapoints (sedan, constant-angle, n = 33) and truth CSVs."""
    d = tmp_path_factory.mktemp("suite")
    m = models["sedan"]
    table, truth = d / "constant-angle_n33.csv", d / "sedan_truth.csv"
    write_csv(datapoints_table(m, constant_angle_travel(m, 33)), table)
    write_csv(truth_table(m), truth)
    return table, truth
