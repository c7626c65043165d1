"""pytest fixtures for the Python tests. Helpers (references, random inputs, the example-robot-data
locator, the (v, ω) swap) are in `helpers.py`: pytest discourages importing from conftest."""

from __future__ import annotations

import numpy as np
import pytest


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261213)
