"""Shared settings of the benchmarks."""

import pytest

PEDANTIC_ROUNDS = 3  # rounds of the slow (pedantic) benchmarks in a normal benchmark run


@pytest.fixture
def rounds(request):
    """Rounds of a pedantic benchmark: 3, or fewer when ``--benchmark-min-rounds`` asks less.

    ``snakemake benchmarks`` passes the config's ``benchmarks.min_rounds``; the workflow
    test that runs the rule for real asks for 1 (it checks the table, not the timings).
    """
    return max(1, min(PEDANTIC_ROUNDS, int(request.config.getoption("benchmark_min_rounds"))))
