"""Start of a pipeline job's Python: the steps module with the curves loaded on first use.

Every job imports ``quatspline.study.steps``; the package loads its curves and metrics
(scipy) only when a step uses them. Beside it, the same import with the curves loaded
up front, as the package did before. Each round is a fresh interpreter.
"""

import subprocess
import sys

import pytest

STARTS = {
    "steps, curves on first use": "import quatspline.study.steps",
    "steps, curves loaded up front": (
        "import quatspline.study.steps, quatspline; quatspline.QuaternionBSpline"
    ),
}


@pytest.mark.parametrize("method", list(STARTS))
def test_bench_job_start(benchmark, method, rounds):
    command = [sys.executable, "-c", STARTS[method]]
    benchmark.extra_info.update(kind="job start", method=method, n=1)
    benchmark.pedantic(subprocess.run, args=(command,), kwargs={"check": True}, rounds=rounds)


EXITS = {
    # A job's whole process: the imports of a figure job, its log, the interpreter's exit.
    "job, final collections skipped": "",
    "job, final collections run": (
        "import quatspline.study.job_log as j; j._skip_final_collections = lambda: None; "
    ),
}


@pytest.mark.parametrize("method", list(EXITS))
def test_bench_job_exit(benchmark, method, rounds, tmp_path):
    code = (
        f"{EXITS[method]}import pandas, scipy.optimize, matplotlib.pyplot\n"
        "from quatspline.study.job_log import job_log\n"
        f"with job_log({str(tmp_path / 'job.log')!r}):\n    pass\n"
    )
    command = [sys.executable, "-c", code]
    benchmark.extra_info.update(kind="job exit", method=method, n=1)
    benchmark.pedantic(subprocess.run, args=(command,), kwargs={"check": True}, rounds=rounds)
    assert (tmp_path / "job.log").read_text().startswith("job cost: cpu_s=")
