"""Shared fixtures: ACSR Drake at 20 % RTS (the project's reference conductor)."""

import pytest

from cable.conductor import find_conductor

DRAKE_TENSION_N = 0.20 * 140.1e3


@pytest.fixture(scope="session")
def drake():
    return find_conductor("ACSR Drake")
