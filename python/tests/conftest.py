"""Fixtures: the manual's rocket, read once."""

import pytest

from support import MANUAL


@pytest.fixture(scope="session")
def manual():
    import skyaero

    return skyaero.read(MANUAL)
