"""What each pipeline job cost: Snakemake's per-job benchmark files as one table.

Every rule writes ``benchmark:`` files ``RESULTS/benchmarks/rules/{rule}/{w=v,...}.tsv``
(Snakemake's columns: wall time ``s``, ``max_rss`` in MB, ``cpu_time`` in s, ...).
:func:`rule_costs_table` reads them into ``rule, wildcards, wall_s, cpu_s,
max_rss_mb``; :func:`rule_costs_summary` sums them per rule. A job's CPU time
comes from the cost line its log ends with
(:func:`quatspline.study.job_log.read_job_cost`) where it has one: Snakemake
samples a job every 0.5 s for its first 15 s and every 30 s after, so its
``cpu_time`` misses up to 30 s of a longer job (a 27 s design job read 15 s).
Timings: never compared between runs (like ``fit_seconds``). A results
directory reused after the config changed still holds the files of jobs the
study no longer has (a geometry dropped, another grid); ``jobs`` (the
workflow's current jobs) leaves them out.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from quatspline.study.job_log import read_job_cost

__all__ = ["COLUMNS", "rule_costs_summary", "rule_costs_table"]

COLUMNS = ["rule", "wildcards", "wall_s", "cpu_s", "max_rss_mb"]


def rule_costs_table(bench_dir, exclude=(), jobs=None) -> pd.DataFrame:
    """One row per job benchmark file under ``bench_dir`` (rules in ``exclude`` left out).

    ``wildcards`` is the file's stem (``geometry=sedan,n=33``; empty for a rule
    without wildcards). ``jobs``: the ``rule/stem`` names of the current jobs
    (e.g. ``design/geometry=sedan``, ``summary/job``), a list, or a mapping to
    each job's log file (``""``: none); other files are stale and left out
    (None: every file). ``cpu_s`` is the log's cost line where the log has
    one, else the benchmark's; ``max_rss_mb`` the larger of the two peaks
    (``wall_s`` is always the benchmark's). Raises
    ValueError for a file without Snakemake's columns.
    """
    logs = jobs if isinstance(jobs, dict) else {}
    keep = None if jobs is None else set(jobs)
    rows = []
    for path in sorted(Path(bench_dir).glob("*/*.tsv")):
        rule = path.parent.name
        if rule in exclude or (keep is not None and f"{rule}/{path.stem}" not in keep):
            continue
        df = pd.read_csv(path, sep="\t")
        missing = {"s", "cpu_time", "max_rss"} - set(df.columns)
        if missing or df.empty:
            raise ValueError(f"{path}: not a Snakemake benchmark file (missing {sorted(missing)})")
        last = df.iloc[-1]  # one line per repeat; the pipeline runs each job once
        rss = pd.to_numeric(last["max_rss"], errors="coerce")  # "-" where not measured
        cpu = float(last["cpu_time"])
        log = logs.get(f"{rule}/{path.stem}")
        cost = read_job_cost(log) if log and Path(log).is_file() else None
        if cost is not None:  # the whole CPU count; the larger peak (the tree's, or its own)
            cpu, rss = cost[0], float(np.fmax(rss, cost[1]))
        rows.append(
            {
                "rule": rule,
                "wildcards": "" if path.stem == "job" else path.stem,
                "wall_s": float(last["s"]),
                "cpu_s": cpu,
                "max_rss_mb": float(rss),
            }
        )
    return pd.DataFrame(rows, columns=COLUMNS)


def rule_costs_summary(table: pd.DataFrame) -> pd.DataFrame:
    """Per rule: ``jobs``, summed ``wall_s`` and ``cpu_s``, largest ``max_rss_mb``; a total row."""
    per_rule = (
        table.groupby("rule", sort=True)
        .agg(jobs=("rule", "size"), wall_s=("wall_s", "sum"), cpu_s=("cpu_s", "sum"),
             max_rss_mb=("max_rss_mb", "max"))
        .reset_index()
        .sort_values("cpu_s", ascending=False, kind="stable")
    )  # fmt: skip
    total = pd.DataFrame(
        [{"rule": "total", "jobs": len(table), "wall_s": table.wall_s.sum(),
          "cpu_s": table.cpu_s.sum(), "max_rss_mb": table.max_rss_mb.max()}]
    )  # fmt: skip
    return pd.concat([per_rule, total], ignore_index=True)
