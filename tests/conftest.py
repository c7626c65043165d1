"""pytest fixtures for the Python tests. Helpers (references, random inputs, the example-robot-data
locator, the (v, ω) swap) are in `helpers.py`: pytest discourages importing from conftest."""

from __future__ import annotations

import os

import numpy as np
import pytest

# Every single call of the suite on a robot's compiled RNEA from its first call (users' robots
# compile after 1000 calls): the Pinocchio cross-checks and the bit-for-bit tests of the single
# calls against the batches then test the compiled code. Read once, at the first call.
os.environ.setdefault("SCREWKIT_JIT_AFTER", "0")


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261213)
