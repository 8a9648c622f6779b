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


# The suite runs on every core (``-n auto --dist loadgroup`` in pyproject.toml). Tests that
# share an expensive session fixture go to one worker, so that the fixture is built once,
# and the README's commands to one worker in their order (a command may use the outputs of
# the ones before it).
SHARED_SESSION_FIXTURES = {
    "small_run": "small_run",  # the workflow on the small grid (~60 s)
    # tests/export: the fitted tables, the exported C compiled and the FMUs built once
    "tables": "export",
    "map_file": "export",
    "exported": "export",
    "fmus": "export",
}


IN_ORDER_MODULES = {"test_readme.py": "readme"}


def pytest_collection_modifyitems(config, items):
    """Put the tests of one shared session fixture, or of one in-order module, in one group."""
    for item in items:
        groups = {IN_ORDER_MODULES[item.path.name]} if item.path.name in IN_ORDER_MODULES else set()
        groups |= {
            group
            for fixture, group in SHARED_SESSION_FIXTURES.items()
            if fixture in getattr(item, "fixturenames", ())
        }
        if len(groups) > 1:
            raise pytest.UsageError(f"{item.nodeid} uses fixtures of two xdist groups {groups}")
        if groups:
            item.add_marker(pytest.mark.xdist_group(groups.pop()))


def pytest_xdist_auto_num_workers(config):
    """No workers when benchmarks run (``--benchmark-only``, ``--benchmark-enable``).

    pytest-benchmark times nothing under xdist, and timings want the machine to themselves.
    """
    if config.getoption("benchmark_only", False) or config.getoption("benchmark_enable", False):
        return 0
    return None
