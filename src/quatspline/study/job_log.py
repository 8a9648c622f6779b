"""A pipeline job's log: its messages, on failure the full traceback, on success its cost.

Every ``workflow/scripts/*.py`` runs its step inside :func:`job_log`. The
tempting ``with open(log, "w") as sys.stderr:`` closes the file before Python
prints the traceback of an exception raised inside it, so the log Snakemake
names stays empty; here the traceback is written to the log first, then the
exception propagates (the job fails, the terminal shows it too).

A job that succeeds ends its log with one :data:`COST_LINE`: the CPU seconds
of the whole job process from the interpreter's start (``resource.getrusage``,
itself and its waited-for children) and its peak memory. Snakemake's
``benchmark:`` files sample the process (every 0.5 s for the first 15 s, then
every 30 s), so their ``cpu_time`` misses up to 30 s of a longer job;
:func:`quatspline.study.studies.rule_costs.rule_costs_table` takes the log's
count where there is one.

A job's process also skips the interpreter's final garbage collections
(``gc.freeze`` at exit): with pandas, scipy and matplotlib loaded they visit
millions of objects (0.15-0.5 s of CPU per job, with the machine's speed) to
free memory the process is about to return anyway.
"""

from __future__ import annotations

import atexit
import contextlib
import functools
import gc
import re
import resource
import sys
import traceback

__all__ = ["COST_LINE", "job_cost", "job_log", "read_job_cost"]

#: The last line of a successful job's log: CPU seconds (user + system) and peak RSS (MB).
COST_LINE = "job cost: cpu_s={cpu_s:.3f} max_rss_mb={max_rss_mb:.2f}"
_COST_RE = re.compile(r"^job cost: cpu_s=([0-9.]+) max_rss_mb=([0-9.]+|nan)$")


def job_cost() -> tuple[float, float]:
    """(CPU s, peak RSS MB) of this job so far: its process and its waited-for children.

    CPU: ``resource.getrusage`` (user + system, self and children). Peak RSS:
    the process's own high-water mark (``VmHWM`` of ``/proc/self/status``;
    ``ru_maxrss`` would also count the forked Snakemake's memory before the
    exec), NaN where there is no ``/proc``.
    """
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime
    peak = float("nan")
    with contextlib.suppress(OSError):
        with open("/proc/self/status", encoding="ascii") as status:
            for line in status:
                if line.startswith("VmHWM:"):
                    peak = int(line.split()[1]) / 1024.0  # kB
    return cpu, peak


def read_job_cost(path) -> tuple[float, float] | None:
    """(CPU s, peak RSS MB) from the :data:`COST_LINE` ending the log ``path``; None without."""
    with open(path, encoding="utf-8", errors="replace") as log:
        lines = log.read().splitlines()
    match = _COST_RE.match(lines[-1]) if lines else None
    return (float(match.group(1)), float(match.group(2))) if match else None


@functools.cache  # once per process
def _skip_final_collections():
    """Register ``gc.freeze`` to run at interpreter exit.

    ``atexit`` runs before the interpreter's final collections; frozen objects
    are skipped by them. Nothing else changes: objects still go by reference
    counting, and exit handlers (file and recording flushes) still run.
    """
    atexit.register(gc.freeze)


@contextlib.contextmanager
def job_log(path):
    """Redirect ``sys.stderr`` to ``path`` (None: leave it) for the body; log a failure.

    Yields the stream the body's messages go to. An exception raised in the
    body is written to the log with its traceback and re-raised unchanged;
    after a body that succeeds the log ends with the job's :data:`COST_LINE`.
    """
    if path is None:
        yield sys.stderr
        return
    _skip_final_collections()
    with open(path, "w", encoding="utf-8") as log, contextlib.redirect_stderr(log):
        try:
            yield log
        except BaseException:
            traceback.print_exc(file=log)
            log.flush()
            raise
        cpu_s, max_rss_mb = job_cost()
        print(COST_LINE.format(cpu_s=cpu_s, max_rss_mb=max_rss_mb), file=log)
