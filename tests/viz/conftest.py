"""A tiny trained run for the rendering tests (seconds): SE1b with the sphere."""

from __future__ import annotations

import pytest

from ilgm import session


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("show") / "se1b"
    session.train("se1b", out, trials=300, seed=1, progress=False)
    return out
