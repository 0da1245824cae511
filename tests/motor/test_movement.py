import numpy as np
import pytest

from ilgm.body.arm_hand import HAND_SEGMENTS, SEGMENT_INDEX, SEGMENT_RADIUS, SEGMENTS
from ilgm.body.kinematics import forward_kinematics, segment_endpoints
from ilgm.motor import DEFAULT_SETTINGS, MotorPlan, execute, hand_offset, palm_orientation_angle
from ilgm.world import Cube, Cylinder, Scene, Sphere, Table, capsule_contact

SPHERE = Scene(Sphere(132, (0.0, -350.0, 450.0)))
OPEN_PALM_FRONT = MotorPlan(0.0, (0.0, -30.0, 350.0), (0.0, -90.0, 30.0))


def digits(trial):
    return {SEGMENTS[SEGMENT_INDEX[c.segment]].digit for c in trial.contacts if c.segment != "palm"}


def test_eq17_offset():
    np.testing.assert_allclose(hand_offset(0, 0, 100), [0, 0, -100], atol=1e-12)  # near side
    np.testing.assert_allclose(hand_offset(90, 0, 100), [100, 0, 0], atol=1e-12)  # right side
    np.testing.assert_allclose(hand_offset(0, -90, 100), [0, -100, 0], atol=1e-12)  # below
    np.testing.assert_allclose(hand_offset(180, 0, 100), hand_offset(-180, 0, 100), atol=1e-12)


def test_open_palm_from_the_front_touches_with_three_digits_or_more():
    tr = execute(OPEN_PALM_FRONT, SPHERE, reach_target="INDEX1")
    assert tr.outcome == "contact"
    assert len(digits(tr)) >= 3, tr.contact_segments


def test_object_beyond_reach_gives_no_contacts_and_says_why():
    far = Scene(Sphere(132, (0.0, -300.0, 2600.0)))
    tr = execute(MotorPlan(0.5, (0.0, 0.0, 250.0), (0.0, 0.0, 0.0)), far)
    assert tr.contacts == ()
    assert tr.outcome == "no contact"
    assert not tr.via_reached
    assert "beyond the arm's reach" in tr.reason


def test_same_plan_twice_gives_identical_records():
    plan = MotorPlan(0.4, (60.0, 20.0, 280.0), (-60.0, -20.0, 10.0))
    a, b = execute(plan, SPHERE), execute(plan, SPHERE)
    assert a.contact_segments == b.contact_segments and a.reason == b.reason
    np.testing.assert_array_equal(a.path_q, b.path_q)
    np.testing.assert_array_equal(a.path_hand_rotation, b.path_hand_rotation)
    for ca, cb in zip(a.contacts, b.contacts, strict=True):
        np.testing.assert_array_equal(ca.point, cb.point)
        np.testing.assert_array_equal(ca.direction, cb.direction)


SCENES = {
    "sphere": SPHERE,
    "cube": Scene(Cube(66, (0.0, -350.0, 450.0))),
    "dowel0": Scene(Cylinder(100, 700, (0.0, -350.0, 550.0), 0.0)),
    "dowel45": Scene(Cylinder(100, 700, (0.0, -350.0, 550.0), 45.0)),
    "dowel90": Scene(Cylinder(100, 700, (0.0, -350.0, 550.0), 90.0)),
}


@pytest.mark.parametrize("name", list(SCENES))
def test_no_segment_ends_the_enclosure_inside_the_object(name):
    scene = SCENES[name]
    solid = scene.object_solid()
    rng = np.random.default_rng(7)
    tol = DEFAULT_SETTINGS.penetration_tolerance
    n_contacts = 0
    for _ in range(30):
        plan = MotorPlan(
            float(rng.uniform(0, 1)),
            (
                float(rng.uniform(-180, 180)),
                float(rng.uniform(-80, 80)),
                float(rng.uniform(220, 420)),
            ),
            (
                float(rng.uniform(-180, 80)),
                float(rng.uniform(-90, 90)),
                float(rng.uniform(-20, 80)),
            ),
        )
        tr = execute(plan, scene)
        segs = segment_endpoints(tr.q_final)
        for i in HAND_SEGMENTS:
            gap = capsule_contact(segs[i, 0], segs[i, 1], SEGMENT_RADIUS[i], solid).gap
            assert gap >= -tol - 1e-9, (SEGMENTS[i].name, gap, plan)
        for c in tr.contacts:
            n_contacts += 1
            assert abs(np.linalg.norm(c.normal) - 1) < 1e-9
            assert abs(np.linalg.norm(c.direction) - 1) < 1e-9
            # The contact point lies on the surface and the normal points inward.
            d, n_out = solid.signed_distance(c.point)
            assert abs(d) < 1e-6 or name == "sphere"  # polytope points may sit on face planes
            # Inward: stepping along the normal goes into the solid, against it out of it (at an
            # edge the normal lies anywhere between the faces' normals, so test by stepping).
            assert solid.signed_distance(c.point + 1.0 * c.normal)[0] < 0
            assert solid.signed_distance(c.point - 5.0 * c.normal)[0] > 4.0
    assert n_contacts > 0


