"""Checks of a pipeline run through the Slurm profile (called by tests/slurm/run.sh).

1. Every rule job that is not a local rule was submitted to Slurm: the Snakemake log names its
   Slurm job ID, Slurm itself (sacct with accounting, squeue --states=all without) lists that
   job as COMPLETED under the run's job name, and its Slurm log file exists.
2. Local rules ran in the Snakemake process and were not submitted.
3. Every table, figure, report and environment file of the Slurm run equals the local run's,
   byte for byte, except the wall-clock column ``fit_seconds`` of the CSVs (the recordings,
   ``.rrd``, carry recording IDs and are left out, as in tests/workflow/test_determinism.py).

Usage: python check_slurm_run.py SNAKEMAKE_LOG SLURM_WORKDIR LOCAL_WORKDIR
"""

import re
import subprocess
import sys
from datetime import datetime, timedelta
from pathlib import Path

from quatspline.study.regression import csv_without_timings

COMPARED = {".csv", ".png", ".pdf", ".md", ".json"}

JOB = re.compile(r"^(local)?rule (\w+):\n(?:    .*\n)*?    jobid: (\d+)$", re.M)
RUN_ID = re.compile(r"^SLURM run ID: (\S+)$", re.M)
FINISHED = re.compile(r"^\[(.+)\]\nFinished jobid: (\d+) ", re.M)
SUBMITTED = re.compile(
    r"^Job (\d+) has been submitted with SLURM jobid (\d+) \(log: (.+)\)\.$", re.M
)


def jobs_of_log(text):
    """(local rules, {snakemake job id: rule}, {snakemake job id: (slurm id, slurm log)})."""
    local, remote = set(), {}
    for m in JOB.finditer(text):
        if m.group(1):
            local.add(m.group(2))
        else:
            remote[m.group(3)] = m.group(2)
    submitted = {m.group(1): (m.group(2), Path(m.group(3))) for m in SUBMITTED.finditer(text)}
    return local, remote, submitted


def slurm_states(run_id):
    """{slurm job id: (state, start, end)} of the run's jobs (job name = the plugin's run ID).

    From sacct where accounting answers, else from squeue --states=all (which lists finished
    jobs for MinJobAge, 300 s by default).
    """
    since = f"{datetime.now() - timedelta(days=1):%Y-%m-%dT%H:%M}"
    sacct = subprocess.run(
        ["sacct", "-X", "--noheader", "--parsable2", "--starttime", since, "--name", run_id,
         "--format=JobIDRaw,State,Start,End"],
        capture_output=True, text=True,
    )
    if sacct.returncode == 0:
        source, out = "sacct", sacct.stdout
    else:
        source = "squeue"
        out = subprocess.run(
            ["squeue", "--states=all", "--noheader", "--name", run_id, "--format=%i|%T|%S|%e"],
            capture_output=True, text=True, check=True,
        ).stdout
    states = {}
    for line in out.splitlines():
        if line.strip():
            job, state, start, end = line.strip().split("|")
            states[job] = (state, *(_time(t, "%Y-%m-%dT%H:%M:%S") for t in (start, end)))
    return source, states


def _time(text, fmt):
    try:
        return datetime.strptime(text, fmt)
    except ValueError:
        return None


def check_jobs(log_text):
    """Problems with the Slurm submission of the run's jobs (empty list: none)."""
    local, remote, submitted = jobs_of_log(log_text)
    run_id = RUN_ID.search(log_text)
    if local and not remote:
        return ["every rule ran as a local rule: nothing was submitted to Slurm"]
    if not remote or not run_id:
        return ["the Snakemake log shows no rule jobs or no SLURM run ID: not the expected format"]
    problems, waits = [], []
    source, states = slurm_states(run_id.group(1))
    finished = {
        m.group(2): _time(m.group(1), "%a %b %d %H:%M:%S %Y") for m in FINISHED.finditer(log_text)
    }
    for job, rule in sorted(remote.items(), key=lambda kv: int(kv[0])):
        if job not in submitted:
            problems.append(f"rule {rule} (job {job}) was not submitted to Slurm")
            continue
        slurm_id, slurm_log = submitted[job]
        state, start, end = states.get(slurm_id, (f"not a job of this run in {source}", None, None))
        if state != "COMPLETED":
            problems.append(f"rule {rule}: Slurm job {slurm_id} is {state}")
        if not (slurm_log.is_file() and f"rule_{rule}" in slurm_log.parts):
            problems.append(f"rule {rule}: no Slurm log {slurm_log}")
        timing = ""
        if start and end and finished.get(job):
            waits.append((finished[job] - end).total_seconds())
            timing = f", ran {(end - start).total_seconds():.0f} s, seen {waits[-1]:.0f} s later"
        print(f"  {rule:18s} Slurm job {slurm_id:>5s} {state} ({source}){timing}")
    extra = set(submitted) - set(remote)
    if extra:
        problems.append(f"jobs submitted that the log does not name as rule jobs: {extra}")
    print(f"  local rules (not submitted): {', '.join(sorted(local))}")
    if waits:
        print(f"  from a job's end to Snakemake's notice: mean {sum(waits) / len(waits):.1f} s,"
              f" max {max(waits):.0f} s (status checks)")
    return problems


def compare_results(slurm_dir, local_dir):
    """Problems where the Slurm run's results differ from the local run's (empty: none)."""
    def files(root):
        return {
            p.relative_to(root) for p in (root / "results").rglob("*")
            if p.is_file() and p.suffix in COMPARED
        }

    a, b = files(slurm_dir), files(local_dir)
    problems = [f"only in the Slurm run: {p}" for p in sorted(a - b)]
    problems += [f"only in the local run: {p}" for p in sorted(b - a)]
    for rel in sorted(a & b):
        x, y = slurm_dir / rel, local_dir / rel
        if x.read_bytes() == y.read_bytes():
            continue
        if x.suffix == ".csv" and csv_without_timings(x) == csv_without_timings(y):
            continue
        problems.append(f"differs from the local run: {rel}")
    print(f"  {len(a & b)} result files compared with the local run")
    return problems


def main(log, slurm_dir, local_dir):
    print("Slurm jobs of the run:")
    problems = check_jobs(Path(log).read_text())
    print("Results against the local run:")
    problems += compare_results(Path(slurm_dir), Path(local_dir))
    for p in problems:
        print(f"FAIL: {p}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    sys.exit(main(*sys.argv[1:]))
