"""`ilgm ceiling` at a tiny budget: the conditions, the counts, the criterion it reads, the
learned column, the CLI."""

from __future__ import annotations

import json

import pytest

from ilgm.cli import main
from ilgm.reproduce.ceiling import ceiling, learned_from_runs, learned_from_tests


def test_dowel_conditions_are_the_three_tilts_with_counts_in_range():
    c = ceiling("se3b", plans=3)
    assert [x.label for x in c.conditions] == ["tilt=0", "tilt=45", "tilt=90"]
    for x in c.conditions:
        assert x.plans == 3 and 0 <= x.successes <= 3 and x.robust is None
    s = c.summary()
    assert s["random_density"]["n"] == 9
    assert s["some_plan"]["n"] == 3


def test_density_follows_the_criterion():
    """A criterion every contact passes gives successes; one nothing passes gives none: the
    density is read from the trials, not assumed."""
    loose = ceiling("se1b", plans=40, overrides={"costThreshold": "1000"})
    strict = ceiling("se1b", plans=40, overrides={"costThreshold": "1e-9"})
    assert loose.conditions[0].successes > 0
    assert strict.conditions[0].successes == 0
    # the same plans (same seed): the loose criterion passes at least what the strict one does
    assert loose.summary()["some_plan"]["k"] == 1


def test_se4_tests_the_100_untrained_locations_with_their_neighbouring_nodes():
    c = ceiling("se4", plans=1, overrides={"costThreshold": "1000"})
    assert len(c.conditions) == 100
    assert all(1 <= x.neighbours <= 4 for x in c.conditions)
    assert all(0 <= x.robust <= x.successes for x in c.conditions)
    # inside the grid a test location lies in a square of four nodes
    assert sum(x.neighbours == 4 for x in c.conditions) == 81
    assert "some_robust_plan" in c.summary()


def test_learned_pools_tests_by_condition():
    a = {"condition": ["tilt=0", "tilt=0", "tilt=90"], "success": [True, False, True]}
    b = {"condition": ["tilt=90"], "success": [False]}
    assert learned_from_tests([a, b]) == {"tilt=0": (1, 2), "tilt=90": (1, 2)}
    c = ceiling("se3b", plans=1, learned={"tilt=0": (1, 2)})
    assert c.conditions[0].learned == (1, 2) and c.conditions[1].learned is None
    assert c.summary()["learned"]["n"] == 2


def test_learned_from_a_trained_run(tmp_path):
    from ilgm import session

    run = tmp_path / "run"
    session.train("se2a", run, trials=20, progress=False)
    got = learned_from_runs([run], trials_per_condition=3)
    assert got == {"object": (got["object"][0], 3)}
    assert not (run / "tests").exists()  # nothing written into the run folder


def test_cli_prints_and_writes_json(tmp_path, capsys):
    out = tmp_path / "c.json"
    args = ["ceiling", "se2b", "--plans", "2", "--profile", "original", "--json", str(out)]
    assert main(args) == 0
    text = capsys.readouterr().out
    assert "random-plan density" in text and "original profile" in text
    d = json.loads(out.read_text())
    assert d["profile"] == "original" and d["plans_per_condition"] == 2
    assert d["conditions"][0]["plans"] == 2


def test_cli_rejects_bad_input(capsys):
    with pytest.raises(SystemExit) as e:  # refused by the option's type (issue 25)
        main(["ceiling", "se2b", "--plans", "0"])
    assert e.value.code == 2
    assert "--plans" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["ceiling", "se9"])
