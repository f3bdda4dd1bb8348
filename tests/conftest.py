"""Shared fixtures, and the hypothesis profiles.

Profiles, chosen by environment variables:

* ``HYPOTHESIS_PROFILE=<name>`` loads that profile (it overrides ``CI``);
* otherwise ``CI`` set (CI=true) loads ``"ci"``: derandomized, so a submission cannot fail
  on a newly drawn example; local runs keep exploring new ones;
* ``"thorough"``: 50x the examples, no deadline, for a long hunt before a release
  (``HYPOTHESIS_PROFILE=thorough python -m pytest tests/properties``).

A test that sets its own ``max_examples`` should scale it with
:func:`tests.properties.strategies.examples`, or the profile does not reach it.
"""

import os

import pytest
from hypothesis import settings

from tests.helpers import HUSKY

settings.register_profile("ci", derandomize=True, print_blob=True)
settings.register_profile(
    "thorough", max_examples=50 * settings.default.max_examples, deadline=None, print_blob=True
)
if os.environ.get("HYPOTHESIS_PROFILE"):
    settings.load_profile(os.environ["HYPOTHESIS_PROFILE"])  # unknown names raise
elif os.environ.get("CI"):
    settings.load_profile("ci")


@pytest.fixture
def husky():
    return dict(HUSKY)
