"""Shared fixtures."""

import pytest

from tests.helpers import HUSKY


@pytest.fixture
def husky():
    return dict(HUSKY)
