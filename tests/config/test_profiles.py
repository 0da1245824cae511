"""Profiles and switches (D17): the registry, the resolution of a profile into switch values,
one switch set alone in every form, and the errors."""

from __future__ import annotations

import pytest

from ilgm.config import ConfigError, SimulationConfig, load_config
from ilgm.config.profiles import MUJOCO_SWITCHES, PROFILES, SWITCHES, profile_switches, switch_names

# Issue 14's eleven switches a-k (c has a sub-switch) and ours (l), by name.
ISSUE_14 = {
    "contactModel": "a",
    "palmModel": "b",
    "costModel": "c",
    "forceSearch": "c",
    "enclosureModel": "d",
    "viaMiss": "e",
    "hpLearning": "f",
    "contactRepeats": "g",
    "testChoice": "h",
    "hpRanges": "i",
    "se4Coding": "j",
    "rewardForm": "k",
    "transportContact": "l",  # ours: the simulator's REACH1 ignores the object
    "collisionModel": "m",  # ours: the simulator's reflex keeps a step into the object
    "wristTiming": "n",  # ours: the simulator's wrist turns when the approach starts
    "handModel": "o",  # ours: the simulator's hand geometry (fanned fingers)
    "palmDistance": "p",  # ours: the simulator's palm distance (through the object's centre)
    "reachModel": "q",  # ours: the simulator's REACH1 and REACH2
    "contactFace": "r",  # ours: a crossing line's face gives the contact's point and normal
    "successModel": "s",  # issue 23: the grasp held in MuJoCo as the success
    "hpUpdate": "t",  # issue 23: H once per reach with its largest reward (Kol3.16)
    "layerActivation": "u",  # issue 31: eq. 7 or footnote 1's softmax
    "rewardAggregate": "v",  # issue 31: eq. 16's sum or the mean of the rewards
    "physicsTest": "w",  # issue 29: the lift test, the six-direction grip test, or both
    "exploration": "x",  # issue 31: training's Randomness as the table's, or capped
}


def test_registry_has_every_switch_of_issue_14():
    assert {s.name: s.item for s in SWITCHES} == ISSUE_14
    assert sorted({s.item for s in SWITCHES}) == list("abcdefghijklmnopqrstuvwx")
    for s in SWITCHES:
        assert s.doc and len(s.doc.splitlines()) == 1, s.name
        if s.kind == "choice":
            assert s.paper in s.choices and s.original in s.choices, s.name
    # The learner- and session-side switches act; the mechanics ones are carried only.
    acting = {s.name for s in SWITCHES if s.implemented}
    assert acting == {
        "viaMiss",
        "hpLearning",
        "contactRepeats",
        "testChoice",
        "hpRanges",
        "se4Coding",
        "rewardForm",
        "costModel",
        "enclosureModel",
        "contactModel",
        "palmModel",
        "transportContact",
        "collisionModel",
        "wristTiming",
        "handModel",
        "palmDistance",
        "reachModel",
        "contactFace",
        "successModel",
        "hpUpdate",
        "layerActivation",
        "rewardAggregate",
        "physicsTest",
        "exploration",
    }


def test_paper_is_the_default_and_sets_every_switch():
    cfg = load_config("se1b")
    assert cfg.profile == "paper" and PROFILES == ("paper", "original", "hybrid", "mujoco")
    assert cfg.switches == profile_switches("paper")
    assert list(cfg.switches) == list(switch_names())
    assert SimulationConfig().switches == profile_switches("paper")


def test_mujoco_profile_is_paper_with_physics_as_the_success():
    cfg = load_config("se4", {"profile": "mujoco"})
    assert cfg.switches == profile_switches("mujoco")
    paper = profile_switches("paper")
    apart = {k: v for k, v in cfg.switches.items() if paper[k] != v}
    # the physics success, judged as a grip that is also lifted (issue 29), and the learner
    # chosen by the tuning's rule (issue 31): exactly what MUJOCO_SWITCHES says
    assert apart == MUJOCO_SWITCHES
    assert {"successModel": "physics", "physicsTest": "both"}.items() <= apart.items()
    assert cfg.switches_off_profile() == {}
    assert load_config("se4", {"profile": "mujoco", "successModel": "paper"}).successModel == (
        "criterion"
    )


def test_a_number_tag_takes_its_profiles_value_unless_set(monkeypatch):
    import ilgm.config.profiles as profiles

    assert load_config("se4").softmaxTemperature == 1.0
    monkeypatch.setitem(profiles.PROFILE_NUMBERS, "mujoco", {"softmaxTemperature": 0.25})
    assert load_config("se4", {"profile": "mujoco"}).softmaxTemperature == 0.25
    assert load_config("se4", {"profile": "paper"}).softmaxTemperature == 1.0
    both = {"profile": "mujoco", "softmaxTemperature": "2"}
    assert load_config("se4", both).softmaxTemperature == 2.0  # --set wins


def test_original_profile_sets_every_switch():
    cfg = load_config("se4", {"profile": "original"})
    assert cfg.switches == profile_switches("original")
    assert cfg.gridRAD == 1300.0  # the simulator's SE4 grid radius follows se4Coding
    assert load_config("se4").gridRAD == 1100.0
    assert cfg.switches_off_profile() == {}


