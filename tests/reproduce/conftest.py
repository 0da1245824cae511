"""Fixtures of the reproduction tests: one tiny-budget ``ilgm reproduce`` for the file, schema
and browser tests (seconds: every run, test and figure, each as small as still makes sense)."""

from __future__ import annotations

import pytest

from ilgm.cli import main


@pytest.fixture(scope="session")
def tiny_reproduction(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce") / "out"
    rc = main(["reproduce", "--tiny", "--out", str(out), "--jobs", "2"])
    assert rc == 0, f"ilgm reproduce --tiny exited {rc}"
    return out
