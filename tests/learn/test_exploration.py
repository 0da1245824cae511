"""The switch exploration (issue 31): training's Randomness as the experiment's table says,
or capped at the number the switch gives."""

from __future__ import annotations

import pytest

from ilgm.config import load_config
from ilgm.experiments.conditions import make_learner, training_randomness


@pytest.mark.parametrize(
    ("exp", "overrides", "expected"),
    [
        ("se4", {}, 1.0),  # the table's (Appendix 3: SE4 trains at Randomness 1)
        ("se4", {"exploration": "0.2"}, 0.2),  # at most the switch's number
        ("se4", {"exploration": "0.5"}, 0.5),
        ("se1b", {"exploration": "0.1"}, 0.1),
        # a table value under the cap stays
        ("se4", {"exploration": "0.2", "Randomness": "0.1"}, 0.1),
    ],
)
def test_training_draws_with_the_capped_randomness(exp, overrides, expected):
    cfg = load_config(exp, overrides)
    assert training_randomness(cfg) == expected
    assert make_learner(cfg).randomness == expected


def test_the_default_is_the_table_in_every_profile():
    for profile in ("paper", "original", "hybrid"):
        cfg = load_config("se1b", {"profile": profile})
        assert cfg.exploration == "table" and training_randomness(cfg) == cfg.Randomness


def test_a_cap_not_offered_is_refused():
    from ilgm.config.errors import ConfigError

    with pytest.raises(ConfigError, match="exploration"):
        load_config("se4", {"exploration": "0.3"})
