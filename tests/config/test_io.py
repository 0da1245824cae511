"""Reading details, TOML, overrides, writing and round trips."""

from __future__ import annotations

import os

import pytest

from ilgm.config import (
    ConfigError,
    SimulationConfig,
    list_shipped,
    load_config,
    parse_set_options,
    spherical_to_offset,
    tag_names,
)
from ilgm.config.schema import TAGS


def test_comments_blank_lines_and_separators():
    text = (
        "\ufeff# header\n"
        "\n"
        "MAXREACH   3   # spaces\n"
        "MAXROTATE\t4\t// a C++ comment\n"
        "  MAXBABBLE = 50\n"
        "   \t  \n"
        "// a whole-line comment\n"
    )
    cfg = SimulationConfig.from_res_text(text)
    assert (cfg.MAXREACH, cfg.MAXROTATE, cfg.MAXBABBLE) == (3, 4, 50)


def test_case_insensitive_tags_and_values():
    cfg = SimulationConfig.from_res_text("maxbabble 20\nreach2target middle2\nOBJECTTYPE Dowel\n")
    assert cfg.MAXBABBLE == 20 and cfg.Reach2Target == "MIDDLE2"
    assert cfg.objectType == "cylinder" and cfg.objectSize == 100  # size follows the type


def test_na_spellings():
    cfg = SimulationConfig.from_res_text("MAXREACH n/a\nMAXROTATE N/A")
    assert cfg.MAXREACH is None and cfg.MAXROTATE is None


def test_se1a_has_no_rotation_layer_and_auto_palm():
    cfg = load_config("se1a")
    assert cfg.rot_shape is None and cfg.autoPalm is True
    assert cfg.hand_rotBANK_code_len is None
    # giving it a rotation layer turns the automatic palm orientation off
    with_rot = load_config(
        "se1a",
        {"hand_rotBANK_code_len": 9, "hand_rotPITCH_code_len": 9, "hand_rotHEADING_code_len": 1},
    )
    assert with_rot.rot_shape == (9, 9, 1) and with_rot.autoPalm is False
    # and taking it away from SE1b turns it on
    no_rot = load_config("se1b", dict.fromkeys(["hand_rotBANK_code_len",
                                               "hand_rotPITCH_code_len",
                                               "hand_rotHEADING_code_len"], "N/A"))  # fmt: skip
    assert no_rot.autoPalm is True
    # an explicit off with no rotation layer: the wrist stays put (an ablation)
    assert load_config("se1a", {"autoPalm": "off"}).autoPalm is False


def test_object_location_forms():
    a = SimulationConfig.from_res_text("objectLoc PAR 10 MER -5 RAD 900")
    b = SimulationConfig.from_res_text("objectLoc\tRAD 900\tpar 10\tMER -5")
    c = SimulationConfig.from_res_text("objectLoc 10 -5 900")
    d = SimulationConfig.from_res_text("objectLocPAR 10\nobjectLocMER -5\nobjectLocRAD 900")
    assert a == b == c == d and a.object_location == (10, -5, 900)
    assert load_config("se1a", {"objectLoc": (-45, -35, 1100)}).object_location == (-45, -35, 1100)
    assert load_config("se1a", {"objectLoc": "PAR -45 MER -35 RAD 1100"}) == load_config(
        "se1a_left"
    )


def test_spherical_convention():
    x, y, z = spherical_to_offset(0, 0, 1000)
    assert (x, y, z) == pytest.approx((0, 0, 1000))  # straight ahead
    x, y, z = spherical_to_offset(0, 90, 1000)
    assert (x, y, z) == pytest.approx((1000, 0, 0))  # to the right
    x, y, z = spherical_to_offset(90, 0, 1000)
    assert (x, y, z) == pytest.approx((0, 1000, 0))  # up
    x, y, z = load_config("se1a_left").object_offset_from_shoulder()
    assert x < 0 and y < 0 and z > 0  # low on the left, in front


def test_tilt_list_forms():
    for text in ("objectTILT 0 45 90", "objectTILT 0, 45, 90", "objectTILT [0,45,90]"):
        assert SimulationConfig.from_res_text(text).objectTILT == (0.0, 45.0, 90.0)
    assert SimulationConfig(objectTILT=[0, 90]).objectTILT == (0.0, 90.0)
    assert SimulationConfig(objectTILT=45).objectTILT == (45.0,)