def test_table_above_the_object_stops_a_reach_from_above():
    cube = Cube(66, (0.0, -350.0, 450.0))
    scene = Scene(cube, Table(top=-350.0 + 33 + 5 + 40, thickness=40.0))  # just above the cube
    tr = execute(MotorPlan(0.3, (0.0, 70.0, 300.0), (0.0, 0.0, 0.0)), scene)
    assert tr.table_collision
    assert tr.outcome == "table collision"
    assert tr.collided_segments
    # The same reach without the table is not a collision.
    free = execute(MotorPlan(0.3, (0.0, 70.0, 300.0), (0.0, 0.0, 0.0)), Scene(cube))
    assert not free.table_collision


def test_path_is_recorded():
    tr = execute(MotorPlan(0.5, (90.0, 0.0, 250.0), (-90.0, 0.0, 0.0)), SPHERE)
    t = len(tr.path_q)
    assert tr.path_q.shape == (t, 19) and tr.path_hand_rotation.shape == (t, 3, 3)
    assert tr.path_phase[0] == 0 and set(np.unique(tr.path_phase)) <= {0, 1, 2}
    assert np.all(np.diff(tr.path_phase) >= 0)
    assert tr.path_arm.shape == (t, 4) and tr.path_wrist.shape == (t, 3)
    # The wrist interpolates toward r: the bank ends at -90 degrees.
    assert np.degrees(tr.path_wrist[-1, 0]) == pytest.approx(-90.0, abs=1e-6) or t < 40


def test_bad_plans_raise_naming_the_value():
    with pytest.raises(ValueError, match="outside"):
        MotorPlan(1.5, (0, 0, 200))
    with pytest.raises(ValueError, match="finite"):
        MotorPlan(float("nan"), (0, 0, 200))
    with pytest.raises(ValueError, match="h must be"):
        MotorPlan(0.5, (0, np.inf, 200))
    with pytest.raises(ValueError, match="radius"):
        MotorPlan(0.5, (0, 0, -1))
    with pytest.raises(ValueError, match="bank"):
        MotorPlan(0.5, (0, 0, 200), (120, 0, 0))
    with pytest.raises(ValueError, match="Reach2Target"):
        execute(MotorPlan(0.5, (0, 0, 200)), SPHERE, reach_target="INDEX7")
    with pytest.raises(ValueError, match="auto_palm"):
        execute(MotorPlan(0.5, (0, 0, 200), (0, 0, 0)), SPHERE, auto_palm=True)


def test_palm_orientation_equations():
    rot, pos = forward_kinematics(np.zeros(19))
    from ilgm.body.arm_hand import JOINT_INDEX as J

    pinky, index = pos[J["little_mcp"]], pos[J["index_mcp"]]
    wrist, elbow = pos[J["wrist_bank"]], pos[J["elbow"]]
    # Straight below the knuckle: d is along the palm normal X, phi = 0 (already facing).
    phi, x, _ = palm_orientation_angle(pinky, index, wrist, elbow, index + [0, -300, 0])
    np.testing.assert_allclose(x, [0, -1, 0], atol=1e-2)
    assert phi == pytest.approx(0.0, abs=0.03)
    # Straight ahead of the hand: 90 degrees to turn.
    phi, _, _ = palm_orientation_angle(pinky, index, wrist, elbow, index + [0, 0, 300])
    assert phi == pytest.approx(-np.pi / 2, abs=0.03)
    # d perpendicular to both X and Y: d_prj = 0, the angle is returned as 0.
    phi, _, dp = palm_orientation_angle(pinky, index, wrist, elbow, index + [300, 0, 0])
    assert abs(phi) < 0.03 or np.linalg.norm(dp) < 10


