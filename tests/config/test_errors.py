"""Bad files and bad values: each error names the file, the line and the tag."""

from __future__ import annotations

import dataclasses

import pytest

from ilgm.config import ConfigError, SimulationConfig, load_config


def _write(tmp_path, text, name="bad.res"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def test_misspelt_tag_names_file_line_tag_and_suggests(tmp_path):
    p = _write(tmp_path, "# a comment\nMAXBABBLE 100\ncostTreshold 0.8\n")
    with pytest.raises(ConfigError) as e:
        load_config(p)
    err = e.value
    assert (err.source, err.line, err.tag) == (str(p), 3, "costTreshold")
    msg = str(err)
    assert str(p) in msg and ":3:" in msg and "costTreshold" in msg
    assert "did you mean 'costThreshold'" in msg


def test_misspelt_tag_with_alias_still_suggests(tmp_path):
    p = _write(tmp_path, "negReinforcment (rs_{neg})\t-0.1\n")
    with pytest.raises(ConfigError, match=r"did you mean 'negReinforcement'"):
        load_config(p)


def test_unknown_tag_without_a_near_one(tmp_path):
    p = _write(tmp_path, "zzzz 1\n")
    with pytest.raises(ConfigError, match=r"unknown tag 'zzzz'$"):
        load_config(p)


def test_missing_value_names_the_tag(tmp_path):
    p = _write(tmp_path, "MAXBABBLE 100\npalmThreshold\n")
    with pytest.raises(ConfigError) as e:
        load_config(p)
    assert (e.value.line, e.value.tag) == (2, "palmThreshold")
    assert "palmThreshold has no value" in str(e.value)


def test_value_that_is_only_an_alias_or_equation_number_is_missing(tmp_path):
    p = _write(tmp_path, "costThreshold ($E_{threshold}$)\t(29)\n")
    with pytest.raises(ConfigError, match="costThreshold has no value"):
        load_config(p)


@pytest.mark.parametrize(
    "line",
    ["hand_locMER_code_len -7", "hand_rotBANK_code_len -1", "vf_code_len 0"],
)
def test_negative_or_zero_layer_size(tmp_path, line):
    p = _write(tmp_path, line + "\n")
    with pytest.raises(ConfigError, match=r"must be >= 1") as e:
        load_config(p)
    assert e.value.line == 1 and e.value.tag == line.split()[0]


def test_fractional_layer_size(tmp_path):
    p = _write(tmp_path, "hand_locMER_code_len 7.5\n")
    with pytest.raises(ConfigError, match="must be a whole number"):
        load_config(p)
    assert SimulationConfig.from_res_text("hand_locMER_code_len 8.0").hand_locMER_code_len == 8


def test_randomness_out_of_range(tmp_path):
    p = _write(tmp_path, "\n\nRandomness (α)\t1.5\n")
    with pytest.raises(ConfigError) as e:
        load_config(p)
    assert e.value.line == 3 and e.value.tag == "Randomness"
    assert "Randomness = 1.5 is outside [0, 1]" in str(e.value)


@pytest.mark.parametrize(
    ("line", "text"),
    [
        ("costThreshold 0", "costThreshold = 0 must be > 0"),
        ("palmThreshold -5", "palmThreshold = -5 must be > 0"),
        ("negReinforcement 0.1", "negReinforcement = 0.1 is outside [-1000, 0]"),
        ("eta 0", "eta = 0 must be > 0"),
        ("MAXBABBLE 0", "MAXBABBLE = 0 must be >= 1"),
        ("seed -1", "seed = -1 must be >= 0"),
        ("Reach2Target PINKY0", "Reach2Target = PINKY0 is not one of INDEX0"),
        ("objectType torus", "objectType = torus is not one of sphere, cube, cylinder"),
        ("costThreshold abc", "costThreshold = abc is not a number"),
        ("costThreshold nan", "costThreshold = nan is not a finite number"),
        ("MAXBABBLE N/A", "MAXBABBLE cannot be N/A"),
        ("MAXREACH 1 2", "MAXREACH takes one value, got 2"),
        ("objectLocPAR 95", "objectLocPAR = 95 is outside [-90, 90]"),
        ("autoPalm maybe", "autoPalm = maybe must be on or off"),
    ],
)
def test_bad_values(line, text):
    with pytest.raises(ConfigError) as e:
        SimulationConfig.from_res_text(line, "f.res")
    assert text in str(e.value) and e.value.line == 1


def test_negreinforcement_zero_is_accepted_quietly(recwarn):
    assert SimulationConfig.from_res_text("negReinforcement 0").negReinforcement == 0
    assert SimulationConfig.from_res_text("negReinforcement -0.5").negReinforcement == -0.5
    assert not recwarn.list


def test_duplicate_tag(tmp_path):
    p = _write(tmp_path, "MAXREACH 5\nMAXROTATE 7\nMAXREACH 6\n")
    with pytest.raises(ConfigError) as e:
        load_config(p)
    assert (e.value.line, e.value.tag) == (3, "MAXREACH")
    assert "duplicate tag 'MAXREACH' (first set on line 1)" in str(e.value)


def test_duplicate_by_case_or_through_the_compound_tag():
    with pytest.raises(ConfigError, match="duplicate tag 'Randomness'"):
        SimulationConfig.from_res_text("Randomness 0.5\nrandomness 0.6\n")
    with pytest.raises(ConfigError, match="duplicate tag 'objectLocPAR'"):
        SimulationConfig.from_res_text("objectLocPAR 5\nobjectLoc PAR 1 MER 2 RAD 900\n")


def test_unbalanced_parenthesis():
    with pytest.raises(ConfigError, match="unbalanced"):
        SimulationConfig.from_res_text("eta (η 0.5")


def test_partial_na_rotation_layer_is_rejected():
    text = "hand_rotBANK_code_len N/A\nhand_rotPITCH_code_len 9\n"
    with pytest.raises(ConfigError, match="use 1 to collapse one dimension") as e:
        SimulationConfig.from_res_text(text, "f.res")
    assert e.value.line == 2  # where the last of the tags involved was set


def test_hand_position_layer_cannot_be_na():
    with pytest.raises(ConfigError, match="hand_locMER_code_len cannot be N/A"):
        SimulationConfig.from_res_text("hand_locMER_code_len N/A")


def test_auto_palm_with_a_rotation_layer_is_rejected():
    with pytest.raises(ConfigError, match="autoPalm = on needs the Wrist Rotation layer N/A"):
        SimulationConfig.from_res_text("autoPalm on")


def test_cross_rules():
    with pytest.raises(ConfigError, match="minTILT = 60 is greater than maxTILT = 30"):
        SimulationConfig.from_res_text("minTILT 60\nmaxTILT 30")
    with pytest.raises(ConfigError, match=r"objectTILT = 120 is outside \[minTILT, maxTILT\]"):
        SimulationConfig.from_res_text("objectTILT 0 120")
    with pytest.raises(ConfigError, match="hand_locRAD_min = 700 is greater than"):
        SimulationConfig.from_res_text("hand_locRAD_min 700")


def test_bad_compound_location():
    with pytest.raises(ConfigError, match="objectLoc takes PAR MER RAD"):
        SimulationConfig.from_res_text("objectLoc 1 2")
    with pytest.raises(ConfigError, match="objectLoc takes PAR MER RAD"):
        SimulationConfig.from_res_text("objectLoc PAR 1 PAR 2 RAD 900")
    with pytest.raises(ConfigError, match="objectLocRAD = -3 must be > 0"):
        SimulationConfig.from_res_text("objectLoc PAR 1 MER 2 RAD -3")


def test_constructor_and_replace_validate():
    with pytest.raises(ConfigError, match=r"SimulationConfig: Randomness = 1.5 is outside"):
        SimulationConfig(Randomness=1.5)
    with pytest.raises(ConfigError, match="must be >= 1"):
        dataclasses.replace(SimulationConfig(), hand_locPAR_code_len=-2)
    with pytest.raises(ConfigError, match="MAXBABBLE must be a number"):
        SimulationConfig(MAXBABBLE=True)


def test_missing_file_and_unknown_name(tmp_path):
    with pytest.raises(ConfigError, match="cannot read"):
        load_config(tmp_path / "nothing.res")
    with pytest.raises(ConfigError, match="did you mean 'se4'"):
        load_config("sE44")


def test_errors_are_value_errors():
    assert issubclass(ConfigError, ValueError)