def test_types_are_coerced():
    cfg = SimulationConfig.from_res_text("palmThreshold 150\nRandomness 1\nMAXBABBLE 1e3")
    assert type(cfg.palmThreshold) is float and type(cfg.Randomness) is float
    assert cfg.MAXBABBLE == 1000 and type(cfg.MAXBABBLE) is int


@pytest.mark.parametrize("name", ["se1a", "se1b", "se2", "se3", "se4", "se2b", "se3b"])
def test_toml_round_trip(tmp_path, name):
    cfg = load_config(name)
    path = cfg.to_toml(tmp_path / "c.toml")
    assert SimulationConfig.from_toml(path) == cfg
    assert load_config(path) == cfg
    assert '= "N/A"' in path.read_text() or cfg.rot_shape is not None


@pytest.mark.parametrize("name", ["se1a", "se1b", "se2", "se3", "se4"])
def test_res_round_trip(tmp_path, name):
    cfg = load_config(name)
    path = cfg.to_res(tmp_path / "c.res")
    assert SimulationConfig.from_res(path) == cfg
    assert load_config(path) == cfg


def test_round_trip_of_awkward_values(tmp_path):
    cfg = SimulationConfig(
        Randomness=0.1 + 0.2, sigma2=1e-7, eta=1 / 3, objectTILT=(0.1, 33.333333333333336),
        seed=2**40, minTILT=-0.0,
    )  # fmt: skip
    assert SimulationConfig.from_toml(cfg.to_toml(tmp_path / "a.toml")) == cfg
    assert SimulationConfig.from_res(cfg.to_res(tmp_path / "a.res")) == cfg


def test_save_into_a_run_folder(tmp_path):
    cfg = load_config("se3b", {"seed": 7})
    path = cfg.to_toml(tmp_path)
    assert path == tmp_path / "config.toml"
    assert load_config(path) == cfg and load_config(path).seed == 7


def test_toml_reading():
    text = (
        'MAXREACH = "N/A"\n'
        "MAXROTATE = 3\n"
        'Reach2Target = "thumb2"\n'
        "objectTILT = [0, 45]\n"
        "objectLoc = { PAR = 5, MER = 10, RAD = 1000 }\n"
        "autoPalm = false\n"
        "palmThreshold = 120\n"
    )
    cfg = SimulationConfig.from_toml_text(text)
    assert cfg.MAXREACH is None and cfg.MAXROTATE == 3 and cfg.Reach2Target == "THUMB2"
    assert cfg.objectTILT == (0, 45) and cfg.object_location == (5, 10, 1000)
    assert cfg.palmThreshold == 120.0


def test_toml_errors_name_file_line_tag(tmp_path):
    p = tmp_path / "c.toml"
    p.write_text("MAXREACH = 2\n\ncostTreshold = 0.8\n")
    with pytest.raises(ConfigError) as e:
        load_config(p)
    assert (e.value.source, e.value.line, e.value.tag) == (str(p), 3, "costTreshold")
    assert "did you mean 'costThreshold'" in str(e.value)
    p.write_text("MAXREACH = 2\nRandomness = 1.5\n")
    with pytest.raises(ConfigError, match=r":2: Randomness = 1.5 is outside \[0, 1\]"):
        load_config(p)
    p.write_text("MAXREACH = 2\nRandomness = \n")
    with pytest.raises(ConfigError, match=r"c.toml:2: not valid TOML"):
        load_config(p)
    p.write_text("[section]\nMAXREACH = 2\n")
    with pytest.raises(ConfigError, match="unknown tag 'section'"):
        load_config(p)
    p.write_text("MAXREACH = true\n")
    with pytest.raises(ConfigError, match="MAXREACH must be a number"):
        load_config(p)
    p.write_text('MAXBABBLE = "N/A"\n')
    with pytest.raises(ConfigError, match="MAXBABBLE cannot be N/A"):
        load_config(p)


def test_overrides():
    cfg = load_config("se2", {"table": "above", "Randomness": "0.5", "seed": 3})
    assert (cfg.table, cfg.Randomness, cfg.seed) == ("above", 0.5, 3)
    assert cfg.MAXBABBLE == 45000  # the rest from the file