def test_auto_palm_orientation_turns_the_palm_toward_the_object():
    plan = MotorPlan(0.3, (0.0, -60.0, 300.0))
    tr = execute(plan, SPHERE, auto_palm=True)
    # At the end of the transport the palm normal points at the object better than at the start.
    rot0 = tr.path_hand_rotation[0]
    k = int(np.flatnonzero(tr.path_phase == 0)[-1])
    rot1 = tr.path_hand_rotation[k]
    assert not np.allclose(rot0, rot1)
    assert np.degrees(tr.path_wrist[k, 1]) != 0.0


def test_enclosure_synergy_switch_d():
    """enclosureModel (switch d): the simulator's synergy flexes the digit joints together at
    fixed ratios (the thumb's last joint still) and does not pre-flex during the approach;
    the profile `original` selects it through MotorSettings.from_config."""
    import numpy as np

    from ilgm.body.arm_hand import JOINT_INDEX
    from ilgm.config import load_config
    from ilgm.motor import MotorSettings
    from ilgm.motor.trial import PHASE_APPROACH, PHASE_ENCLOSURE

    scene = Scene(Sphere(132.0, (0.0, -350.0, 450.0)))
    plan = MotorPlan(v=0.8, h=(-96.9, 21.8, 453.1), r=(-136.2, -70.0, 54.8))
    alone = execute(plan, scene)
    synergy = execute(plan, scene, settings=MotorSettings(enclosure_model="synergy"))
    assert alone.outcome == synergy.outcome == "contact"
    ip = JOINT_INDEX["thumb_ip"]
    fingers = [JOINT_INDEX[n] for n in ("index_mcp", "middle_mcp", "thumb_cmc")]
    approach = synergy.path_q[synergy.path_phase == PHASE_APPROACH]
    assert np.all(approach[:, fingers] == 0.0)  # no flexion during the approach
    assert np.any(alone.path_q[alone.path_phase == PHASE_APPROACH][:, fingers] > 0.0)
    closing = synergy.path_q[synergy.path_phase == PHASE_ENCLOSURE]
    assert len(closing) > 0 and np.all(closing[:, ip] == 0.0)  # the thumb's last joint still
    # the first reflex step: each joint moves by its ratio of 0.15 rad (less where a touch
    # backed it off), and the free ones by exactly that
    from ilgm.body.arm_hand import SYNERGY_JOINTS, SYNERGY_RATIOS

    step = closing[0][SYNERGY_JOINTS]
    assert np.all(step <= SYNERGY_RATIOS * 0.15 + 1e-12)
    assert np.sum(np.isclose(step, SYNERGY_RATIOS * 0.15, rtol=0, atol=1e-12)) >= 3
    assert not np.array_equal(alone.q_final, synergy.q_final)
    assert MotorSettings.from_config(load_config("se1b")).enclosure_model == "independent"
    original = load_config("se1b", overrides={"profile": "original"})
    assert MotorSettings.from_config(original).enclosure_model == "synergy"
    with pytest.raises(ValueError, match="enclosure_model"):
        MotorSettings(enclosure_model="fist")


def _random_plan(rng):
    return MotorPlan(
        float(rng.uniform(0, 1)),
        (float(rng.uniform(-180, 180)), float(rng.uniform(-60, 60)), float(rng.uniform(250, 500))),
        (float(rng.uniform(-180, 80)), float(rng.uniform(-90, 90)), float(rng.uniform(-20, 80))),
    )


