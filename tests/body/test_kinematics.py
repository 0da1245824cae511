import numpy as np
import pytest

from ilgm.body import (
    JOINT_NAMES,
    JOINTS,
    REACH_TARGETS,
    SEGMENT_NAMES,
    arm_jacobian,
    effector_position,
    forward_kinematics,
    segment_endpoints,
    zero_posture,
)
from ilgm.body.arm_hand import LOWER, N_JOINTS, UPPER, check_posture, reach_target_point


def random_posture(rng):
    return rng.uniform(LOWER, UPPER)


def test_nineteen_named_joints_with_limits():
    assert len(JOINT_NAMES) == 19 == len(set(JOINT_NAMES))
    assert all(j.lower_deg < j.upper_deg for j in JOINTS)
    groups = [j.group for j in JOINTS]
    assert groups.count("arm") == 4 and groups.count("wrist") == 3
    assert groups.count("finger") == 8 and groups.count("thumb") == 4
    assert len(SEGMENT_NAMES) == len(set(SEGMENT_NAMES))


def test_zero_posture_matches_the_original_simulator():
    segs = dict(zip(SEGMENT_NAMES, segment_endpoints(zero_posture()), strict=True))
    np.testing.assert_allclose(segs["upper_arm"][0], [0, 0, -750])
    np.testing.assert_allclose(segs["upper_arm"][1], [0, -800, -750])  # hanging down
    np.testing.assert_allclose(segs["forearm"][1], [0, -800, -50])  # horizontal along +z
    d = segs["index_distal"][1] - segs["index_proximal"][0]
    assert d[2] > 0 and abs(d[0]) < 1e-9 and abs(d[1]) < 1e-9  # fingers straight along +z
    t = segs["thumb_distal"][1] - segs["thumb_metacarpal"][0]
    assert t[0] < 0 and abs(t[2]) < 1e-9  # thumb out along -x
    rot, _ = forward_kinematics(zero_posture())
    np.testing.assert_allclose(rot[JOINT_NAMES.index("wrist_heading")] @ [0, -1, 0], [0, -1, 0])


def test_simulator_hand_is_the_simulators_in_its_start_posture():
    """handModel = simulator: the segments of the simulator's hand as its BABBLE starts
    (studies/simulator/driver/HandDump.java, hand_dump.txt: erharm.seg after
    Hand.adjustHand, wrist at (0, -800, -50)); ours differs (parallel fingers)."""
    dumped = {  # segment: (joint position, limb position), from hand_dump.txt
        "index_proximal": ((-34.533, -800, 106), (-50.533, -800, 193)),
        "index_distal": ((-50.533, -800, 193), (-59.533, -800, 269)),
        "middle_proximal": ((10.233, -800, 109), (15.233, -800, 217)),
        "middle_distal": ((15.233, -800, 217), (26.233, -800, 306)),
        "ring_proximal": ((34.767, -800, 102), (56.767, -800, 193)),
        "ring_distal": ((56.767, -800, 193), (86.767, -800, 272)),
        "little_proximal": ((62.533, -800, 94), (94.533, -800, 139)),
        "little_distal": ((94.533, -800, 139), (133.533, -800, 189)),
        "thumb_metacarpal": ((-35, -800, -40), (-133, -800, -40)),
        "thumb_proximal": ((-133, -800, -40), (-223, -800, -40)),
        "thumb_distal": ((-223, -800, -40), (-273, -800, -40)),
    }
    sim = dict(zip(SEGMENT_NAMES, segment_endpoints(zero_posture(), "simulator"), strict=True))
    ours = dict(zip(SEGMENT_NAMES, segment_endpoints(zero_posture()), strict=True))
    for name, ends in dumped.items():
        np.testing.assert_allclose(sim[name], ends, atol=1e-3, err_msg=name)
    assert np.abs(ours["little_distal"] - sim["little_distal"]).max() > 50
    # each simulator phalanx flexes about its own axis, toward the palm
    q = zero_posture()
    q[JOINT_NAMES.index("little_mcp")] = np.radians(30)
    bent = dict(zip(SEGMENT_NAMES, segment_endpoints(q, "simulator"), strict=True))
    a, b = sim["little_proximal"], bent["little_proximal"]
    np.testing.assert_allclose(a[0], b[0], atol=1e-9)
    assert b[1][1] < -800 and abs(np.linalg.norm(b[1] - b[0]) - np.linalg.norm(a[1] - a[0])) < 1e-9
    # the fanned finger stays in its own plane: the tip's sideways-forward direction is kept
    d0, d1 = a[1] - a[0], b[1] - b[0]
    assert abs(d0[0] * d1[2] - d0[2] * d1[0]) < 1e-9
    with pytest.raises(ValueError, match="hand model"):
        segment_endpoints(zero_posture(), "robot")


def test_positive_flexion_curls_fingers_toward_the_palm():
    q = zero_posture()
    q[JOINT_NAMES.index("index_mcp")] = np.radians(45)
    segs = dict(zip(SEGMENT_NAMES, segment_endpoints(q), strict=True))
    assert segs["index_distal"][1][1] < -800  # below the palm plane (palm faces -y)
    q = zero_posture()
    q[JOINT_NAMES.index("elbow")] = np.radians(45)
    assert effector_position(q, "INDEX2")[1] > -800  # elbow flexion raises the hand


@pytest.mark.parametrize("hand", ["ours", "simulator"])
@pytest.mark.parametrize("code", REACH_TARGETS)
def test_arm_jacobian_matches_finite_differences(code, hand):
    rng = np.random.default_rng(hash(code) % 2**32)
    for _ in range(20):
        q = random_posture(rng)
        jac = arm_jacobian(q, code, hand)
        fd = np.empty((3, 4))
        h = 1e-6
        for c in range(4):
            qp, qm = q.copy(), q.copy()
            qp[c] += h
            qm[c] -= h
            fd[:, c] = (
                effector_position(np.clip(qp, LOWER, UPPER), code, hand)
                - effector_position(np.clip(qm, LOWER, UPPER), code, hand)
            ) / (qp[c] - qm[c])
        rel = np.linalg.norm(jac - fd) / np.linalg.norm(fd)
        assert rel < 1e-5, (code, rel)


def test_reach_target_codes():
    j, p = reach_target_point("INDEX0")
    assert JOINT_NAMES[j] == "index_mcp" and np.allclose(p, 0)
    j, p = reach_target_point("THUMB2")
    assert JOINT_NAMES[j] == "thumb_ip" and np.linalg.norm(p) > 0
    for bad in ("INDEX3", "RING1", "", "index1", None):
        with pytest.raises(ValueError, match="Reach2Target"):
            reach_target_point(bad)


def test_bad_postures_raise_naming_the_joint():
    q = zero_posture()
    q[JOINT_NAMES.index("elbow")] = np.radians(120)
    with pytest.raises(ValueError, match="elbow"):
        check_posture(q)
    q = zero_posture()
    q[3] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        forward_kinematics(q)
    with pytest.raises(ValueError, match="19"):
        forward_kinematics(np.zeros(N_JOINTS - 1))
