import base64

import pandas as pd
from docutils.core import publish_parts

from quatspline.study.report.html import landing_rst, table_html, table_page


def _claims(tmp_path):
    df = pd.DataFrame(
        {
            "id": ["a", "b", "c"],
            "check": ["x", "y", "z"],
            "measured": [0.5, float("nan"), 3.0],
            "verdict": ["reproduced", "not tested", "not"],
            "detail": ["ok", "not tested: n = 98 is not in the grid", "factor 3"],
            "quote": ["one <claim>", "two", "three"],
        }
    )
    path = tmp_path / "claims.csv"
    df.to_csv(path, index=False)
    return path


def test_table_page_is_a_table_with_its_csv(tmp_path):
    csv = _claims(tmp_path)
    table_page(csv, tmp_path / "claims.html", "Claims", "intro & more")
    html = (tmp_path / "claims.html").read_text()
    assert html.count("<tr") == 4 and "one &lt;claim&gt;" in html and "intro &amp; more" in html
    assert '<tr class="not-tested">' in html and ">not reproduced<" in html
    data = html.split("base64,")[1].split("'")[0]
    assert base64.b64decode(data) == csv.read_bytes()
    assert '<td class="num">n/a</td>' in html


def test_landing_page_renders_claims_and_figures(tmp_path):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(2, 2))
    ax.plot([0, 1])
    fig.savefig(tmp_path / "f.png")
    plt.close(fig)
    out = tmp_path / "landing.rst"
    landing_rst(_claims(tmp_path), [(tmp_path / "f.png", "Caption of f")], "From `x`.", out)
    text = out.read_text()
    assert max(len(line) for line in text.splitlines()) < 10_000  # docutils' line limit
    body = publish_parts(text, writer="html")["html_body"]
    assert "1 reproduced, 1 not reproduced, 1 not tested" in body
    assert "Caption of f" in body and "data:image/png;base64" in body
    assert "System Message" not in body
    assert table_html(pd.DataFrame({"a": [1]})).startswith("<table>")