def test_contact_model_switch_a_centre_lines_own_joint_no_metacarpals():
    """contactModel (switch a): contacts where a segment's centre line meets the object (the
    hand closes deeper, by up to a segment's radius), never the palm's capsules, and push
    directions from the segment's own joint; the profile `original` selects it."""
    import numpy as np

    from ilgm.config import load_config
    from ilgm.motor import MotorSettings

    scene = Scene(Sphere(132.0, (0.0, -350.0, 450.0)))
    centre = MotorSettings(contact_model="centreline")
    rng = np.random.default_rng(11)
    deeper = palm_seen = 0
    for _ in range(300):
        plan = _random_plan(rng)
        a = execute(plan, scene)
        b = execute(plan, scene, settings=centre)
        palm_seen += any(c.segment == "palm" for c in a.contacts)
        assert all(c.segment != "palm" for c in b.contacts)
        for c in b.contacts:
            # the centre line is within touch tolerance: the skin is inside by about its radius
            assert c.gap <= DEFAULT_SETTINGS.touch_tolerance
            skin = c.gap - SEGMENT_RADIUS[SEGMENT_INDEX[c.segment]]
            deeper += skin < -5.0
    assert palm_seen > 0 and deeper > 0
    assert MotorSettings.from_config(load_config("se1b")).contact_model == "capsule"
    original = load_config("se1b", overrides={"profile": "original"})
    assert MotorSettings.from_config(original).contact_model == "centreline"


def test_push_direction_own_joint_differs_for_a_distal_segment():
    """Switch a's push direction: the distal phalanx's own joint alone, not the digit's."""
    import numpy as np

    from ilgm.body.arm_hand import JOINT_INDEX
    from ilgm.motor.collision import check_body
    from ilgm.motor.contacts import push_direction
    from ilgm.motor.state import new_postures

    scene = Scene(Sphere(132.0, (0.0, -350.0, 450.0)))
    p = new_postures().view(np.recarray)[0]
    p.q[:] = 0.0
    p.q[JOINT_INDEX["index_mcp"]] = 0.6
    g = scene.object_solid().geometry()[0]
    check_body(p, g, g, False, np.inf, False, False)
    i = SEGMENT_INDEX["index_distal"]
    p.object_point[i] = (p.seg_a[i] + p.seg_b[i]) / 2 + np.array([0.0, -11.0, 0.0])
    whole = np.array(push_direction(p, i, False))
    own = np.array(push_direction(p, i, True))
    assert abs(np.linalg.norm(whole) - 1) < 1e-12 and abs(np.linalg.norm(own) - 1) < 1e-12
    assert np.linalg.norm(whole - own) > 1e-3


def test_palm_model_switch_b_virtual_palm_only_and_centre_behind_rejected():
    """palmModel (switch b): the palm's capsules are never contacts, the palm joins as a
    virtual finger whenever the object lies within palmThreshold along its normal (no push
    condition), as a free force (no torque, no slip), and a grasp with the object's centre
    behind the palm plane is rejected; the profile `original` selects it."""
    import numpy as np

    from ilgm.config import load_config
    from ilgm.motor import MotorSettings
    from ilgm.trial import EvaluationParams, run_trial

    scene = Scene(Sphere(132.0, (0.0, -350.0, 450.0)))
    virtual = MotorSettings(palm_model="virtual")
    params = EvaluationParams(palm_threshold=150.0)
    rng = np.random.default_rng(5)
    joined = behind = joined_paper = 0
    for _ in range(300):
        plan = _random_plan(rng)
        ev = run_trial(plan, scene, params=params, settings=virtual)
        paper = run_trial(plan, scene, params=params)
        assert all(not (c.segment == "palm" and not c.virtual) for c in ev.contacts)
        joined += any(c.virtual for c in ev.contacts)
        joined_paper += any(c.virtual for c in paper.contacts)
        if ev.trial.behind_palm:
            behind += 1
            assert not ev.success
    assert joined > joined_paper  # no push condition: the palm joins more often
    assert behind > 0
    assert MotorSettings.from_config(load_config("se1b")).palm_model == "capsule"
    original = load_config("se1b", overrides={"profile": "original"})
    assert MotorSettings.from_config(original).palm_model == "virtual"


