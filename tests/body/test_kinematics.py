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


def test_positive_flexion_curls_fingers_toward_the_palm():
    q = zero_posture()
    q[JOINT_NAMES.index("index_mcp")] = np.radians(45)
    segs = dict(zip(SEGMENT_NAMES, segment_endpoints(q), strict=True))
    assert segs["index_distal"][1][1] < -800  # below the palm plane (palm faces -y)
    q = zero_posture()
    q[JOINT_NAMES.index("elbow")] = np.radians(45)
    assert effector_position(q, "INDEX2")[1] > -800  # elbow flexion raises the hand


@pytest.mark.parametrize("code", REACH_TARGETS)
def test_arm_jacobian_matches_finite_differences(code):
    rng = np.random.default_rng(hash(code) % 2**32)
    for _ in range(20):
        q = random_posture(rng)
        jac = arm_jacobian(q, code)
        fd = np.empty((3, 4))
        h = 1e-6
        for c in range(4):
            qp, qm = q.copy(), q.copy()
            qp[c] += h
            qm[c] -= h
            fd[:, c] = (
                effector_position(np.clip(qp, LOWER, UPPER), code)
                - effector_position(np.clip(qm, LOWER, UPPER), code)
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