def test_hybrid_profile_is_paper_with_the_simulators_cost_and_learner():
    cfg = load_config("se4", {"profile": "hybrid"})
    original, paper = profile_switches("original"), profile_switches("paper")
    from_original = {k for k, v in cfg.switches.items() if v == original[k] != paper[k]}
    assert from_original == {
        "costModel",
        "viaMiss",
        "hpLearning",
        "contactRepeats",
        "testChoice",
        "se4Coding",
    }
    assert all(cfg.switches[k] == paper[k] for k in paper if k not in from_original)
    assert cfg.gridRAD == 1300.0  # follows se4Coding = nearest, as in original
    assert cfg.switches_off_profile() == {}
    # A switch alone still wins over the profile.
    assert load_config("se4", {"profile": "hybrid", "costModel": "eq4"}).costModel == "eq4"


@pytest.mark.parametrize(
    "form",
    [
        ("res", "profile original\nhpLearning spread\n"),
        ("res", "profile original\nhpLearning paper\n"),
        ("toml", 'profile = "original"\nhpLearning = "spread"\n'),
        ("toml", 'profile = "original"\nhpLearning = "paper"\n'),
    ],
)
def test_a_switch_alone_in_a_file(tmp_path, form):
    kind, text = form
    p = tmp_path / f"c.{kind}"
    p.write_text("MAXBABBLE 10\n" + text if kind == "res" else "MAXBABBLE = 10\n" + text)
    cfg = load_config(p)
    assert cfg.hpLearning == "spread"
    assert cfg.testChoice == "fires"  # the rest from the profile
    assert cfg.switches_off_profile() == {"hpLearning": "spread"}


def test_a_switch_alone_as_an_override_any_order():
    # A switch given with the profile wins, whichever comes first in the mapping.
    for overrides in (
        {"profile": "original", "contactRepeats": "paper"},
        {"contactRepeats": "1", "profile": "original"},
    ):
        cfg = load_config("se2a", overrides)
        assert cfg.contactRepeats == 1 and cfg.viaMiss == "abort"
    cfg = load_config("se2a", {"contactRepeats": "original", "testChoice": "FIRES"})
    assert cfg.profile == "paper" and cfg.contactRepeats == 30 and cfg.testChoice == "fires"
    assert load_config("se2a", {"contactRepeats": 7}).contactRepeats == 7


def test_saved_config_follows_a_new_profile_but_keeps_explicit_switches():
    saved = SimulationConfig.from_toml_text(
        load_config("se4", {"testChoice": "fires"}).dumps_toml()
    )
    assert saved.profile == "paper" and saved.testChoice == "fires"
    moved = saved.with_overrides({"profile": "original"})
    assert moved.switches == profile_switches("original")  # testChoice was original already
    assert moved.gridRAD == 1300.0
    back = moved.with_overrides({"profile": "paper"})
    assert back.switches == profile_switches("paper") and back.gridRAD == 1100.0
    kept = saved.with_overrides({"hpLearning": "alone"}).with_overrides({"profile": "paper"})
    assert kept.hpLearning == "alone"
    # An explicit grid radius stays whatever the coding.
    assert load_config("se4", {"gridRAD": 1200, "profile": "original"}).gridRAD == 1200.0


def test_round_trip_of_switches(tmp_path):
    cfg = load_config("se3b", {"profile": "original", "hpRanges": "full", "contactRepeats": 12})
    assert SimulationConfig.from_toml(cfg.to_toml(tmp_path)) == cfg
    assert SimulationConfig.from_res(cfg.to_res(tmp_path)) == cfg


def test_unknown_switch_and_bad_values_name_their_source(tmp_path):
    with pytest.raises(ConfigError) as e:
        load_config("se1b", {"hpLearnin": "alone"}, override_source="--set")
    assert str(e.value).startswith("--set: unknown tag 'hpLearnin'; did you mean 'hpLearning'")
    with pytest.raises(ConfigError) as e:
        load_config("se1b", {"hpLearning": "sometimes"}, override_source="--set")
    msg = str(e.value)
    assert msg.startswith("--set: hpLearning = sometimes is not one of spread, alone")
    assert "paper, original" in msg and e.value.tag == "hpLearning"
    with pytest.raises(ConfigError, match=r"^--set: contactRepeats = 0 must be >= 1"):
        load_config("se1b", {"contactRepeats": "0"}, override_source="--set")
    with pytest.raises(ConfigError, match=r"contactRepeats = often is not a number"):
        load_config("se1b", {"contactRepeats": "often"})
    p = tmp_path / "bad.res"
    p.write_text("MAXBABBLE 10\nprofile simulator\n")
    with pytest.raises(ConfigError) as e:
        load_config(p)
    assert (e.value.line, e.value.tag) == (2, "profile")
    assert "profile = simulator is not one of paper, original" in str(e.value)


def test_cli_profile_joins_the_overrides():
    from ilgm.cli import PROFILES as CLI_PROFILES
    from ilgm.config.profiles import profile_overrides
    from ilgm.sweep.cli import PROFILES as SWEEP_PROFILES

    assert CLI_PROFILES == SWEEP_PROFILES == PROFILES
    assert profile_overrides(None, {"eta": "1"}) == {"eta": "1"}
    both = profile_overrides("original", {"hpLearning": "paper"})
    assert load_config("se1b", both).switches_off_profile() == {"hpLearning": "spread"}
    with pytest.raises(ConfigError, match="^--profile: the profile is given twice"):
        profile_overrides("original", {"profile": "paper"})


def test_cli_run_reports_a_bad_switch(tmp_path, capsys):
    from ilgm.cli import main

    rc = main(["run", "se1b", "--out", str(tmp_path / "r"), "--set", "viaMiss=never"])
    assert rc == 2
    err = capsys.readouterr().err
    assert "--set: viaMiss = never is not one of continue, abort" in err
    assert not (tmp_path / "r").exists()
