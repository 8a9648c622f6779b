import os

import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "default", deadline=None, max_examples=40, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("ci", parent=settings.get_profile("default"), derandomize=True)
settings.load_profile("ci" if os.environ.get("CI") else "default")

# The export tests' fixtures (tests/export/export_build.py, on the pythonpath): a module
# of its own, since test modules import its helpers by name.
pytest_plugins = ["export_build"]

PEDANTIC_ROUNDS = 3  # rounds of the slow (pedantic) benchmarks in a normal benchmark run


@pytest.fixture
def rounds(request):
    """Rounds of a pedantic benchmark: 3, or fewer when ``--benchmark-min-rounds`` asks less.

    ``snakemake benchmarks`` passes the config's ``benchmarks.min_rounds``; the workflow
    test that runs the rule for real asks for 1 (it checks the table, not the timings).
    """
    return max(1, min(PEDANTIC_ROUNDS, int(request.config.getoption("benchmark_min_rounds"))))
