"""`ilgm ceiling EXP --runs RUN` with runs of another experiment (issue 25, class 2): before,
exit 0 with the learned lines silently dropped (none of the runs' conditions is one of
EXP's); now one line saying so."""

from __future__ import annotations

import pytest

from ilgm.reproduce.ceiling import ceiling


def test_learned_success_of_another_experiment_is_refused():
    se4_like = {"PAR=-10 MER=-10": (1, 10), "PAR=-10 MER=-20": (0, 10)}
    with pytest.raises(ValueError, match="runs of another experiment"):
        ceiling("se1b", plans=2, learned=se4_like)


def test_learned_success_of_the_experiment_is_taken():
    result = ceiling("se1b", plans=2, learned={"object": (3, 10)})
    assert result.summary()["learned"]
