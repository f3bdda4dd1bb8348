"""Shared fixtures, and the hypothesis profiles.

Profiles, chosen by environment variables:

* ``HYPOTHESIS_PROFILE=<name>`` loads that profile (it overrides ``CI``);
* otherwise ``CI`` set (CI=true) loads ``"ci"``: derandomized, so a submission cannot fail
  on a newly drawn example; local runs keep exploring new ones;
* ``"thorough"``: 50x the examples, no deadline, for a long hunt before a release
  (``HYPOTHESIS_PROFILE=thorough python -m pytest tests/properties``).

A test that sets its own ``max_examples`` should scale it with
:func:`tests.properties.strategies.examples`, or the profile does not reach it.

Parallel runs: with pytest-xdist installed (the ``test`` extra has it) and no ``-n`` on
the command line, the suite runs on one worker per CPU (``-n auto``) with
``--dist loadgroup``; ``-n 0`` runs it in one process, and plain pytest without the
plugin still works (no plugin option is in ``addopts``). The tests of the documentation
site share one build (a session fixture of ``tests/test_docs.py``), so they form one
xdist group and the site is built once, on one worker. The files of the longest tests
are collected first (``LONG_FIRST``), so that no long test starts when the other worker
is about to run out of work.
"""

import os

import pytest
from hypothesis import settings

from tests.helpers import HUSKY

#: Test files whose tests share a session fixture too costly to make once per worker.
ONE_WORKER = {"test_docs.py": "docs-site"}
#: Files whose tests are ``slow`` (still run by default and in CI; ``-m "not slow"`` skips
#: them for a quick loop): the example scripts run as subprocesses, the MuJoCo engine's
#: checks and sweeps, the documentation site, and the notebooks.
SLOW_FILES = {"test_examples.py", "test_validation.py", "test_docs.py"}
#: Files of the longest single tests, run first (in this order, each file's tests together):
#: on two workers a long test started last would leave the other worker idle at the end.
LONG_FIRST = ("test_examples.py", "test_validation.py", "test_sim.py", "test_run_push.py",
              "test_steady_turn.py", "test_sim_reliability.py", "test_reposition.py",
              "test_polyhedral_cone.py", "test_paths.py", "test_symbolic.py")

settings.register_profile("ci", derandomize=True, print_blob=True)
settings.register_profile(
    "thorough", max_examples=50 * settings.default.max_examples, deadline=None, print_blob=True
)
if os.environ.get("HYPOTHESIS_PROFILE"):
    settings.load_profile(os.environ["HYPOTHESIS_PROFILE"])  # unknown names raise
elif os.environ.get("CI"):
    settings.load_profile("ci")


#: Set by the controller when it chose ``--dist loadgroup`` itself: xdist's workers parse
#: the command line again (where no ``--dist`` is), so they learn it from the environment.
LOADGROUP_ENV = "MOTIONCONE_XDIST_LOADGROUP"


@pytest.hookimpl(tryfirst=True)
def pytest_cmdline_main(config):
    """``-n auto --dist loadgroup`` when pytest-xdist is there and no ``-n`` was given."""
    # xdist's workers run this hook too (numprocesses None): they must not spawn workers,
    # but must send their tests' groups, or the controller schedules them one by one
    if "PYTEST_XDIST_WORKER" in os.environ or hasattr(config, "workerinput"):
        if os.environ.get(LOADGROUP_ENV) == "1":
            config.option.loadgroup = True
        return
    if getattr(config.option, "numprocesses", 0) is None and config.pluginmanager.hasplugin(
            "xdist") and not config.getoption("usepdb", False):
        config.option.numprocesses = "auto"
        if config.option.dist == "no":
            config.option.dist = "loadgroup"
            os.environ[LOADGROUP_ENV] = "1"  # the workers inherit it


def pytest_collection_modifyitems(config, items):
    rank = {name: i for i, name in enumerate(LONG_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))  # stable
    for item in items:
        if item.path.name in SLOW_FILES or item.path.suffix == ".ipynb":
            item.add_marker(pytest.mark.slow)
        group = ONE_WORKER.get(item.path.name)
        if group is not None:
            item.add_marker(pytest.mark.xdist_group(group))


@pytest.fixture
def husky():
    return dict(HUSKY)
