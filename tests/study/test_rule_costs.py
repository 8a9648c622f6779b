"""The cost table: Snakemake's benchmark files of the current jobs, stale ones left out."""

import pandas as pd
import pytest

from quatspline.study.studies.rule_costs import COLUMNS, rule_costs_summary, rule_costs_table

HEADER = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"


def _bench(root, rule, stem, wall, cpu, rss="123.4"):
    path = root / rule / f"{stem}.tsv"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(HEADER + f"{wall}\t0:00:01\t{rss}\t1\t1\t1\t0\t0\t90\t{cpu}\n")


def test_only_the_current_jobs_are_collected(tmp_path):
    _bench(tmp_path, "design", "geometry=sedan", 12.5, 11.0)
    _bench(tmp_path, "design", "geometry=generic", 10.0, 9.0)  # dropped from the config
    _bench(tmp_path, "summary", "job", 1.5, 1.2, rss="-")
    _bench(tmp_path, "report", "job", 3.0, 2.0)
    jobs = ["design/geometry=sedan", "summary/job"]
    table = rule_costs_table(tmp_path, exclude=("report",), jobs=jobs)
    assert list(table.columns) == COLUMNS
    assert list(zip(table.rule, table.wildcards, strict=True)) == [
        ("design", "geometry=sedan"),
        ("summary", ""),
    ]
    assert table.wall_s.tolist() == [12.5, 1.5] and table.cpu_s.tolist() == [11.0, 1.2]
    assert pd.isna(table.max_rss_mb.iloc[1])  # "-": not measured
    # Without the job list every file is read (the stale one too), the excluded rule not.
    assert len(rule_costs_table(tmp_path, exclude=("report",))) == 3
    total = rule_costs_summary(table).set_index("rule").loc["total"]
    assert total.jobs == 2 and total.wall_s == pytest.approx(14.0)


def test_a_file_without_snakemakes_columns_is_refused(tmp_path):
    (tmp_path / "design").mkdir()
    (tmp_path / "design" / "job.tsv").write_text("wall\n1.0\n")
    with pytest.raises(ValueError, match=r"job\.tsv: not a Snakemake benchmark file"):
        rule_costs_table(tmp_path)
