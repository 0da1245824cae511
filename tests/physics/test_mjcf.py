"""The MJCF is ilgm's body: MuJoCo's forward kinematics puts every segment end and every
joint where ilgm.body does, at random postures; the objects and the table have ilgm's sizes."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from ilgm.body import JOINT_NAMES, SEGMENT_NAMES, forward_kinematics, segment_endpoints
from ilgm.body.arm_hand import LOWER, SEGMENTS, UPPER
from ilgm.physics.mjcf import LIFT_JOINT, OBJECT_GEOM, TABLE_GEOM, build_model, scene_mjcf
from ilgm.physics.params import LiftParams
from ilgm.physics.units import METRES_PER_UNIT, to_m, to_units
from ilgm.world import Cube, Cylinder, Scene, Sphere, Table

TOL_UNITS = 1e-6  # the bound: a millionth of a body unit


def _posed(model, q):
    data = mujoco.MjData(model)
    for name, angle in zip(JOINT_NAMES, q, strict=True):
        data.qpos[model.jnt_qposadr[model.joint(name).id]] = angle
    mujoco.mj_kinematics(model, data)
    return data


def _segment_ends(model, data) -> np.ndarray:
    """(17, 2, 3) capsule axis ends in body units, from MuJoCo's geom frames."""
    out = np.empty((len(SEGMENT_NAMES), 2, 3))
    for i, name in enumerate(SEGMENT_NAMES):
        g = model.geom(name).id
        half = model.geom_size[g, 1]
        axis = data.geom_xmat[g].reshape(3, 3)[:, 2]
        # MuJoCo turns a capsule given by fromto so that its z axis points from "to" back to
        # "from" (measured: the other sign puts every end a segment's length off)
        out[i, 0] = to_units(data.geom_xpos[g] + half * axis)
        out[i, 1] = to_units(data.geom_xpos[g] - half * axis)
    return out


def test_body_has_ilgm_joints_and_segments():
    m = build_model()
    # ilgm's 19 joints and the test rig's slide under the shoulder, each with its servo
    assert m.njnt == 20 and m.nu == 20 and m.ngeom == len(SEGMENTS)
    assert m.jnt_type[m.joint(LIFT_JOINT).id] == mujoco.mjtJoint.mjJNT_SLIDE
    for name in JOINT_NAMES:
        j = m.joint(name).id
        assert m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE
    ours = [m.joint(n).id for n in JOINT_NAMES]
    lo, hi = m.jnt_range[ours, 0], m.jnt_range[ours, 1]
    np.testing.assert_array_equal(lo, LOWER)
    np.testing.assert_array_equal(hi, UPPER)
    for sg in SEGMENTS:
        g = m.geom(sg.name).id
        assert m.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE
        assert m.geom_size[g, 0] == pytest.approx(to_m(sg.radius), rel=1e-12)
        length = np.linalg.norm(np.subtract(sg.end, sg.start))
        assert 2 * m.geom_size[g, 1] == pytest.approx(to_m(length), rel=1e-12)


@pytest.mark.parametrize("hand", ["ours", "simulator"])
def test_forward_kinematics_matches_ilgm_at_20_random_postures(hand):
    m = build_model(hand=hand)
    rng = np.random.default_rng(12)
    worst = 0.0
    for _ in range(20):
        q = rng.uniform(LOWER, UPPER)
        d = _posed(m, q)
        ends = _segment_ends(m, d)
        ours = segment_endpoints(q, hand)
        worst = max(worst, float(np.abs(ends - ours).max()))
        _, pos = forward_kinematics(q, hand)
        for j, name in enumerate(JOINT_NAMES):
            anchor = to_units(d.xanchor[m.joint(name).id])
            assert np.abs(anchor - pos[j]).max() < TOL_UNITS, name
    assert worst < TOL_UNITS, f"largest segment-end difference {worst:.3g} units"


def test_a_changed_posture_is_seen():
    # the comparison can fail: one joint off by a millidegree moves a fingertip measurably
    m = build_model()
    q = np.zeros(19)
    q[JOINT_NAMES.index("index_mcp")] = 0.5
    d = _posed(m, q + np.where(np.arange(19) == JOINT_NAMES.index("index_mcp"), 1.7e-5, 0.0))
    assert np.abs(_segment_ends(m, d) - segment_endpoints(q)).max() > TOL_UNITS


def test_objects_and_table_have_ilgm_sizes():
    table = Table(top=-420.0)
    for obj in (
        Sphere(132.0, (10.0, -350.0, 450.0)),
        Cube(66.0, (0.0, -380.0, 420.0), rotation_deg=30.0),
        Cylinder(100.0, 700.0, (0.0, -300.0, 400.0), tilt_deg=45.0),
    ):
        m = build_model(Scene(obj, table))
        d = mujoco.MjData(m)
        mujoco.mj_kinematics(m, d)
        g = m.geom(OBJECT_GEOM).id
        np.testing.assert_allclose(to_units(d.geom_xpos[g]), obj.center, atol=1e-9)
        solid = obj.solid()
        if isinstance(obj, Sphere):
            mesh = m.geom_dataid[g]
            a, n = m.mesh_vertadr[mesh], m.mesh_vertnum[mesh]
            verts = m.mesh_vert[a : a + n]  # MuJoCo recentres the mesh on its centroid
            rot = d.geom_xmat[g].reshape(3, 3)
            world = to_units(verts @ rot.T + d.geom_xpos[g])
            r = np.linalg.norm(world - obj.center, axis=1)
            np.testing.assert_allclose(r, obj.circumradius, rtol=1e-6)
            assert n == 20
        elif isinstance(obj, Cube):
            np.testing.assert_allclose(to_units(m.geom_size[g]), obj.side / 2, rtol=1e-12)
            np.testing.assert_allclose(d.geom_xmat[g].reshape(3, 3), solid.rotation, atol=1e-12)
        else:
            assert to_units(m.geom_size[g, 0]) == pytest.approx(obj.radius, rel=1e-12)
            assert to_units(2 * m.geom_size[g, 1]) == pytest.approx(obj.length, rel=1e-12)
            axis = d.geom_xmat[g].reshape(3, 3)[:, 2]
            assert abs(axis @ obj.axis) == pytest.approx(1.0, abs=1e-12)
        t = m.geom(TABLE_GEOM).id
        np.testing.assert_allclose(to_units(d.geom_xpos[t]), table.solid().center, atol=1e-9)
        np.testing.assert_allclose(to_units(m.geom_size[t]), table.solid().dims, rtol=1e-12)


def test_object_mass_is_density_times_volume():
    p = LiftParams()
    cube = Cube(66.0, (0.0, -300.0, 400.0))
    m = build_model(Scene(cube), p)
    expected = p.object_density_kg_m3 * (66.0 * METRES_PER_UNIT) ** 3
    assert m.body_mass[m.body("object").id] == pytest.approx(expected, rel=1e-9)


def test_table_left_out_on_request_and_bad_input_named():
    scene = Scene(Cube(66.0, (0.0, -380.0, 420.0)), Table(top=-413.0))
    assert TABLE_GEOM in scene_mjcf(scene) and TABLE_GEOM not in scene_mjcf(scene, table=False)
    with pytest.raises(TypeError, match="scene must be"):
        scene_mjcf("cube")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="LiftParams.friction"):
        LiftParams(friction=-1.0)
    with pytest.raises(ValueError, match="LiftParams.hold_s"):
        LiftParams(hold_s=0.0)
