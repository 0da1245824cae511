"""The paper's own Appendix 3 text, parsed as printed, and the shipped resource files.

The PAPER_* blocks are copied verbatim from the paper's text (tabs, trailing tabs, equation
numbers, LaTeX-like aliases and all); a test checks them against the paper where it is at
hand.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from ilgm.config import SUBEXPERIMENTS, SimulationConfig, list_shipped, load_config
from ilgm.config.formats import parse_res

# fmt: off
PAPER_SE1A = (
    "hand_rotBANK_code_len\tN/A\n"
    "hand_rotPITCH_code_len\tN/A\n"
    "hand_rotHEADING_code_len\tN/A\n"
    "hand_locMER_code_len\t10\n"
    "hand_locPAR_code_len\t10\n"
    "hand_locRAD_code_len\t10\n"
    "MAXREACH\tN/A\n"
    "MAXROTATE\tN/A\n"
    "MAXBABBLE\t1000\n"
    "Reach2Target\tINDEX0\n"
    "costThreshold ($E_{threshold}$)\t0.75\n"
    "palmThreshold\t125\n"
    "negReinforcement (rs_{neg})\t-0.1\n"
    "Randomness (α)\t0.85\n"
)

PAPER_SE2 = (
    "hand_rotBANK_code_len\t9\n"
    "hand_rotPITCH_code_len\t9\n"
    "hand_rotHEADING_code_len\t1\n"
    "hand_locMER_code_len\t7\n"
    "hand_locPAR_code_len\t7\n"
    "hand_locRAD_code_len\t1\n"
    "MAXREACH\t1\n"
    "MAXROTATE\t7\n"
    "MAXBABBLE\t45000\n"
    "Reach2Target\tINDEX2\n"
    "costThreshold ($E_{threshold}$)\t0.80\n"
    "palmThreshold\t150\n"
    "negReinforcement (rs_{neg})\t-0.05\n"
    "Randomness (α)\t1\n"
)

PAPER_SE1B = (
    "hand_rotBANK_code_len\t11\n"
    "hand_rotPITCH_code_len\t11\n"
    "hand_rotHEADING_code_len\t6\n"
    "hand_locMER_code_len\t6\n"
    "hand_locPAR_code_len\t6\n"
    "hand_locRAD_code_len\t1\n"
    "MAXREACH\tN/A\n"
    "MAXROTATE\t55\n"
    "MAXBABBLE\t10000\n"
    "Reach2Target\tINDEX0\n"
    "costThreshold ($E_{threshold}$)\t0.75\n"
    "palmThreshold\t125\n"
    "negReinforcement (rs_{neg})\t-0.1\n"
    "Randomness (α)\t0.95\n"
)

PAPER_SE3 = (
    "hand_rotBANK_code_len\t12\n"
    "hand_rotPITCH_code_len\t7\n"
    "hand_rotHEADING_code_len\t1\n"
    "hand_locMER_code_len\t5\n"
    "hand_locPAR_code_len\t5\n"
    "hand_locRAD_code_len\t5\n"
    "MAXREACH\t1\n"
    "MAXROTATE\t25\n"
    "MAXBABBLE\t20000\n"
    "Reach2Target\tMIDDLE0\n"
    "costThreshold ($E_{threshold}$)\t0.85\n"
    "palmThreshold\t150\n"
    "negReinforcement (rs_{neg})\t-0.1\n"
    "Randomness (α)\t0.95\n"
)

PAPER_SE4 = (
    "hand_rotBANK_code_len\t10\n"
    "hand_rotPITCH_code_len\t7\n"
    "hand_rotHEADING_code_len\t5\n"
    "hand_locMER_code_len\t10\n"
    "hand_locPAR_code_len\t10\n"
    "hand_locRAD_code_len\t1\n"
    "MAXREACH\t10\n"
    "MAXROTATE\t30\n"
    "MAXBABBLE\t10000\n"
    "Reach2Target\tMIDDLE0\n"
    "costThreshold ($E_{threshold}$)\t0.75\n"
    "palmThreshold\t128\n"
    "negReinforcement (rs_{neg})\t-0.1\n"
    "Randomness (α)\t1.0\n"
)

PAPER_EQ28 = (
    "MAXREACH\t5\t\n"
    "MAXROTATE\t7\t\n"
    "MAXBABBLE\t10000\t(28)\n"
    "weightSave\t4500\t\n"
    "Reach2Target\tINDEX1\t\n"
)

PAPER_EQ29 = (
    "costThreshold\t0.8\t\n"
    "palmThreshold\t150\t(29)\n"
    "negReinforcement\t-0.05\t\n"
)

PAPER_EQ24_27 = (
    "$$\\begin{aligned} \\text{minTILT} & 0 \\\\ \\text{maxTILT} & 90 \\end{aligned} \\quad (24)$$\n"  # noqa: E501
    "$$\\text{eta} (\\eta) 0.5 \\quad (25)$$\n"
    "$$\\begin{aligned} \\text{hand_rotBANK_code_len} & 9 \\\\ \\text{hand_rotPITCH_code_len} & 9 \\\\ \\text{hand_rotHEADING_code_len} & 1 \\end{aligned} \\quad (26)$$\n"  # noqa: E501
    "$$\\begin{aligned} \\text{hand_locMER_code_len} & 7 \\\\ \\text{hand_locPAR_code_len} & 7 \\\\ \\text{hand_locRAD_code_len} & 1 \\end{aligned} \\quad (27)$$\n"  # noqa: E501
)
# fmt: on

TABLES = {
    "se1a": PAPER_SE1A,
    "se1b": PAPER_SE1B,
    "se2": PAPER_SE2,
    "se3": PAPER_SE3,
    "se4": PAPER_SE4,
}

_PAPER = "paper/ilgm-oztop-bradley-arbib-2004.txt"


def _paper_text() -> str | None:
    here = Path(__file__).resolve()
    for root in (here.parents[2] / "shared", Path("/work/shared")):
        if (root / _PAPER).is_file():
            return (root / _PAPER).read_text(encoding="utf-8")
    return None


@pytest.mark.parametrize("block", [*TABLES.values(), PAPER_EQ28, PAPER_EQ29, PAPER_EQ24_27])
def test_blocks_are_verbatim_from_the_paper(block):
    text = _paper_text()
    if text is None:
        pytest.skip("the paper's text is not at hand")
    # SE3's table is split by a page break in the paper: check each line.
    for line in block.splitlines():
        assert line in text.splitlines(), line


@pytest.mark.parametrize("name", sorted(TABLES))
def test_paper_table_parses_as_printed(name):
    cfg = SimulationConfig.from_res_text(TABLES[name], f"paper SE {name}")
    assert isinstance(cfg, SimulationConfig)


def test_se1a_table_values():
    cfg = SimulationConfig.from_res_text(PAPER_SE1A)
    assert cfg.rot_shape is None and not cfg.has_rot_layer
    assert cfg.autoPalm is True  # N/A rot layer: the automatic palm orientation drives
    assert cfg.loc_shape == (10, 10, 10)  # the table, not the text's 11 x 11 x 7 (D6)
    assert cfg.MAXREACH is None and cfg.MAXROTATE is None
    assert (cfg.max_reach, cfg.max_rotate) == (1, 1)
    assert cfg.MAXBABBLE == 1000 and cfg.Reach2Target == "INDEX0"
    assert (cfg.reach_finger, cfg.reach_joint) == ("INDEX", 0)
    assert cfg.costThreshold == 0.75 and cfg.palmThreshold == 125
    assert cfg.negReinforcement == -0.1 and cfg.Randomness == 0.85


def test_other_table_values():
    se1b = SimulationConfig.from_res_text(PAPER_SE1B)
    assert se1b.rot_shape == (11, 11, 6) and se1b.loc_shape == (6, 6, 1)
    assert se1b.MAXREACH is None and se1b.MAXROTATE == 55 and se1b.autoPalm is False
    se2 = SimulationConfig.from_res_text(PAPER_SE2)
    assert se2.rot_shape == (9, 9, 1) and se2.loc_shape == (7, 7, 1)
    assert (se2.MAXREACH, se2.MAXROTATE, se2.MAXBABBLE) == (1, 7, 45000)
    assert se2.Reach2Target == "INDEX2" and se2.costThreshold == 0.8 and se2.Randomness == 1.0
    se3 = SimulationConfig.from_res_text(PAPER_SE3)
    assert se3.rot_shape == (12, 7, 1) and se3.loc_shape == (5, 5, 5)
    assert (se3.MAXREACH, se3.MAXROTATE, se3.MAXBABBLE) == (1, 25, 20000)
    assert se3.Reach2Target == "MIDDLE0" and se3.costThreshold == 0.85
    se4 = SimulationConfig.from_res_text(PAPER_SE4)
    assert se4.rot_shape == (10, 7, 5) and se4.loc_shape == (10, 10, 1)
    assert (se4.MAXREACH, se4.MAXROTATE, se4.MAXBABBLE) == (10, 30, 10000)
    assert se4.palmThreshold == 128 and se4.Randomness == 1.0


def test_eq28_block_with_trailing_tabs_and_equation_number():
    cfg = SimulationConfig.from_res_text(PAPER_EQ28)
    assert (cfg.MAXREACH, cfg.MAXROTATE, cfg.MAXBABBLE, cfg.weightSave) == (5, 7, 10000, 4500)
    assert cfg.Reach2Target == "INDEX1"


def test_eq29_block():
    cfg = SimulationConfig.from_res_text(PAPER_EQ29)
    assert (cfg.costThreshold, cfg.palmThreshold, cfg.negReinforcement) == (0.8, 150, -0.05)


def test_latex_rendered_equations_24_to_27():
    entries = parse_res(PAPER_EQ24_27, "eqs")
    assert set(entries) == {
        "minTILT", "maxTILT", "eta",
        "hand_rotBANK_code_len", "hand_rotPITCH_code_len", "hand_rotHEADING_code_len",
        "hand_locMER_code_len", "hand_locPAR_code_len", "hand_locRAD_code_len",
    }  # fmt: skip
    cfg = SimulationConfig.from_res_text(PAPER_EQ24_27)
    assert (cfg.minTILT, cfg.maxTILT, cfg.eta) == (0, 90, 0.5)
    assert cfg.rot_shape == (9, 9, 1) and cfg.loc_shape == (7, 7, 1)
    assert entries["maxTILT"].line == 1 and entries["eta"].line == 2


def test_eta_line_as_quoted_in_the_text():
    assert SimulationConfig.from_res_text("eta (η) 0.5").eta == 0.5
    assert SimulationConfig.from_res_text("eta (η)\t0.25").eta == 0.25


def test_defaults_are_the_appendix_3_examples():
    cfg = SimulationConfig()
    assert (cfg.minTILT, cfg.maxTILT, cfg.eta) == (0, 90, 0.5)  # eqs. 24, 25
    assert cfg.rot_shape == (9, 9, 1) and cfg.loc_shape == (7, 7, 1)  # eqs. 26, 27
    assert (cfg.MAXREACH, cfg.MAXROTATE, cfg.MAXBABBLE, cfg.weightSave) == (5, 7, 10000, 4500)
    assert cfg.Reach2Target == "INDEX1"  # eq. 28
    assert (cfg.costThreshold, cfg.palmThreshold, cfg.negReinforcement) == (0.8, 150, -0.05)
    assert cfg.vf_code_len == 10 and cfg.autoPalm is False
    # every one of the example blocks is exactly the defaults
    for block in (PAPER_EQ28, PAPER_EQ29, PAPER_EQ24_27):
        assert SimulationConfig.from_res_text(block) == cfg


def test_list_shipped():
    assert list_shipped() == ["se1a", "se1b", "se2", "se3", "se4"]


@pytest.mark.parametrize("name", ["se1a", "se1b", "se2", "se3", "se4"])
def test_shipped_file_loads_and_matches_the_paper_table(name):
    shipped = load_config(name)
    from_paper = SimulationConfig.from_res_text(TABLES[name])
    for tag in parse_res(TABLES[name], "paper"):
        assert getattr(shipped, tag) == getattr(from_paper, tag), tag
    assert load_config(f"{name}.res") == shipped
    assert load_config(name.upper()) == shipped


@pytest.mark.parametrize("name", sorted(SUBEXPERIMENTS))
def test_subexperiments_load(name):
    base, preset = SUBEXPERIMENTS[name]
    cfg = load_config(name)
    for tag, value in preset.items():
        assert getattr(cfg, tag) == value
    assert load_config(base, preset) == cfg


def test_shipped_scenes():
    se1a = load_config("se1a")
    assert se1a.object_location == (10, 0, 1200) and se1a.objectType == "sphere"
    assert load_config("se1a_left").object_location == (-45, -35, 1100)
    assert load_config("se1b").object_location == (-20, 0, 1100)
    assert (load_config("se2a").table, load_config("se2b").table) == ("below", "above")
    assert load_config("se2").objectType == "cube" and load_config("se2").objectSize == 66
    se3 = load_config("se3")
    assert se3.objectType == "cylinder" and se3.objectTILT == (0, 45, 90)
    assert (load_config("se3a").affordance, load_config("se3b").affordance) == ("tilt_off", "tilt")
    assert se3.affordance_size == 10
    se4 = load_config("se4")
    assert se4.affordance == "location" and se4.affordance_size == 100
    nodes = se4.grid_nodes()
    assert len(nodes) == 100 and nodes[0] == (-45, -45) and nodes[-1] == (45, 45)


def test_shipped_files_are_in_the_paper_format():
    # no '=' and no TOML: a TAG value per line, the paper's way
    from ilgm.config import shipped_path

    for name in list_shipped():
        for line in shipped_path(name).read_text(encoding="utf-8").splitlines():
            code = line.split("#")[0]
            assert "=" not in code, (name, line)
