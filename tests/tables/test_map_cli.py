"""Steered maps from the shell: reading travel x rack tables, pose-surface files, fit/eval/check."""

import json

import numpy as np
import pandas as pd
import pytest
from conftest import REPO

from quatspline.cli import main
from quatspline.map_accuracy import estimate_map_error, measure_map_error
from quatspline.map_tables import MapTable, read_map_table
from quatspline.metrics import angle_between
from quatspline.pose import PoseSurface
from quatspline.study.studies.example_table import EXAMPLE_MAP, write_example_map
from quatspline.suspension import load_model
from quatspline.tables import TableError, write_rows

TABLES = REPO / "configs" / "tables"
MAP, TRUTH = TABLES / EXAMPLE_MAP["table"], TABLES / EXAMPLE_MAP["truth"]
# The target for the estimate from the table alone; measured 1.16-1.43 on the four
# corners at 17x13, 33x17 and 65x33 with paper and not-a-knot ends.
FACTOR = 3.0
HEADER = ["travel_mm", "rack_mm", "qx", "qy", "qz", "qw", "wc_x", "wc_y", "wc_z"]


def _model(geometry):
    return load_model(REPO / "configs" / "suspension" / f"{geometry}.yaml")


def _exact_map(model, nt, nr):
    t, r = np.linspace(-80.0, 80.0, nt), np.linspace(-60.0, 60.0, nr)
    tt, rr = np.meshgrid(t, r, indexing="ij")
    st = model.state(tt.ravel(), rr.ravel())
    return MapTable("exact", t, r, st.rotation, st.wheel_center.reshape(nt, nr, 3))


def _write(path, df):
    with open(path, "w", encoding="utf-8", newline="\n") as fh:
        write_rows(fh, list(df.columns), [df[c].to_numpy() for c in df.columns])


def test_the_example_map_is_reproduced_byte_for_byte(tmp_path):
    for key, path in zip(("table", "truth"), write_example_map(tmp_path), strict=True):
        assert path.read_bytes() == (TABLES / EXAMPLE_MAP[key]).read_bytes(), key


def test_rows_in_any_order_form_the_grid(tmp_path):
    m = read_map_table(MAP)
    assert m.shape == (25, 13) and m.wheel_centre.shape == (25, 13, 3)
    df = pd.read_csv(MAP, comment="#").sample(frac=1.0, random_state=3)
    _write(tmp_path / "shuffled.csv", df)
    s = read_map_table(tmp_path / "shuffled.csv")
    assert np.array_equal(s.travel, m.travel) and np.array_equal(s.rack, m.rack)
    assert np.array_equal(s.rotation.as_quat(), m.rotation.as_quat())
    assert np.array_equal(s.wheel_centre, m.wheel_centre)
    # travel-major: the node (travel[a], rack[b]) is row a * nr + b
    row = df[(df.travel_mm == m.travel[3]) & (df.rack_mm == m.rack[5])].iloc[0]
    q = m.rotation[3 * 13 + 5].as_quat()
    assert abs(abs(np.dot(q, row[["qx", "qy", "qz", "qw"]].to_numpy(float))) - 1) < 1e-15


@pytest.mark.parametrize(
    "change, match",
    [
        (lambda df: df.drop(index=7), r"grid node \(travel .*, rack .*\) is missing"),
        (lambda df: pd.concat([df, df.iloc[[4]]]), r"line \d+: node .* repeats line \d+"),
        (lambda df: df[df.rack_mm == df.rack_mm.iloc[0]], "1 distinct rack value"),
        (lambda df: df.drop(columns="rack_mm").assign(rack=0.0), "missing column 'rack_mm'"),
    ],
)
def test_bad_maps_name_the_node(tmp_path, change, match):
    df = change(pd.read_csv(MAP, comment="#"))
    _write(tmp_path / "bad.csv", df)
    with pytest.raises(TableError, match=match):
        read_map_table(tmp_path / "bad.csv")


@pytest.mark.parametrize("boundary", [("not-a-knot", "not-a-knot"), ("paper", "natural")])
def test_pose_surface_file_reloads_bit_identically(tmp_path, boundary):
    pose = PoseSurface.from_table(read_map_table(MAP), boundary)
    pose.save(tmp_path / "m.json", metadata={"rig": 1})
    back = PoseSurface.load(tmp_path / "m.json")
    rng = np.random.default_rng(0)
    t, r = rng.uniform(-80, 80, 300), rng.uniform(-60, 60, 300)
    assert np.array_equal(back(t, r).as_quat(), pose(t, r).as_quat())
    for order in [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)]:
        assert np.array_equal(back.wheel_centre(t, r, order), pose.wheel_centre(t, r, order))
    assert back.metadata == {"rig": 1}
    doc = json.loads((tmp_path / "m.json").read_text())
    doc["metadata"]["pose"]["version"] = 99
    (tmp_path / "new.json").write_text(json.dumps(doc))
    with pytest.raises(ValueError, match="new.json: corrupt pose data: pose version 99"):
        PoseSurface.load(tmp_path / "new.json")


def test_a_map_without_wheel_centres(tmp_path):
    df = pd.read_csv(MAP, comment="#").drop(columns=["wc_x", "wc_y", "wc_z"])
    _write(tmp_path / "q.csv", df)
    pose = PoseSurface.from_table(read_map_table(tmp_path / "q.csv"))
    assert not pose.has_position and pose.pose(0.0, 0.0)[1] is None
    with pytest.raises(ValueError, match="no wheel centre"):
        pose.wheel_centre(0.0, 0.0)


