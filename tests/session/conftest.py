"""Fixtures of the session tests; the configs are in session_helpers."""

from __future__ import annotations

import pytest
from session_helpers import CKPT_SE3, se3_config

from ilgm import session


@pytest.fixture(scope="session")
def se3_straight(tmp_path_factory):
    """One SE3 run made straight through: the reference for determinism and resume."""
    out = tmp_path_factory.mktemp("se3") / "straight"
    session.train(se3_config(), out, progress=False, checkpoint_every=CKPT_SE3)
    return out
