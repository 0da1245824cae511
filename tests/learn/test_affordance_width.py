"""The Affordance layer's code width (affordanceSigma2, issue 31): exp(-d / (2 sigma^2))
over unsquared index distances d (D5); the default is the constant the codes had."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ilgm.config import load_config
from ilgm.experiments.conditions import training_conditions
from ilgm.learn.affordance import AFFORDANCE_SIGMA2


def _node(cfg, k=45):
    return training_conditions(cfg)[k].affordance.reshape(10, 10)


def test_the_default_is_the_codes_constant():
    assert load_config("se4").affordanceSigma2 == AFFORDANCE_SIGMA2 == 0.5
    assert np.array_equal(_node(load_config("se4")), _node(load_config("se4", {})))


@pytest.mark.parametrize("s2", [0.5, 2.0])
def test_the_location_code_at_a_node_has_the_width_asked(s2):
    a = _node(load_config("se4", {"affordanceSigma2": str(s2)}))
    i, j = np.unravel_index(np.argmax(a), a.shape)
    assert a[i, j] == pytest.approx(1.0)
    assert a[i + 1, j] == pytest.approx(math.exp(-1 / (2 * s2)))  # one unit away
    # diagonal: d = sqrt(2), unsquared (D5, as eq. 9 reads delta)
    assert a[i + 1, j + 1] == pytest.approx(math.exp(-math.sqrt(2) / (2 * s2)))


def test_the_tilt_code_follows_it_too():
    narrow = training_conditions(load_config("se3b"))[0].affordance
    wide = training_conditions(load_config("se3b", {"affordanceSigma2": "2"}))[0].affordance
    assert np.argmax(narrow) == np.argmax(wide) and wide.sum() > narrow.sum()
