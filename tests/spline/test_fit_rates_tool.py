"""tools/fit_rates.py (the README's fit-rate measurement) runs and every fit passes."""

import importlib.util
import re
from pathlib import Path

TOOL = Path(__file__).resolve().parents[2] / "tools" / "fit_rates.py"


def test_fit_rates_one_seed(capsys):
    spec = importlib.util.spec_from_file_location("fit_rates", TOOL)
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    tool.main(["--seeds", "1"])
    rows = re.findall(r"^\| (.+?) \| (\d+)/(\d+) \|", capsys.readouterr().out, re.MULTILINE)
    assert len(rows) == 3 * 2 * 4 + 6 * 2 * 4  # random rotations, equal steps
    assert [r[0] for r in rows if r[1] != r[2]] == []
