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


def test_the_logs_cost_line_replaces_the_sampled_cpu_time(tmp_path):
    """A job longer than Snakemake's 15 s of 0.5 s samples: its log has the whole count."""
    import time

    from quatspline.study.job_log import job_log, read_job_cost

    log = tmp_path / "design_sedan.log"
    start = time.process_time()
    with job_log(log) as stream:
        print("designing", file=stream)
        while time.process_time() - start < 0.3:  # burn CPU the count must include
            pass
    lines = log.read_text().splitlines()
    assert lines[0] == "designing" and lines[-1].startswith("job cost: cpu_s=")
    cpu, rss = read_job_cost(log)
    assert cpu >= 0.3 and 10.0 < rss < 2000.0  # the whole process: interpreter, numpy, pandas
    _bench(tmp_path / "b", "design", "geometry=sedan", 27.3, 15.04)
    _bench(tmp_path / "b", "summary", "job", 1.5, 1.2)
    (tmp_path / "summary.log").write_text("no cost line: a failed or foreign job\n")
    jobs = {"design/geometry=sedan": str(log), "summary/job": str(tmp_path / "summary.log")}
    table = rule_costs_table(tmp_path / "b", jobs=jobs).set_index("rule")
    assert table.loc["design", "cpu_s"] == cpu
    assert table.loc["design", "max_rss_mb"] == max(rss, 123.4)  # the larger peak
    assert table.loc["design", "wall_s"] == 27.3  # the wall time stays Snakemake's
    assert table.loc["summary", "cpu_s"] == 1.2  # no cost line: the benchmark's


def test_a_failing_job_has_no_cost_line(tmp_path):
    from quatspline.study.job_log import job_log, read_job_cost

    log = tmp_path / "job.log"
    with pytest.raises(ValueError, match="bad table"), job_log(log):
        raise ValueError("bad table")
    assert "ValueError: bad table" in log.read_text() and read_job_cost(log) is None