def test_fit_and_eval_from_the_shell(tmp_path, capsys):
    out = tmp_path / "map.json"
    assert main(["fit", str(MAP), "-o", str(out)]) == 0
    assert "25 x 13 map" in capsys.readouterr().out
    table = read_map_table(MAP)
    nodes = [f"{float(t)!r}:{float(r)!r}" for t, r in ((table.travel[0], table.rack[0]), (0.0, 0.0),
                                          (table.travel[-1], table.rack[-1]))]  # fmt: skip
    assert main(["eval", str(out), "--at", *nodes, "-o", str(tmp_path / "at.csv")]) == 0
    got = pd.read_csv(tmp_path / "at.csv")
    assert list(got.columns) == HEADER
    idx = [0, 12 * 13 + 6, 25 * 13 - 1]
    exact = table.rotation[idx]
    from scipy.spatial.transform import Rotation

    fitted = Rotation.from_quat(got[["qx", "qy", "qz", "qw"]].to_numpy())
    assert angle_between(fitted, exact).max() <= 1e-12
    wc = table.wheel_centre.reshape(-1, 3)[idx]
    np.testing.assert_allclose(got[["wc_x", "wc_y", "wc_z"]], wc, rtol=0, atol=1e-9)
    # a grid, travel-major, and a partial derivative: the library's numbers
    assert main(["eval", str(out), "--grid", "-80", "80", "5", "-60", "60", "3", "--order", "1,1",
                 "--frame", "space", "-o", str(tmp_path / "g.csv")]) == 0  # fmt: skip
    g = pd.read_csv(tmp_path / "g.csv")
    assert list(g.columns[2:5]) == ["ax_tr_space", "ay_tr_space", "az_tr_space"]
    assert list(g.columns[5:]) == ["wc_x_tr", "wc_y_tr", "wc_z_tr"]
    pose = PoseSurface.load(out)
    t, r = g.travel_mm.to_numpy(), g.rack_mm.to_numpy()
    assert np.array_equal(t, np.repeat(np.linspace(-80, 80, 5), 3))
    np.testing.assert_array_equal(g.iloc[:, 2:5].to_numpy(), pose(t, r, (1, 1), "space"))


@pytest.mark.parametrize(
    "argv, match",
    [
        (["--at", "3"], "--at takes pairs T:R for a map, got '3'"),
        (["--at", "100:0"], "travel query 100.0 at index 0 is outside the grid"),
        (["--at", "0:x"], "--at R must be a number, got 'x'"),
        (["--grid", "1", "2", "3"], "--grid takes T0 T1 NT R0 R1 NR for a map, got 3 values"),
        (["--at", "0:0", "--order", "3"], "--order for a map must be one of"),
    ],
)
def test_eval_of_a_map_refuses_in_one_line(tmp_path, capsys, argv, match):
    out = tmp_path / "map.json"
    main(["fit", str(MAP), "-o", str(out)])
    capsys.readouterr()
    assert main(["eval", str(out), *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and match in err, err


def test_check_a_map_against_its_truth_and_from_the_map_alone(capsys):
    assert main(["check", str(MAP), "--truth", str(TRUTH), "--json"]) == 0
    truth = json.loads(capsys.readouterr().out)
    assert main(["check", str(MAP), "--json"]) == 0
    est = json.loads(capsys.readouterr().out)
    ratio = est["estimated_max_error_rad"] / truth["max_error_rad"]
    assert 1 / FACTOR < ratio < FACTOR
    assert main(["check", str(MAP), "--tolerance", "1e-6"]) == 1
    assert "estimated max error" in capsys.readouterr().out


@pytest.mark.parametrize("boundary", [("not-a-knot", "not-a-knot"), ("paper", "paper")])
@pytest.mark.parametrize("geometry", ["bmw_e90_front", "sedan"])
def test_the_estimate_is_within_a_factor_3_of_the_exact_error(geometry, boundary):
    model = _model(geometry)
    table = _exact_map(model, 33, 17)
    est = estimate_map_error(table, boundary)
    fit = PoseSurface.from_table(table, boundary)
    xt, xr = np.linspace(-80, 80, 8 * 32 + 1), np.linspace(-60, 60, 8 * 16 + 1)
    tt, rr = (a.ravel() for a in np.meshgrid(xt, xr, indexing="ij"))
    exact = model.state(tt, rr)
    true = angle_between(exact.rotation, fit(tt, rr)).max()
    true_wc = np.linalg.norm(exact.wheel_center - fit.wheel_centre(tt, rr), axis=1).max()
    assert 1 / FACTOR < est.max_error_rad / true < FACTOR, (est.max_error_rad, true)
    assert 1 / FACTOR < est.max_wheel_centre_error_mm / true_wc < FACTOR
    # measured against the same dense truth as a map: the true error
    dense = MapTable("dense", xt, xr, exact.rotation,
                     exact.wheel_center.reshape(xt.size, xr.size, 3))  # fmt: skip
    assert measure_map_error(fit, dense).max_error_rad == true


def test_the_estimate_needs_13_lines_per_axis():
    table = _exact_map(_model("sedan"), 17, 9)
    with pytest.raises(ValueError, match="9 rack lines; .* at least 13"):
        estimate_map_error(table)
