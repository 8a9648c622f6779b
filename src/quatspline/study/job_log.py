"""A pipeline job's log: its messages, and on failure the full traceback.

Every ``workflow/scripts/*.py`` runs its step inside :func:`job_log`. The
tempting ``with open(log, "w") as sys.stderr:`` closes the file before Python
prints the traceback of an exception raised inside it, so the log Snakemake
names stays empty; here the traceback is written to the log first, then the
exception propagates (the job fails, the terminal shows it too).
"""

from __future__ import annotations

import contextlib
import sys
import traceback

__all__ = ["job_log"]


@contextlib.contextmanager
def job_log(path):
    """Redirect ``sys.stderr`` to ``path`` (None: leave it) for the body; log a failure.

    Yields the stream the body's messages go to. An exception raised in the
    body is written to the log with its traceback and re-raised unchanged.
    """
    if path is None:
        yield sys.stderr
        return
    with open(path, "w", encoding="utf-8") as log, contextlib.redirect_stderr(log):
        try:
            yield log
        except BaseException:
            traceback.print_exc(file=log)
            log.flush()
            raise
