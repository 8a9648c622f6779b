"""HTML pieces of the Snakemake report: tables as pages, and the landing page's content.

The report (``snakemake --report``) shows PNG, PDF and HTML items inline and
offers every other file (CSV) only as a download. :func:`table_page` turns a
table into a self-contained HTML page (with the CSV as a download link);
:func:`landing_rst` writes the reStructuredText that the landing page
(``workflow/report/workflow.rst``) includes: where the results come from,
the claims with their verdicts and the headline figures with captions, the
images embedded as data URIs so the report stays one self-contained file.
"""

from __future__ import annotations

import base64
import html
from pathlib import Path

import numpy as np
import pandas as pd

__all__ = ["table_html", "table_page", "landing_rst"]

_PAGE_STYLE = "body { font-family: system-ui, sans-serif; font-size: 13px; margin: 12px; }"
# The landing page sits in Snakemake's narrow description column: widen it.
# Snakemake centres the landing page vertically, which cuts off the top of a long one.
_LANDING_STYLE = (
    ".prose.max-w-lg { max-width: 58rem; } figure img { border: 1px solid #ddd; } "
    "div.items-center.h-screen.overflow-auto { align-items: flex-start; }"
)
_STYLE = """
table { border-collapse: collapse; margin: 8px 0; }
th, td { border: 1px solid #ccc; padding: 3px 6px; text-align: left; vertical-align: top; }
td { white-space: nowrap; } td.long { white-space: normal; min-width: 16em; }
th { background: #f0f0f0; position: sticky; top: 0; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr.reproduced td.verdict { background: #d9f2d9; }
tr.partly td.verdict { background: #fbf0c8; }
tr.not td.verdict { background: #f7d4d4; }
tr.not-tested td.verdict { background: #e6e6e6; }
"""

_VERDICT_TEXT = {
    "reproduced": "reproduced",
    "partly": "partly",
    "not": "not reproduced",
    "not tested": "not tested",
}


def _cell(v) -> tuple[str, bool]:
    if isinstance(v, (bool, np.bool_)):
        return ("yes" if v else "no"), False
    if isinstance(v, (int, np.integer)):
        return str(int(v)), True
    if isinstance(v, (float, np.floating)):
        return ("n/a" if not np.isfinite(v) else format(float(v), ".4g")), True
    if v is None or (isinstance(v, float) and np.isnan(v)):
        return "", False
    return html.escape(str(v)), False


def table_html(df: pd.DataFrame, verdict_column: str | None = None) -> str:
    """An HTML ``<table>``: numbers to 4 significant digits, right-aligned.

    With ``verdict_column`` each row gets the verdict as CSS class (coloured cell).
    """
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in df.columns)
    rows = []
    for rec in df.itertuples(index=False):
        cells, cls = [], ""
        for col, v in zip(df.columns, rec, strict=True):
            text, num = _cell(v)
            klass = []
            if num:
                klass.append("num")
            elif len(text) > 40:
                klass.append("long")
            if col == verdict_column:
                klass.append("verdict")
                cls = f' class="{str(v).replace(" ", "-")}"'
                text = _VERDICT_TEXT.get(str(v), text)
            attr = f' class="{" ".join(klass)}"' if klass else ""
            cells.append(f"<td{attr}>{text}</td>")
        rows.append(f"<tr{cls}>{''.join(cells)}</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(rows)}</tbody></table>"


def table_page(csv_path, out_html, title: str, intro: str = "") -> None:
    """A self-contained HTML page of the table in ``csv_path``, with the CSV to download."""
    csv_path = Path(csv_path)
    df = pd.read_csv(csv_path)
    data = base64.b64encode(csv_path.read_bytes()).decode("ascii")
    verdict = "verdict" if "verdict" in df.columns else None
    page = (
        "<!doctype html><html><head><meta charset='utf-8'>"
        f"<title>{html.escape(title)}</title><style>{_PAGE_STYLE}{_STYLE}</style></head><body>"
        f"<h2>{html.escape(title)}</h2><p>{html.escape(intro)}</p>"
        f"<p>{len(df)} rows. <a download='{csv_path.name}' "
        f"href='data:text/csv;base64,{data}'>Download {csv_path.name}</a> "
        "(full precision).</p>"
        f"{table_html(df, verdict)}</body></html>\n"
    )
    Path(out_html).parent.mkdir(parents=True, exist_ok=True)
    Path(out_html).write_text(page, encoding="utf-8")


def _raw(block: str) -> list[str]:
    return [".. raw:: html", ""] + ["   " + line for line in block.splitlines()] + [""]


def landing_rst(claims_csv, figures, provenance: str, out_rst, costs=None) -> None:
    """The landing page's generated part.

    ``figures`` is a list of ``(png path, caption)``; ``provenance`` one
    sentence saying which config and run the results come from; ``costs``
    the per-rule job costs (:func:`quatspline.study.studies.rule_costs.rule_costs_summary`,
    last row the total), shown under the provenance.
    """
    claims = pd.read_csv(claims_csv)
    counts = claims.verdict.value_counts()
    tally = ", ".join(f"{counts[v]} {_VERDICT_TEXT[v]}" for v in _VERDICT_TEXT if counts.get(v, 0))
    table = table_html(
        pd.DataFrame(
            {
                "claim of the paper": claims.quote,
                "verdict": claims.verdict,
                "measured": claims.detail,
            }
        ),
        verdict_column="verdict",
    )
    out = [
        "Where these results come from",
        "------------------------------",
        "",
        provenance.replace("`", "``"),
        "",
    ]
    if costs is not None:
        total = costs.iloc[-1]
        out += [
            f"Cost of the run before the report: {int(total.jobs)} jobs, "
            f"{total.wall_s:.0f} s wall and {total.cpu_s:.0f} s CPU summed over the jobs, "
            f"at most {total.max_rss_mb:.0f} MB resident per job "
            "(``results/benchmarks/rules.csv``: wall time from Snakemake's benchmark files, "
            "CPU time from each job's own count at its end):",
            "",
        ]
        shown = costs.rename(columns={"wall_s": "wall s", "cpu_s": "CPU s",
                                      "max_rss_mb": "max RSS MB"})  # fmt: skip
        out += _raw(table_html(shown.round({"wall s": 1, "CPU s": 1, "max RSS MB": 0})))
        out += [""]
    out += [
        "The paper's claims",
        "------------------",
        "",
        f"{tally} (thresholds in paper/claims.yaml; per claim in the Tables category).",
        "",
    ]
    out += _raw(f"<style>{_LANDING_STYLE}{_STYLE.replace(chr(10), ' ')}</style>{table}")
    out += ["Headline figures", "----------------", ""]
    for png, caption in figures:
        # Wrapped: docutils limits line length; browsers skip whitespace in base64 URIs.
        data = base64.encodebytes(Path(png).read_bytes()).decode("ascii")
        out += _raw(
            f"<figure><img style='max-width:100%' alt='{html.escape(Path(png).stem)}' "
            f"src='data:image/png;base64,{data}'/>"
            f"<figcaption>{html.escape(caption)}</figcaption></figure>"
        )
    Path(out_rst).parent.mkdir(parents=True, exist_ok=True)
    Path(out_rst).write_text("\n".join(out) + "\n", encoding="utf-8")
