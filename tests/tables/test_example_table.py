from conftest import REPO

from quatspline.study.studies.example_table import EXAMPLE, example_travel, write_example
from quatspline.suspension import constant_angle_travel


def test_example_table_is_reproduced_byte_for_byte(tmp_path):
    paths = write_example(tmp_path)
    for key, path in zip(("table", "truth"), paths, strict=True):
        committed = REPO / "configs" / "tables" / EXAMPLE[key]
        assert path.read_bytes() == committed.read_bytes(), key


def test_example_travels_are_not_constant_angle(models):
    t = example_travel()
    ca = constant_angle_travel(models["sedan"], t.size)
    assert t[0] == -80.0 and t[-1] == 80.0 and abs(t - ca).max() > 5.0  # mm
