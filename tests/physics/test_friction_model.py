"""The friction model as a tag (physicsFrictionModel, issue 29): each value reaches the
MuJoCo model it names, and the config's values are the physics' own."""

from __future__ import annotations

import pytest

from ilgm.config import load_config
from ilgm.config.schema import FRICTION_MODEL_NAMES
from ilgm.physics.mjcf import build_model
from ilgm.physics_engine.params import DEFAULT_PARAMS, FRICTION_MODELS, LiftParams
from ilgm.trial import EvaluationParams


def test_the_tag_offers_exactly_the_physics_models():
    assert tuple(FRICTION_MODELS) == FRICTION_MODEL_NAMES
    assert FRICTION_MODELS["elliptic10"] == {}  # the profile's: the defaults


@pytest.mark.parametrize(
    ("name", "cone", "impratio", "noslip", "timeconst"),
    [
        ("elliptic10", 1, 10.0, 0, 0.02),  # mjCONE_ELLIPTIC = 1
        ("mujoco", 0, 1.0, 0, 0.02),  # mjCONE_PYRAMIDAL = 0
        ("elliptic1", 1, 1.0, 0, 0.02),
        ("noslip", 1, 10.0, 10, 0.02),
        ("soft", 1, 10.0, 0, 0.05),
    ],
)
def test_each_value_reaches_the_model(name, cone, impratio, noslip, timeconst):
    cfg = load_config("se1b", {"profile": "mujoco", "physicsFrictionModel": name})
    p = EvaluationParams.from_config(cfg).physics
    m = build_model(None, p)
    assert (int(m.opt.cone), m.opt.impratio, m.opt.noslip_iterations) == (cone, impratio, noslip)
    # every body geom takes the default class's solref
    assert m.geom_solref[0, 0] == pytest.approx(timeconst)
    assert p.friction == DEFAULT_PARAMS.friction  # the other constants stay


def test_a_bad_cone_is_refused():
    with pytest.raises(ValueError, match="cone must be one of elliptic, pyramidal, got 'round'"):
        LiftParams(cone="round")
