"""The `original` profile's movement against the 2002 simulator's own, posture by posture.

The numbers below were read from the running simulator by our own drivers
(studies/simulator/driver/ViaDump.java, Reach2Dump.java, Oracle.java): its REACH1 via
postures, its REACH2 end postures, and its GRASP1 enclosure, on its own set-up
(studies/simulator/setup.res). The simulator's shoulder flexion, humeral rotation and
elbow turn the other way from ours (`SIM_SIGN`).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from ilgm.config import load_config
from ilgm.experiments.conditions import training_conditions
from ilgm.motor import MotorSettings
from ilgm.motor.plan import MotorPlan
from ilgm.motor.trial import PHASE_APPROACH, PHASE_TRANSPORT
from ilgm.session.loop import condition_trial
from ilgm.trial import EvaluationParams

SETUP = Path(__file__).resolve().parents[2] / "studies" / "simulator" / "setup.res"
SIM_SIGN = np.array([-1.0, 1.0, -1.0, -1.0])  # J1..J4 in our convention

# REACH1 (ViaDump): tilt, PAR, MER offset (deg) -> J1..J4 (rad, the simulator's convention)
VIA = [
    (0, -20, -10, (-0.2265481296, 0.0486801042, 0.0405554861, -0.0579135653)),
    (0, 0, 70, (-0.5943480973, -0.2607995954, -0.1703325949, 0.3479940962)),
    (0, 60, -30, (-0.7495617051, 0.0946066875, 0.0361628344, -0.0123237022)),
]
# REACH2 (Reach2Dump, from the simulator's via posture): tilt, PAR, MER, bank, pitch (deg),
# ticks, J1..J4 and WRISTz, WRISTx at the approach's end (rad)
REACH2 = [
    (0, -20, -10, -180, -90, 1, (-0.567662, 0.001806, -0.012145, 0.009497, -3.141593, -1.570796)),
    (0, 60, -30, -180, 45, 0, (-0.602487, 0.048626, -0.000500, 0.159322, -1.826522, 0.456630)),
    (0, -20, -10, -156.25, 90, 2, (-0.586579, -0.040803, -0.038, 0.417104, -2.727077, 1.570796)),
    (45, 20, -30, -13.75, -45, 0, (-0.418477, 0.073753, 0.033438, 0.040631, -0.174407, -0.570788)),
    (45, 20, -30, 10, -45, 1, (-0.432346, 0.012862, -0.021951, 0.164142, 0.174533, -0.785398)),
    (90, -60, 50, -85, 90, 0, (-0.545058, -0.096727, -0.062466, 0.674583, -0.097131, 0.102845)),
]  # fmt: skip


@pytest.fixture(scope="module")
def setup():
    config = load_config(SETUP)
    conds = {float(c.tilt): c for c in training_conditions(config)}
    return config, conds, EvaluationParams.from_config(config), MotorSettings.from_config(config)


def _trial(setup, tilt, par, mer, bank=0.0, pitch=0.0):
    config, conds, params, settings = setup
    plan = MotorPlan(0.5, (float(mer), float(par), 400.0), (float(bank), float(pitch), 0.0))
    return condition_trial(plan, conds[float(tilt)], config, params, settings).trial


@pytest.mark.parametrize("tilt, par, mer, sim", VIA)
def test_reach1_ends_at_the_simulators_via_posture(setup, tilt, par, mer, sim):
    """reachModel = simulator: REACH1's fixed-gain ticks end where the simulator's did (to
    1e-3 rad); the straight model's eq. 20 steps end elsewhere in the arm's redundancy."""
    trial = _trial(setup, tilt, par, mer)
    via = trial.path_q[np.flatnonzero(trial.path_phase == PHASE_TRANSPORT)[-1]][:4]
    np.testing.assert_allclose(via, SIM_SIGN * np.array(sim), atol=1e-3)
    config, conds, params, _ = setup
    straight = MotorSettings.from_config(load_config(SETUP, {"reachModel": "straight"}))
    plan = MotorPlan(0.5, (float(mer), float(par), 400.0), (0.0, 0.0, 0.0))
    other = condition_trial(plan, conds[float(tilt)], config, params, straight).trial
    q = other.path_q[np.flatnonzero(other.path_phase == PHASE_TRANSPORT)[-1]][:4]
    assert np.abs(q - SIM_SIGN * np.array(sim)).max() > 3e-3


@pytest.mark.parametrize("tilt, par, mer, bank, pitch, ticks, sim", REACH2)
def test_reach2_ends_at_the_simulators_approach_posture(setup, tilt, par, mer, bank, pitch,
                                                        ticks, sim):  # fmt: skip
    """REACH2 from the via posture: the same number of free ticks, the wrist where the
    back-off left it (blended toward the unturned via posture after no free tick, kept after
    one) and the arm where the simulator's ended (to 2e-3 rad)."""
    trial = _trial(setup, tilt, par, mer, bank, pitch)
    approach = np.flatnonzero(trial.path_phase == PHASE_APPROACH)
    assert approach.size == ticks + 1
    q = trial.path_q[approach[-1]]
    np.testing.assert_allclose(q[:4], SIM_SIGN * np.array(sim[:4]), atol=2e-3)
    np.testing.assert_allclose(q[4:6], sim[4:6], atol=2e-3)