def test_hp_ranges_switch_i_brings_the_wrist_to_the_via_point():
    """hpRanges (switch i) = simulator: the transport brings the wrist (the simulator's WRISTx
    joint: `Graspable.reachoffset`) to the via point o + h, not the Reach2Target point; the
    approach still brings the Reach2Target point to o. The profile `original` selects it."""
    from ilgm.body.arm_hand import JOINT_INDEX, reach_target_point
    from ilgm.config import load_config
    from ilgm.motor import MotorSettings
    from ilgm.motor.trial import PHASE_TRANSPORT

    scene = Scene(Sphere(132.0, (0.0, -350.0, 450.0)))
    o = np.asarray(scene.object.center)
    plan = MotorPlan(0.5, (30.0, -20.0, 400.0), (-60.0, 0.0, 0.0))
    via = o + hand_offset(30.0, -20.0, 400.0)
    wrist = JOINT_INDEX["wrist_bank"]
    joint, local = reach_target_point("MIDDLE0")

    def at_transport_end(settings):
        t = execute(plan, scene, reach_target="MIDDLE0", settings=settings)
        assert t.via_reached
        q = t.path_q[np.flatnonzero(t.path_phase == PHASE_TRANSPORT)[-1]]
        rot, pos = forward_kinematics(q)
        return pos[wrist], pos[joint] + rot[joint] @ local

    w, m = at_transport_end(MotorSettings(via_point="wrist"))
    assert np.linalg.norm(w - via) < DEFAULT_SETTINGS.via_tolerance
    assert np.linalg.norm(m - via) > 50.0  # the knuckle is a hand's length away
    w, m = at_transport_end(DEFAULT_SETTINGS)
    assert np.linalg.norm(m - via) < DEFAULT_SETTINGS.via_tolerance
    assert np.linalg.norm(w - via) > 50.0
    assert MotorSettings.from_config(load_config("se1b")).via_point == "reach_target"
    original = load_config("se1b", overrides={"profile": "original"})
    assert MotorSettings.from_config(original).via_point == "wrist"
    with pytest.raises(ValueError, match="via_point"):
        MotorSettings(via_point="elbow")


def test_transport_contact_switch_l_lets_the_transport_pass_through_the_object():
    """transportContact (switch l) = ignore: the transport does not stop at the object (the
    simulator's REACH1 never checks it), so a via point behind the object is reached through
    it, and the trial still ends in a contact list; with `stop` that transport ends on the
    object short of the via point. The profile `original` selects it."""
    from ilgm.config import load_config
    from ilgm.motor import MotorSettings

    scene = Scene(Sphere(132.0, (0.0, -350.0, 450.0)))
    # the via point straight behind the object (azimuth 180: the far side from the body)
    plan = MotorPlan(0.5, (180.0, 0.0, 250.0), (-60.0, 0.0, 0.0))
    stop = execute(plan, scene, reach_target="MIDDLE0")
    ghost = execute(plan, scene, reach_target="MIDDLE0", settings=MotorSettings(
        transport_contact="ignore"))  # fmt: skip
    assert not stop.via_reached and stop.outcome == "contact"
    assert ghost.via_reached and ghost.outcome == "contact" and len(ghost.contacts) >= 1
    assert MotorSettings.from_config(load_config("se1b")).transport_contact == "stop"
    original = load_config("se1b", overrides={"profile": "original"})
    assert MotorSettings.from_config(original).transport_contact == "ignore"


def test_extreme_accepted_plans_and_scenes_give_clear_outcomes():
    """Issue 10, defect 7: a plan at the edges of what MotorPlan accepts (radius 0 or 10,000,
    elevation +-90, any finite azimuth, the wrist at its limits) in a scene without a table,
    with objects tiny, huge or far, ends in an outcome of its own kind: never a table collision
    without a table, never a non-finite posture, never an exception."""
    from ilgm.motor.plan import MAX_RADIUS, WRIST_LIMITS_DEG

    rng = np.random.default_rng(0)
    scenes = [
        Scene(Sphere(132.0, (0.0, -350.0, 450.0))),
        Scene(Cube(66.0, (0.0, -350.0, 450.0))),
        Scene(Sphere(10.0, (0.0, -350.0, 1400.0))),
        Scene(Sphere(3000.0, (0.0, -350.0, 4000.0))),
        # huge and far, within the bound on object locations (ilgm.bounds: 10,000 units
        # from the shoulder; farther is refused where the object is made, tests/test_bounds.py)
        Scene(Sphere(10_000.0, (6_000.0, 0.0, 6_000.0))),
    ]
    for _ in range(150):
        r = float(rng.choice([0.0, rng.uniform(0, 5), rng.uniform(0, MAX_RADIUS), MAX_RADIUS]))
        az = float(rng.choice([rng.uniform(-180, 180), 1e300, -1e300, 7200.0]))
        el = float(rng.choice([rng.uniform(-90, 90), 90.0, -90.0]))
        w = tuple(float(rng.choice([lo, hi, rng.uniform(lo, hi)])) for lo, hi in WRIST_LIMITS_DEG)
        plan = MotorPlan(float(rng.choice([0.0, 1.0, rng.uniform()])), (az, el, r), w)
        for sc in scenes:
            t = execute(plan, sc, reach_target="INDEX1")
            assert t.outcome in ("contact", "no contact"), (plan, t.outcome)
            assert np.all(np.isfinite(t.path_q)) and np.all(np.isfinite(t.q_final)), plan


