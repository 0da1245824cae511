"""The six-direction test (issue 29) on three pinned postures of SE1b's sphere (condition
0), final postures of random plans under the `mujoco` profile (seed 100, the tuning seeds),
each held through the lift test:

- SUPPORT: the sphere lying on the curled index, middle and ring fingers and the thumb's
  metacarpal; it stays only while the load points down (-y), so it is a support, not a grip;
- PINCH: the middle fingertip against the thumb, a two-digit precision grip;
- WRAP: all five digits round the sphere, a power grasp.

The judge's verdicts below were measured on them; each test checks the six-direction test
tells the grip from the support, and that the switch physicsTest reads the right verdict."""

from __future__ import annotations

import numpy as np
import pytest

from ilgm.config import load_config
from ilgm.experiments.conditions import training_conditions
from ilgm.physics.judge import TESTS, judge
from ilgm.physics.lift import DIRECTIONS

SUPPORT = (
    0.3635691186161957,
    -0.017333932935645856,
    0.006798658690389761,
    0.07423326192427561,
    -2.9832908208365376,
    -1.2268239683305422,
    0.35508399432990717,
    1.1991115513331887,
    1.1616115513331886,
    1.1616115513331886,
    1.1616115513331886,
    1.1616115513331886,
    1.0116115513331887,
    1.1991115513331887,
    1.1616115513331886,
    0.09300962611099056,
    0.04030417131476258,
    1.5707963267948966,
    1.5707963267948966,
)
SUPPORT_NORMALS = (
    (-0.171330792696984, 0.7034989778362702, 0.6897354185897272),
    (-0.0, 0.5257311121191336, -0.85065080835204),
    (-0.0, 0.5257311121191336, -0.85065080835204),
    (-0.0, 0.5257311121191336, -0.85065080835204),
    (0.5257311121191336, 0.85065080835204, -0.0),
    (-0.15124083928913543, 0.6851055520355341, 0.7125704113287359),
)
PINCH = (
    0.5033040061574734,
    -0.053647468251265165,
    0.05733639840542393,
    -0.3817750229549661,
    -2.640691940111178,
    1.224018909771239,
    0.35565830448582614,
    0.143500565999814,
    0.143500565999814,
    0.331000565999814,
    1.006000565999814,
    1.8849555921538759,
    1.8849555921538759,
    1.8849555921538759,
    1.8849555921538759,
    0.34458380499984503,
    0.20181964883326617,
    0.269583804999845,
    0.269583804999845,
)
PINCH_NORMALS = (
    (-0.0, 0.5257311121191336, -0.85065080835204),
    (0.3288216730676857, 0.40242469400047176, -0.8543598029984759),
    (0.3629536704657358, 0.385622867643651, -0.8482686113759824),
    (0.85065080835204, -0.0, -0.5257311121191336),
    (-0.9994798690300051, 5.905582052315774e-16, 0.03224889771393677),
)
WRAP = (
    0.3313387951673786,
    0.037488665573843935,
    -0.021976774407746945,
    -0.12769278570439377,
    -2.807684773362228,
    0.2942894152038264,
    -0.2215004560698436,
    0.2657939857931506,
    0.41579398579315063,
    0.39704398579315064,
    0.2657939857931506,
    0.41579398579315063,
    0.3407939857931506,
    0.5657939857931507,
    0.41579398579315063,
    0.5214949881609589,
    0.3584811615364155,
    0.37149498816095883,
    0.37149498816095883,
)
WRAP_NORMALS = (
    (-0.15506404374255603, 0.6886589540545929, -0.7083106573662722),
    (-0.0, 0.5257311121191336, -0.85065080835204),
    (-3.2015504878576317e-16, 0.3773121210853248, -0.9260861532719799),
    (0.5028248606213672, 0.3072673587652723, -0.8079318843680551),
    (0.6864099579509663, 0.17417645526180237, -0.7060481088836552),
    (-0.8045173071884066, 0.5115128703872684, 0.30183850957505826),
    (-0.8609887264004544, 0.07676916704916652, 0.5027970843212008),
)


def _scene():
    return training_conditions(load_config("se1b", {"profile": "mujoco"}))[0].scene


def _judge(q, normals, test="lift"):
    return judge(np.array(q), _scene(), np.array(normals), test=test)


def test_a_support_passes_the_lift_test_and_fails_the_six_directions():
    out = _judge(SUPPORT, SUPPORT_NORMALS)
    assert out.simulated and out.lifted  # held under gravity, lifted and shaken
    assert out.directions_held[DIRECTIONS.index("-y")]
    assert not out.directions_held[DIRECTIONS.index("+y")]  # the load reversed: it falls
    assert out.grip is False


@pytest.mark.parametrize("name", ["PINCH", "WRAP"])
def test_a_pinch_and_a_wrap_hold_along_all_six(name):
    out = _judge(globals()[name], globals()[name + "_NORMALS"])
    assert out.lifted and out.grip
    assert out.directions_held == (True,) * 6


def test_the_switch_reads_each_verdict():
    # the support: a success by the lift test alone; the wrap: by each of the three
    expect = {"lift": True, "six": False, "both": False}
    for test in TESTS:
        s = _judge(SUPPORT, SUPPORT_NORMALS, test)
        assert s.success is expect[test], test
        assert _judge(WRAP, WRAP_NORMALS, test).success, test
        # the verdicts themselves do not depend on the switch: the log keeps both
        assert (s.lifted, s.grip) == (True, False)


def test_the_quality_is_the_slip_of_what_makes_the_success():
    lift = _judge(WRAP, WRAP_NORMALS, "lift")
    six = _judge(WRAP, WRAP_NORMALS, "six")
    both = _judge(WRAP, WRAP_NORMALS, "both")
    assert lift.quality == pytest.approx(lift.lift_slip_m / 0.005)
    assert 0 <= six.quality < 1 and 0 <= lift.quality < 1
    assert both.quality == max(lift.quality, six.quality)


def test_a_bad_test_is_refused():
    with pytest.raises(ValueError, match="test must be one of lift, six, both, got 'sixx'"):
        _judge(WRAP, WRAP_NORMALS, "sixx")


def test_a_verdict_asked_again_is_the_same_outcome_and_not_simulated_again(monkeypatch):
    import ilgm.physics_engine.lift as lift
    from ilgm.physics_engine.judge import forget_verdicts

    forget_verdicts()
    first = _judge(WRAP, WRAP_NORMALS, "both")
    calls = []
    real = lift.lift_test
    monkeypatch.setattr(lift, "lift_test", lambda *a, **k: calls.append(1) or real(*a, **k))
    assert _judge(WRAP, WRAP_NORMALS, "both") is first and calls == []  # remembered
    assert _judge(WRAP, WRAP_NORMALS, "six") is not first and len(calls) == 1  # another key
    forget_verdicts()
    again = _judge(WRAP, WRAP_NORMALS, "both")  # simulated anew: the same to the bit
    assert again == first and len(calls) == 2