def test_override_errors_name_their_source():
    with pytest.raises(ConfigError) as e:
        load_config("se2", {"Randomness": 1.5}, override_source="override --set")
    assert str(e.value) == "override --set: Randomness = 1.5 is outside [0, 1]"
    assert e.value.line is None and e.value.tag == "Randomness"
    with pytest.raises(ConfigError, match=r"^override: unknown tag 'costTreshold'; did you mean"):
        load_config("se2", {"costTreshold": 0.8})
    with pytest.raises(ConfigError, match="^override: .*use 1 to collapse"):
        load_config("se2", {"hand_rotBANK_code_len": "N/A"})
    with pytest.raises(ConfigError, match="tag 'objectLocPAR' given twice"):
        load_config("se2", {"objectLoc": (1, 2, 900), "objectLocPAR": 3})


def test_cross_error_placed_where_last_set(tmp_path):
    p = tmp_path / "f.res"
    p.write_text("minTILT 10\nmaxTILT 80\n")
    with pytest.raises(ConfigError) as e:
        load_config(p, {"maxTILT": 5})
    assert e.value.source == "override" and e.value.tag == "maxTILT"
    with pytest.raises(ConfigError) as e:
        load_config(p, {"minTILT": 85})
    assert e.value.source == "override" and e.value.tag == "minTILT"


def test_set_options():
    opts = parse_set_options(["Randomness=0.9", "objectTILT = 0 45 90", "MAXREACH=N/A"])
    assert opts == {"Randomness": "0.9", "objectTILT": "0 45 90", "MAXREACH": "N/A"}
    cfg = load_config("se3", opts, override_source="override --set")
    assert cfg.Randomness == 0.9 and cfg.MAXREACH is None
    with pytest.raises(ConfigError, match="^override --set: 'Randomness' is not TAG=VALUE"):
        parse_set_options(["Randomness"])


def test_with_overrides_and_automatic_values():
    se1b = load_config("se1b")
    cube = se1b.with_overrides({"objectType": "cube"})
    assert cube.objectSize == 66  # the size followed the type: it was the sphere's default
    big = se1b.with_overrides({"objectSize": 200}).with_overrides({"objectType": "cube"})
    assert big.objectSize == 200  # an explicit size stays
    assert se1b.with_overrides({}) == se1b
    # a saved config overridden likewise
    assert (
        SimulationConfig.from_toml_text(se1b.dumps_toml())
        .with_overrides({"objectType": "cube"})
        .objectSize
        == 66
    )
    with pytest.raises(ConfigError, match="^x: Randomness"):
        se1b.with_overrides({"Randomness": -1}, source="x")


def test_from_dict():
    cfg = SimulationConfig.from_dict({"maxbabble": 5, "objectLoc": [0, 0, 800]})
    assert cfg.MAXBABBLE == 5 and cfg.objectLocRAD == 800
    assert SimulationConfig.from_dict(SimulationConfig().to_dict()) == SimulationConfig()


def test_loading_has_no_side_effects(tmp_path, monkeypatch):
    p = tmp_path / "f.res"
    p.write_text("MAXREACH 2\n")
    monkeypatch.chdir(tmp_path)
    before = sorted(os.listdir(tmp_path))
    for name in [*list_shipped(), str(p), "se2b"]:
        load_config(name)
    with pytest.raises(ConfigError):
        load_config(p, {"Randomness": 5})
    assert sorted(os.listdir(tmp_path)) == before
    assert p.read_text() == "MAXREACH 2\n"


def test_every_tag_has_a_field_and_a_doc_entry():
    from dataclasses import fields
    from pathlib import Path

    assert [f.name for f in fields(SimulationConfig)] == list(TAGS)
    for f in fields(SimulationConfig):
        assert f.default == TAGS[f.name].default, f.name
    doc = Path(__file__).resolve().parents[2] / "docs" / "resource-files.md"
    if doc.is_file():
        text = doc.read_text(encoding="utf-8")
        for name in tag_names():
            assert f"`{name}`" in text, name


def test_invented_tags_are_marked():
    ours = set(tag_names("ours"))
    assert {"sigma2", "seed", "objectType", "table", "autoPalm", "gridPARmin"} <= ours
    assert not ours & {"MAXREACH", "costThreshold", "Randomness", "eta", "minTILT"}