def _random_plans(rng, n):
    for _ in range(n):
        yield MotorPlan(
            float(rng.uniform(0, 1)),
            (float(rng.uniform(-180, 180)), float(rng.uniform(-80, 80)),
             float(rng.uniform(220, 420))),
            (float(rng.uniform(-180, 80)), float(rng.uniform(-90, 90)),
             float(rng.uniform(-20, 80))),
        )  # fmt: skip


def test_collision_model_switch_m_keeps_the_reflex_step_inside_the_object():
    """collisionModel (switch m) = inside: the simulator's reflex keeps a digit step that
    enters the object (with `touch` none ends deeper than the tolerance), and a segment whose
    centre line lies wholly inside the object is no contact. The profile `original` selects
    `points`, which keeps the step as `inside` does."""
    from ilgm.config import load_config
    from ilgm.motor import MotorSettings

    scene = SCENES["cube"]
    solid = scene.object_solid()
    tol = DEFAULT_SETTINGS.penetration_tolerance
    base = dict(enclosure_model="synergy", contact_model="centreline", palm_model="virtual")
    touch = MotorSettings(**base)
    inside = MotorSettings(**base, collision_model="inside")
    deepest_touch, deepest_inside, differ = 0.0, 0.0, 0
    for plan in _random_plans(np.random.default_rng(3), 40):
        a = execute(plan, scene, reach_target="MIDDLE0", settings=touch)
        b = execute(plan, scene, reach_target="MIDDLE0", settings=inside)
        for tr, deep in ((a, "touch"), (b, "inside")):
            segs = segment_endpoints(tr.q_final)
            gaps = [capsule_contact(segs[i, 0], segs[i, 1], 0.0, solid).gap for i in HAND_SEGMENTS]
            if deep == "touch":
                deepest_touch = min(deepest_touch, min(gaps))
            else:
                deepest_inside = min(deepest_inside, min(gaps))
        segs = segment_endpoints(b.q_final)
        for c in b.contacts:
            if c.segment == "palm":
                continue
            i = SEGMENT_INDEX[c.segment]
            ends = [solid.signed_distance(segs[i, e])[0] for e in (0, 1)]
            assert max(ends) >= 0.0, (c.segment, ends)
        differ += not np.array_equal(a.q_final, b.q_final)
    assert deepest_touch >= -tol - 1e-9
    assert deepest_inside < -tol - 0.1  # deeper than any backed-off step
    assert differ > 0
    assert MotorSettings.from_config(load_config("se1b")).collision_model == "touch"
    original = load_config("se1b", overrides={"profile": "original"})
    assert MotorSettings.from_config(original).collision_model == "points"
    with pytest.raises(ValueError, match="collision_model"):
        MotorSettings(collision_model="deep")


