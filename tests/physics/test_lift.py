"""The lift test tells grasps from touches (issue 12, "tests that cannot pass by accident").

Each posture is built against its object (tests/physics/grasps.py) and checked first with
ilgm's own contact query: the segments it touches are the ones the grasp's name promises.
Then MuJoCo decides: held or dropped."""

from __future__ import annotations

import numpy as np
import pytest
from grasps import CLEAR, cube_pinch, fingertip_touch, normal_at, pinch_thumb_off, sphere_enclosure

from ilgm.physics.lift import LiftResult, lift_test
from ilgm.physics.params import LiftParams

PALM = ("index_metacarpal", "middle_metacarpal", "ring_metacarpal", "little_metacarpal")


@pytest.fixture(scope="module")
def pinch():
    return cube_pinch()


def _digits(touching) -> set[str]:
    return {n.split("_")[0] for n in touching if not n.endswith("metacarpal")}


def test_palm_and_fingers_enclosure_of_the_sphere_holds():
    g = sphere_enclosure(forward=40.0, thumb_rotation_deg=60.0)
    # what it claims: the palm and all five digits on the sphere
    assert set(g.touching) & set(PALM), g.touching
    assert _digits(g.touching) == {"index", "middle", "ring", "little", "thumb"}, g.touching
    r = lift_test(g.q, g.scene)
    assert r.held, r.reason
    assert r.n_contacts >= 4 and r.contact_force_n > 0.5


def test_single_fingertip_touch_drops():
    g = fingertip_touch()
    assert g.touching == ("middle_distal",), g.touching
    assert min(v for k, v in g.gaps.items() if k != "middle_distal") > CLEAR
    r = lift_test(g.q, g.scene)
    assert not r.held, r.reason
    assert r.slip_m > 0.1  # it fell, not a marginal slip


def test_antipodal_two_finger_pinch_of_the_cube_holds(pinch):
    g = pinch
    assert set(g.touching) == {"index_distal", "thumb_distal"}, g.touching
    assert min(v for k, v in g.gaps.items() if k not in g.touching) > CLEAR
    # antipodal: the two surface normals are opposite
    n_i, n_t = normal_at(g.q, g.scene, "index_distal"), normal_at(g.q, g.scene, "thumb_distal")
    assert n_i @ n_t == pytest.approx(-1.0, abs=1e-6)
    r = lift_test(g.q, g.scene, lift=True)
    assert r.held and r.lifted, r.reason
    assert set(r.contact_segments) == {"index_distal", "thumb_distal"}


def test_the_same_pinch_with_the_thumb_off_drops(pinch):
    g = pinch_thumb_off(pinch)
    assert g.touching == ("index_distal",), g.touching
    assert g.gaps["thumb_distal"] > 4 * CLEAR  # well beyond what the squeeze closes
    np.testing.assert_array_equal(g.q[:15], pinch.q[:15])  # only the thumb moved
    r = lift_test(g.q, g.scene)
    assert not r.held, r.reason
    assert r.slip_m > 0.1


def test_a_weaker_squeeze_is_felt(pinch):
    # the result depends on the grip: no squeeze and a feeble servo let the cube go
    weak = LiftParams(squeeze_deg=0.0, digit_kp_nm_rad=0.001)
    r = lift_test(pinch.q, pinch.scene, weak)
    assert isinstance(r, LiftResult) and not r.held, r.reason


def test_bad_input_is_named(pinch):
    with pytest.raises(ValueError, match="lift_test: q_final"):
        lift_test(np.zeros(18), pinch.scene)
    with pytest.raises(TypeError, match="scene must be"):
        lift_test(pinch.q, "cube")  # type: ignore[arg-type]
