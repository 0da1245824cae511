"""Under successModel physics, a rendered grasp is titled and chosen by MuJoCo's verdict, not
the criterion's E_min (issue 23: Fig. 4's captions named E_min under `mujoco`)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from ilgm.physics_engine.judge import PhysicalOutcome
from ilgm.reproduce.base import describe_trial
from ilgm.reproduce.data import TestData
from ilgm.reproduce.se1b import _by_e_min


def _ev(physics):
    return SimpleNamespace(
        success=True,
        grasp_class="power",
        contacts=[SimpleNamespace(segment="palm"), SimpleNamespace(segment="index_distal")],
        lockman=False,
        error=SimpleNamespace(value=2.5, evaluable=True),
        physics=physics,
    )


def _test(**cols):
    base = {"h_azimuth": np.array([10.0, 20.0]), "h_elevation": np.array([-5.0, 5.0])}
    return TestData("test", {**base, **cols})


def test_a_held_grasp_is_titled_by_its_slip_and_the_criterion_stays_beside():
    held = PhysicalOutcome(True, True, True, 0.001, 0.0023, 0.0, 0.0, 0.46)
    title = describe_trial(_ev(held), _test(), 0)
    assert "\nheld in MuJoCo, slip 2.3 mm; E_min 2.50\n" in title
    dropped = PhysicalOutcome(True, False, False, 0.02, None, 0.0, 0.0, None)
    assert "not held in MuJoCo" in describe_trial(_ev(dropped), _test(), 0)
    assert "(power); E_min 2.50\napproach" in describe_trial(_ev(None), _test(), 0)  # as before


def test_the_best_grasp_is_the_least_slip_under_physics_the_lowest_e_min_otherwise():
    criterion = _test(E_min=np.array([0.5, 0.2]), slip_mm=np.array([np.nan, np.nan]))
    assert _by_e_min(criterion, [0, 1]) == [1, 0]
    physics = _test(E_min=np.array([0.5, 0.2]), slip_mm=np.array([0.4, 3.0]))
    assert _by_e_min(physics, [0, 1]) == [0, 1]