def test_wrist_timing_switch_n_turns_the_wrist_when_the_approach_starts():
    """wristTiming (switch n) = at_approach: the transport leaves the wrist at its start and
    the approach's first step sets it to r (the simulator's REACH1 and REACH2); `gradual` turns
    it on the way. The profile `original` selects it."""
    from ilgm.body.arm_hand import WRIST_JOINTS
    from ilgm.config import load_config
    from ilgm.motor import MotorSettings
    from ilgm.motor.trial import PHASE_APPROACH, PHASE_TRANSPORT

    scene = Scene(Sphere(132.0, (0.0, -350.0, 450.0)))
    plan = MotorPlan(0.5, (0.0, 0.0, 300.0), (-60.0, 30.0, 20.0))
    target = np.radians([-60.0, 30.0, 20.0])
    ghost = dict(transport_contact="ignore")  # the via point reached whatever the wrist
    gradual = execute(plan, scene, reach_target="MIDDLE0", settings=MotorSettings(**ghost))
    at_once = execute(plan, scene, reach_target="MIDDLE0",
                      settings=MotorSettings(**ghost, wrist_timing="at_approach"))  # fmt: skip
    for tr in (gradual, at_once):
        assert tr.via_reached and PHASE_APPROACH in tr.path_phase
    start = at_once.path_q[0, WRIST_JOINTS]
    transport = at_once.path_q[at_once.path_phase == PHASE_TRANSPORT][:, WRIST_JOINTS]
    assert np.allclose(transport, start)
    first = np.argmax(at_once.path_phase == PHASE_APPROACH)
    w = at_once.path_q[first, WRIST_JOINTS]
    # at r at the approach's first posture, unless that step was backed off out of the object
    assert np.allclose(w, target) or np.all(np.abs(w - start) <= np.abs(target - start) + 1e-9)
    moved = gradual.path_q[gradual.path_phase == PHASE_TRANSPORT][:, WRIST_JOINTS]
    assert not np.allclose(moved, start)
    assert MotorSettings.from_config(load_config("se1b")).wrist_timing == "gradual"
    original = load_config("se1b", overrides={"profile": "original"})
    assert MotorSettings.from_config(original).wrist_timing == "at_approach"


def test_own_joint_push_direction_is_the_segments_flexion_not_perpendicular_to_the_normal():
    """contactModel = centreline (switch a): a contact's push direction is its own joint's
    axis x (point - joint) with the point on the segment's line, as the simulator's
    `ContactNode` had it. Taken from the surface point instead, a contact nearest the
    segment's start (its joint) pushed exactly along the surface (d . N = 0, slip tan 90)."""
    from ilgm.motor import MotorSettings

    settings = MotorSettings(
        enclosure_model="synergy", contact_model="centreline", palm_model="virtual",
        transport_contact="ignore", collision_model="inside", wrist_timing="at_approach",
    )  # fmt: skip
    scene = SCENES["dowel90"]
    n, tangent = 0, 0
    for plan in _random_plans(np.random.default_rng(5), 60):
        tr = execute(plan, scene, reach_target="MIDDLE0", settings=settings)
        for c in tr.contacts:
            if c.segment == "palm":
                continue
            n += 1
            tangent += abs(float(np.dot(c.normal, c.direction))) < 1e-6
    assert n > 50
    assert tangent == 0


def test_collision_model_points_lets_a_segment_cross_the_object_in_the_approach():
    """collisionModel = points: the hand moves in (transport and approach) until a segment's
    distal end or middle enters the object (the simulator's `segmentCollision`), so the
    posture the reflex starts from may have a segment whose centre line crosses the object;
    with `inside` the hand stops at the first touch of any centre line. No distal end or
    middle ends that posture deeper than the tolerance."""
    from ilgm.motor import MotorSettings
    from ilgm.motor.trial import PHASE_ENCLOSURE

    scene = SCENES["dowel0"]
    solid = scene.object_solid()
    tol = DEFAULT_SETTINGS.penetration_tolerance
    base = dict(enclosure_model="synergy", contact_model="centreline", palm_model="virtual")
    crossing = {"inside": 0, "points": 0}
    for plan in _random_plans(np.random.default_rng(5), 60):
        for model in crossing:
            tr = execute(plan, scene, reach_target="MIDDLE0",
                         settings=MotorSettings(**base, collision_model=model))  # fmt: skip
            if tr.outcome != "contact":
                continue
            last = np.flatnonzero(tr.path_phase != PHASE_ENCLOSURE)[-1]  # the reflex's start
            segs = segment_endpoints(tr.path_q[last])
            for i in HAND_SEGMENTS:
                a, b = segs[i]
                gap = capsule_contact(a, b, 0.0, solid).gap
                if model == "points":
                    for x in (b, 0.5 * (a + b)):
                        assert solid.signed_distance(x)[0] >= -tol - 1e-9
                else:
                    assert gap >= -tol - 1e-9
                crossing[model] += gap < -tol - 1.0
    assert crossing["inside"] == 0 and crossing["points"] > 0


