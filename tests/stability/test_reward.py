"""Tests of the reward rs (paper eq. 5, DESIGN D9) and of evaluate_contacts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ilgm.stability import Evaluation, GraspError, evaluate_contacts, grasp_error, reward

PAPER = [(0.75, -0.1), (0.80, -0.05), (0.85, -0.1)]  # Appendix 3 (costThreshold, rs_neg)


def record(value: float, m: int = 3) -> GraspError:
    """A GraspError with the given E_min (all of it in the force term)."""
    return GraspError(
        value=value,
        force=value,
        torque=0.0,
        slip=0.0,
        forces=np.ones(m),
        n_contacts=m,
        evaluable=True,
    )


NOT_EVALUABLE = GraspError(
    value=math.inf,
    force=math.nan,
    torque=math.nan,
    slip=math.nan,
    forces=np.full(1, math.nan),
    n_contacts=1,
    evaluable=False,
    reason="fewer than two contacts (M = 1)",
)


@pytest.mark.parametrize(("thr", "neg"), PAPER)
@pytest.mark.parametrize("value", [0.0, 0.1, 0.5, 0.7499])
def test_stable_grasp_gets_half_plus_exp(thr, neg, value):
    rs = reward(
        record(value), n_contacts=3, collided=False, cost_threshold=thr, neg_reinforcement=neg
    )
    assert rs == pytest.approx(0.5 + math.exp(-value))
    assert rs > 0.5 + math.exp(-thr) - 1e-12  # positive, growing with stability


@pytest.mark.parametrize(("thr", "neg"), PAPER)
@pytest.mark.parametrize("value", [0.8501, 1.0, 10.0, math.inf])
def test_unstable_grasp_gets_rs_neg(thr, neg, value):
    rs = reward(
        record(value), n_contacts=3, collided=False, cost_threshold=thr, neg_reinforcement=neg
    )
    assert rs == neg


def test_threshold_itself_counts_as_success():
    rs = reward(
        record(0.8), n_contacts=3, collided=False, cost_threshold=0.8, neg_reinforcement=-0.05
    )
    assert rs == pytest.approx(0.5 + math.exp(-0.8))


@pytest.mark.parametrize("n", [0, 1])
def test_fewer_than_two_contacts_get_rs_neg(n):
    assert (
        reward(None, n_contacts=n, collided=False, cost_threshold=0.8, neg_reinforcement=-0.05)
        == -0.05
    )
    if n == 1:
        assert (
            reward(
                NOT_EVALUABLE,
                n_contacts=1,
                collided=False,
                cost_threshold=0.8,
                neg_reinforcement=-0.05,
            )
            == -0.05
        )


def test_collision_gets_rs_neg_even_when_stable():
    assert (
        reward(record(0.0), n_contacts=3, collided=True, cost_threshold=0.8, neg_reinforcement=-0.1)
        == -0.1
    )
    assert (
        reward(None, n_contacts=4, collided=True, cost_threshold=0.8, neg_reinforcement=-0.1)
        == -0.1
    )


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"cost_threshold": 0.0}, "cost_threshold"),
        ({"cost_threshold": -0.8}, "cost_threshold"),
        ({"cost_threshold": math.nan}, "cost_threshold"),
        ({"cost_threshold": math.inf}, "cost_threshold"),
        ({"cost_threshold": "0.8"}, "cost_threshold"),
        ({"neg_reinforcement": 0.1}, "neg_reinforcement"),
        ({"neg_reinforcement": math.nan}, "neg_reinforcement"),
        ({"neg_reinforcement": -math.inf}, "neg_reinforcement"),
        ({"neg_reinforcement": None}, "neg_reinforcement"),
        ({"n_contacts": -1}, "n_contacts"),
        ({"n_contacts": 2.5}, "n_contacts"),
        ({"n_contacts": 4}, "n_contacts"),  # disagrees with the record's 3
        ({"collided": "no"}, "collided"),
        ({"error": "E"}, "error"),
        ({"error": None}, "error"),  # 3 contacts, not collided, but nothing evaluated
    ],
)
def test_bad_reward_arguments_raise_naming_them(kwargs, name):
    args = {
        "error": record(0.2),
        "n_contacts": 3,
        "collided": False,
        "cost_threshold": 0.8,
        "neg_reinforcement": -0.05,
    }
    args.update(kwargs)
    error = args.pop("error")
    with pytest.raises(ValueError, match=name):
        reward(error, **args)


def test_zero_neg_reinforcement_is_allowed():
    assert (
        reward(record(5.0), n_contacts=3, collided=False, cost_threshold=0.8, neg_reinforcement=0.0)
        == 0.0
    )


# ---------------------------------------------------------------- evaluate_contacts


def _pinch(offset: float = 0.0):
    p = np.array([[100.0, offset, 0.0], [-100.0, -offset, 0.0]])
    n = np.array([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    return p, n, n.copy(), np.zeros(3)


def test_evaluate_contacts_success():
    ev = evaluate_contacts(
        *_pinch(), collided=False, cost_threshold=0.8, neg_reinforcement=-0.05, length_scale=100.0
    )
    assert isinstance(ev, Evaluation)
    assert ev.success and ev.reason == ""
    assert ev.error.value < 1e-6
    assert ev.reward == pytest.approx(0.5 + math.exp(-ev.error.value))
    assert ev.reward == reward(
        ev.error, n_contacts=2, collided=False, cost_threshold=0.8, neg_reinforcement=-0.05
    )


def test_evaluate_contacts_failures_say_why():
    # collided: rs_neg, but E_min and its terms are still reported
    ev = evaluate_contacts(
        *_pinch(), collided=True, cost_threshold=0.8, neg_reinforcement=-0.05, length_scale=100.0
    )
    assert not ev.success and ev.reward == -0.05 and "collision" in ev.reason
    assert ev.error.evaluable and ev.error.value < 1e-6
    # a large couple: E_min above the threshold
    ev = evaluate_contacts(
        *_pinch(offset=90.0),
        collided=False,
        cost_threshold=0.8,
        neg_reinforcement=-0.1,
        length_scale=100.0,
    )
    assert not ev.success and ev.reward == -0.1 and "costThreshold" in ev.reason
    assert ev.error.value > 0.8 and ev.error.torque > 0.0
    # one contact
    p, n, d, c = _pinch()
    ev = evaluate_contacts(
        p[:1], n[:1], d[:1], c, collided=False, cost_threshold=0.8, neg_reinforcement=-0.1
    )
    assert not ev.success and ev.reward == -0.1 and "fewer than two" in ev.reason
    assert not ev.error.evaluable


def test_evaluate_contacts_passes_the_cost_parameters_through():
    p, n, d, c = _pinch(offset=20.0)
    for kw in ({"alpha": 0.2}, {"beta": 0.3}, {"f_min": 2.0}, {"length_scale": 50.0}):
        ev = evaluate_contacts(
            p, n, d, c, collided=False, cost_threshold=0.8, neg_reinforcement=-0.1, **kw
        )
        direct = grasp_error(p, n, d, c, **kw)
        assert ev.error.value == direct.value


def test_evaluate_contacts_validates():
    with pytest.raises(ValueError, match="cost_threshold"):
        evaluate_contacts(*_pinch(), collided=False, cost_threshold=-1.0, neg_reinforcement=-0.1)
    with pytest.raises(ValueError, match="collided"):
        evaluate_contacts(
            *_pinch(),
            collided=None,
            cost_threshold=0.8,  # type: ignore[arg-type]
            neg_reinforcement=-0.1,
        )
    with pytest.raises(ValueError, match="alpha"):
        evaluate_contacts(
            *_pinch(), collided=False, cost_threshold=0.8, neg_reinforcement=-0.1, alpha=2.0
        )
