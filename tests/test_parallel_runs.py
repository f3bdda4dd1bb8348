"""The parallel run keeps each xdist group on one worker (the documentation site is
built once, the quick engine sweep run once)."""

import os

import pytest

from tests.conftest import LOADGROUP_ENV


def test_a_worker_sends_its_tests_groups(request):
    """Under the default parallel run (no ``-n`` given) a worker must report its tests'
    xdist groups to the controller, or the groups' costly session fixtures run on every
    worker."""
    if "PYTEST_XDIST_WORKER" not in os.environ:
        pytest.skip("not an xdist worker (run without -n to check the default parallel run)")
    if os.environ.get(LOADGROUP_ENV) != "1":
        pytest.skip("the run chose its own --dist or -n")
    assert request.config.option.loadgroup is True