def test_reach2_keeps_the_turned_wrist_after_a_free_tick(setup):
    """After a free tick the last free posture has the wrist turned to r: a later collision
    blends back toward it, so the wrist stays at r (the fixture's ticks > 0 rows)."""
    for tilt, par, mer, bank, pitch, ticks, _ in REACH2:
        if ticks:
            q = _trial(setup, tilt, par, mer, bank, pitch).path_q
            assert math.degrees(q[-1][4]) == pytest.approx(max(bank, -180.0), abs=1e-6)


GRASP1 = Path(__file__).with_name("simulator_grasp1.csv")
DIGIT_JOINTS = slice(7, 19)  # ours, in the order of the simulator's columns


def _grasp1_rows():
    lines = [ln for ln in GRASP1.read_text().splitlines() if not ln.startswith("#")]
    return [dict(zip(lines[0].split(","), ln.split(","), strict=True)) for ln in lines[1:]]


def test_grasp1_closes_the_hand_as_the_simulator(setup):
    """enclosureModel = synergy with collisionModel = points (the `original` profile): from
    each of 60 pre-enclosure postures, every digit joint ends where the simulator's GRASP1
    left it (`collisionRotate`: the step turned, then tested) in at least 80% of them
    (measured: 83-100% by joint; a step more or less where a point lies on the surface); the
    thumb's CMC within 0.005 rad (its limit there is pi/4 - 0.1, 39.27 deg; ours 39).
    Blocking a joint before its step when what it moves already touches (the rule before)
    fails it."""
    names = ("INDEX1", "INDEX2", "MIDDLE1", "MIDDLE2", "RING1", "RING2", "PINKY1", "PINKY2",
             "THUMB", "THUMBin", "THUMB2", "THUMB3")  # fmt: skip
    tol = np.array([1e-3] * 9 + [5e-3] + [1e-3] * 2)
    agree = np.zeros(len(names))
    rows = _grasp1_rows()
    for r in rows:
        trial = _trial(setup, *(float(r[k]) for k in ("tilt_deg", "off_par_deg", "off_mer_deg",
                                                      "bank_deg", "pitch_deg")))  # fmt: skip
        sim = np.array([float(r[n]) for n in names])
        agree += np.abs(trial.q_final[DIGIT_JOINTS] - sim) <= tol
    assert (agree / len(rows) >= 0.8).all(), dict(zip(names, agree / len(rows), strict=True))


def test_points_collisions_test_the_arm_too():
    """collisionModel = points: the simulator's `segmentCollision` tests every segment, the
    arm's too; the other models test the hand's alone against the object."""
    from ilgm.body.arm_hand import N_SEGMENTS, SEGMENT_INDEX
    from ilgm.body.kinematics import segment_endpoints
    from ilgm.motor.collision import check_body
    from ilgm.motor.state import new_postures
    from ilgm.world import Cube

    q = np.zeros(19)
    a, b = segment_endpoints(q, "simulator")[SEGMENT_INDEX["forearm"]]
    solid = Cube(80.0, tuple(0.5 * (a + b))).solid().geometry()[0]  # round the forearm's middle
    table = solid  # (not looked at: has_table False)
    gaps = {}
    for points in (False, True):
        p = new_postures(1, "simulator")
        p["q"][0] = q
        check_body(p[0], solid, table, False, 1e9, False, points)
        gaps[points] = p["object_gap"][0, SEGMENT_INDEX["forearm"]]
        assert p["object_gap"].shape == (1, N_SEGMENTS)
    assert gaps[True] < 0.0 and not gaps[False] < 0.0


def test_contact_face_crossed_takes_the_crossed_faces_point_and_normal(setup):
    """contactFace = crossed (switch r): on the simulator's hexagonal bar a finger contact
    whose centre line crosses a face takes that face's normal (the nearest point's normal is
    another at the bar's edges and where a segment lies deep), the point on its plane; the
    prism lists its sides first, then its caps (`Segment.setupSolid`)."""
    from ilgm.world import Cylinder

    config, conds, params, _ = setup
    bar = conds[0.0].scene.object
    assert isinstance(bar, Cylinder) and bar.sides == 6
    g = bar.solid().geometry()[0]
    caps = np.abs(g["planes"][:8, 0]) > 0.999  # local x: the bar's axis
    assert not caps[:6].any() and caps[6:].all()
    R = g["rot"]
    normals = -(R @ g["planes"][:8, :3].T).T  # inward, world
    nearest = MotorSettings.from_config(load_config(SETUP, {"contactFace": "nearest"}))
    rng = np.random.default_rng(2)
    on_face = changed = 0
    for _ in range(60):
        h = (float(rng.choice(np.arange(-30, 91, 20))), float(rng.choice(np.arange(-60, 61, 20))))
        plan = MotorPlan(0.5, (*h, 400.0), (rng.uniform(-180, 10), rng.uniform(-90, 90), 0.0))
        a = condition_trial(plan, conds[0.0], config, params, setup[3]).trial
        b = condition_trial(plan, conds[0.0], config, params, nearest).trial
        for c in a.contacts:
            if c.virtual or c.segment == "palm":
                continue
            if np.abs(normals @ c.normal - 1.0).min() < 1e-9:
                on_face += 1
        changed += any(
            not np.allclose(x.normal, y.normal)
            for x, y in zip(a.contacts, b.contacts, strict=False)
        )
    assert on_face > 20 and changed > 0
