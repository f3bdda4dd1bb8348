"""Shared fixtures, and a deterministic hypothesis profile for CI."""

import os

import pytest
from hypothesis import settings

from tests.helpers import HUSKY

# CI (CI=true) replays the same examples every run, so a submission cannot fail on a
# newly drawn example; local runs keep exploring new ones.
settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")


@pytest.fixture
def husky():
    return dict(HUSKY)