def test_hand_model_switch_o_moves_the_simulators_fanned_fingers():
    """handModel (switch o) = simulator: the trial runs on the simulator's hand geometry (its
    fingers fanned, each flexing about its own axis): the same plan ends elsewhere, and the
    trial says which hand it ran on; the profile `original` selects it."""
    from ilgm.body.arm_hand import SEGMENT_INDEX
    from ilgm.config import load_config
    from ilgm.motor import MotorSettings

    scene = Scene(Cylinder(100.0, 698.0, (0.0, -444.6, 471.6), sides=6))
    rng = np.random.default_rng(11)
    sim = MotorSettings(hand_model="simulator")
    differ = 0
    for plan in _random_plans(rng, 20):
        a = execute(plan, scene, reach_target="MIDDLE0")
        b = execute(plan, scene, reach_target="MIDDLE0", settings=sim)
        assert a.hand == "ours" and b.hand == "simulator"
        ea = segment_endpoints(a.q_final)[SEGMENT_INDEX["little_distal"]]
        eb = segment_endpoints(b.q_final, "simulator")[SEGMENT_INDEX["little_distal"]]
        differ += np.abs(ea - eb).max() > 1.0
    assert differ >= 15
    assert MotorSettings.from_config(load_config("se3a")).hand_model == "ours"
    original = load_config("se3a", overrides={"profile": "original"})
    assert MotorSettings.from_config(original).hand_model == "simulator"


def test_reach_model_simulator_jumps_then_blends_back_toward_the_last_free_posture():
    """reachModel = simulator (switch q, the simulator's REACH2): at most REACH2_TICKS
    approach postures (one a tick); an approach that met the object ends free of it, blended
    back toward the last free posture (no capsule inside), not at a first touch reached in
    small steps; the same plans move otherwise than the straight approach; `original` selects
    it."""
    from ilgm.config import SimulationConfig, load_config
    from ilgm.motor import MotorSettings
    from ilgm.motor.transport import REACH2_TICKS
    from ilgm.motor.trial import PHASE_APPROACH, PHASE_TRANSPORT

    scene = Scene(Cylinder(100.0, 698.0, (0.0, -444.6, 471.6), sides=6))
    solid = scene.object.solid()
    # the transport passing through the object (as the simulator's REACH1), so that every
    # plan has an approach
    straight = MotorSettings(transport_contact="ignore")
    jump = MotorSettings(transport_contact="ignore", reach_model="simulator")
    met = differ = free = 0
    for plan in _random_plans(np.random.default_rng(5), 30):
        a = execute(plan, scene, reach_target="MIDDLE0", settings=straight)
        b = execute(plan, scene, reach_target="MIDDLE0", settings=jump)
        steps_a = int(np.sum(a.path_phase == PHASE_APPROACH))
        steps_b = int(np.sum(b.path_phase == PHASE_APPROACH))
        assert steps_b <= REACH2_TICKS
        differ += steps_a != steps_b or not np.allclose(a.q_final, b.q_final)
        if b.outcome != "contact" or steps_b == 0:  # (a transport that touched: no approach)
            continue
        met += 1
        q = b.path_q[np.flatnonzero(b.path_phase == PHASE_APPROACH)[-1]]
        segs = segment_endpoints(q)
        gaps = [capsule_contact(segs[i, 0], segs[i, 1], SEGMENT_RADIUS[i], solid).gap
                for i in HAND_SEGMENTS]  # fmt: skip
        via = b.path_q[np.flatnonzero(b.path_phase == PHASE_TRANSPORT)[-1]]
        # free, or (a via posture inside the object, where the transport left the hand) back
        # at the via posture itself: the simulator's loop would not end there
        assert min(gaps) >= -1e-9 or np.allclose(q, via, atol=1e-9)
        free += min(gaps) >= -1e-9
    assert met >= 10 and free >= 5 and differ >= 15
    assert MotorSettings.from_config(SimulationConfig(reachModel="simulator")).steps()[-2]
    for profile, value in (("paper", "straight"), ("original", "simulator")):
        config = load_config("se3a", overrides={"profile": profile})
        assert MotorSettings.from_config(config).reach_model == value
