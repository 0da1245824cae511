"""The body, the object and the table as MJCF, written from ilgm.body and ilgm.world.

No number of the geometry is copied here: each joint of `ilgm.body.JOINTS` becomes a MuJoCo
body at the joint's offset in its parent's frame with one hinge about the joint's axis (the
same recursion as ilgm.body.kinematics: rot_j = rot_parent R(axis_j, q_j), pos_j = pos_parent
+ rot_parent offset_j), and each segment of `ilgm.body.SEGMENTS` a capsule in its joint's
body from its start to its end. The objects are their `Solid` records (the dodecahedron's
vertices as a convex mesh, the cube's half extents, the dowel's radius and half length) and
the table its slab. Lengths pass through `ilgm.physics_engine.units.to_m` once.

The frame is the paper's: y up, so gravity points along -y. MuJoCo's renderer assumes a
right-handed frame, so its pictures are the mirror image of the paper's left-handed one
(docs/body.md, "Frame").

The shoulder rides on a vertical slide (`LIFT_JOINT`), the lift test's rig; at 0 the body is
exactly ilgm's.

Contacts: the hand and arm touch the object and the table, the object touches the table; the
body does not touch itself (ilgm's movement never checks a finger against another, so a
posture it produced may overlap itself).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ilgm.body.arm_hand import JOINTS, SEGMENTS, SHOULDER, hand_geometry
from ilgm.physics_engine.params import DEFAULT_PARAMS, LiftParams
from ilgm.physics_engine.units import to_m
from ilgm.world.objects import Cube, Cylinder, Sphere
from ilgm.world.scene import Scene
from ilgm.world.solids import KIND_BOX, KIND_CYLINDER, KIND_POLYTOPE

if TYPE_CHECKING:  # mujoco is optional (the physics extra) and loads with a model
    import mujoco

# Collision bits: (contype, conaffinity) so that two geoms collide when either one's type
# meets the other's affinity.
_BODY, _OBJECT, _TABLE, _ARM_APART = 1, 2, 4, 8
_COLLIDE = {
    "body": (_BODY, _OBJECT | _TABLE),
    # the arm when it may not hold (arm_holds False): it meets the table, never the object
    "arm apart": (_ARM_APART, _TABLE),
    "object": (_OBJECT, _BODY | _TABLE),
    "table": (_TABLE, _BODY | _OBJECT),
}
_RGBA = {
    "arm": "0.85 0.70 0.60 1",
    "palm": "0.90 0.75 0.65 1",
    "finger": "0.95 0.78 0.68 1",
    "thumb": "0.95 0.72 0.62 1",
    "object": "0.30 0.50 0.85 1",
    "table": "0.55 0.40 0.25 1",
}

SHOULDER_BODY = "shoulder"  # the body the arm hangs from, on the lift test's slide
LIFT_JOINT = "lift"  # the slide (the test rig's, not one of the body's 19 joints)
OBJECT_BODY = "object"
OBJECT_JOINT = "object"
OBJECT_GEOM = "object"
TABLE_GEOM = "table"


def _v(x) -> str:
    return " ".join(repr(float(a)) for a in np.ravel(x))


def _quat(rot: np.ndarray) -> np.ndarray:
    """The unit quaternion (w, x, y, z) of a rotation matrix (Shepperd's method)."""
    m = np.asarray(rot, dtype=np.float64)
    t = np.trace(m)
    if t > 0:
        s = 2.0 * np.sqrt(t + 1.0)
        q = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    else:
        i = int(np.argmax(np.diag(m)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + m[i, i] - m[j, j] - m[k, k])
        q = [0.0, 0.0, 0.0, 0.0]
        q[0] = (m[k, j] - m[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (m[j, i] + m[i, j]) / s
        q[1 + k] = (m[k, i] + m[i, k]) / s
    q = np.array(q)
    return q / np.linalg.norm(q)


def _collide(role: str) -> str:
    ct, ca = _COLLIDE[role]
    return f'contype="{ct}" conaffinity="{ca}"'


def _digit(group: str) -> bool:
    return group in ("finger", "thumb")


def _welded(jt, arm: str) -> bool:
    return arm == "welded" and not _digit(jt.group)


def _body_xml(p: LiftParams, hand: str = "ours", arm_holds: bool = True, arm: str = "servo") -> str:
    """The arm and hand (of the hand model `hand`): nested bodies, one hinge each, capsules,
    parents first. `arm_holds` False: the upper arm and forearm pass through the object.
    `arm` "welded": the shoulder's, elbow's and wrist's bodies have no joint (the lift test
    turns them to the posture through their body_quat)."""
    g = hand_geometry(hand)
    children: dict[int, list[int]] = {}
    for j, jt in enumerate(JOINTS):
        children.setdefault(jt.parent, []).append(j)
    segs: dict[int, list[int]] = {}
    for i, sg in enumerate(SEGMENTS):
        segs.setdefault(sg.joint, []).append(i)

    def role(sg) -> str:
        return "arm apart" if sg.part == "arm" and not arm_holds else "body"

    def body(j: int, depth: int) -> list[str]:
        jt = JOINTS[j]
        pad = "  " * depth
        kind = "digit" if _digit(jt.group) else "arm"
        lo, hi = np.radians(jt.lower_deg), np.radians(jt.upper_deg)
        out = [f'{pad}<body name="{jt.name}" pos="{_v(to_m(g.joint_offset[j]))}" gravcomp="1">']
        if not _welded(jt, arm):
            out.append(
                f'{pad}  <joint name="{jt.name}" type="hinge" axis="{_v(g.joint_axis[j])}" '
                f'range="{_v((lo, hi))}" armature="{getattr(p, kind + "_armature_kg_m2")!r}"/>'
            )
        for i in segs.get(j, []):
            sg = SEGMENTS[i]
            a, b = to_m(g.segment_start[i]), to_m(g.segment_end[i])
            out.append(
                f'{pad}  <geom name="{sg.name}" type="capsule" fromto="{_v(a)} {_v(b)}" '
                f'size="{to_m(sg.radius)!r}" rgba="{_RGBA[sg.part]}" {_collide(role(sg))}/>'
            )
        for c in children.get(j, []):
            out.extend(body(c, depth + 1))
        out.append(f"{pad}</body>")
        return out

    # The test rig, not the body: the shoulder rides on a vertical slide that the lift test
    # drives (a moved mocap body would teleport the arm, and friction, which acts on
    # velocities, would not carry the object along). At 0 it is ilgm's shoulder.
    lines = [
        f'    <body name="{SHOULDER_BODY}" pos="{_v(to_m(SHOULDER))}">',
        f'      <joint name="{LIFT_JOINT}" type="slide" axis="0 1 0" '
        f'armature="{p.lift_armature_kg!r}"/>',
    ]
    for root in children[-1]:
        lines.extend(body(root, 3))
    lines.append("    </body>")
    return "\n".join(lines)


def _actuators_xml(p: LiftParams, arm: str = "servo") -> str:
    """A position servo on every joint: the posture is held, the digits squeeze."""
    out = []
    for jt in JOINTS:
        if _welded(jt, arm):
            continue
        kind = "digit" if _digit(jt.group) else "arm"
        kp = getattr(p, f"{kind}_kp_nm_rad")
        kv = getattr(p, f"{kind}_kv_nms_rad")
        out.append(f'    <position name="{jt.name}" joint="{jt.name}" kp="{kp!r}" kv="{kv!r}"/>')
    out.append(
        f'    <position name="{LIFT_JOINT}" joint="{LIFT_JOINT}" kp="{p.lift_kp_n_m!r}" '
        f'kv="{p.lift_kv_ns_m!r}"/>'
    )
    return "\n".join(out)


def _object_xml(obj: Sphere | Cube | Cylinder) -> tuple[str, str]:
    """(asset, body) of the free object, from its Solid record."""
    s = obj.solid()
    head = (
        f'    <body name="{OBJECT_BODY}" pos="{_v(to_m(s.center))}">\n'
        f'      <freejoint name="{OBJECT_JOINT}"/>\n'
    )
    common = f'name="{OBJECT_GEOM}" rgba="{_RGBA["object"]}" {_collide("object")}'
    asset = ""
    if s.kind == KIND_POLYTOPE:
        verts = to_m(s.vertices @ s.rotation.T)
        asset = f'    <mesh name="dodecahedron" vertex="{_v(verts)}"/>\n'
        geom = f'<geom type="mesh" mesh="dodecahedron" {common}/>'
    elif s.kind == KIND_BOX:
        geom = (
            f'<geom type="box" size="{_v(to_m(s.dims))}" quat="{_v(_quat(s.rotation))}" {common}/>'
        )
    elif s.kind == KIND_CYLINDER:
        radius, half = to_m(s.dims[0]), to_m(s.dims[1])
        axis = s.rotation[:, 0]  # the dowel's axis is its local x (ilgm.world.objects)
        geom = (
            f'<geom type="cylinder" fromto="{_v(-half * axis)} {_v(half * axis)}" '
            f'size="{radius!r}" {common}/>'
        )
    else:  # pragma: no cover - the three kinds are all there are
        raise ValueError(f"no MJCF for solid kind {s.kind!r} of {obj!r}")
    return asset, head + f"      {geom}\n    </body>"


def scene_mjcf(
    scene: Scene | None = None,
    params: LiftParams = DEFAULT_PARAMS,
    *,
    table: bool = True,
    hand: str = "ours",
    arm_holds: bool = True,
    arm: str = "servo",
) -> str:
    """The MJCF of the body (and of the scene's object, free, and table, fixed, when given).

    `table` False leaves the table out (the lift test: the hand alone must carry the object);
    `hand` is the hand model (handModel) whose geometry the body takes; `arm_holds` False
    lets the upper arm and forearm pass through the object (a grasp held by the hand alone,
    successModel physics: docs/decisions.md "The physics success model"); `arm` "welded"
    fixes the arm's seven joints (their bodies keep no hinge, no servo).
    """
    if arm not in ("servo", "welded"):
        raise ValueError(f"scene_mjcf: arm must be 'servo' or 'welded', got {arm!r}")
    if scene is not None and not isinstance(scene, Scene):
        raise TypeError(f"scene_mjcf: scene must be an ilgm.world.Scene or None, got {scene!r}")
    if not isinstance(params, LiftParams):
        raise TypeError(f"scene_mjcf: params must be a LiftParams, got {params!r}")
    p = params
    asset, obj_body, table_geom = "", "", ""
    if scene is not None:
        asset, obj_body = _object_xml(scene.object)
        if table and scene.table is not None:
            t = scene.table.solid()
            table_geom = (
                f'    <geom name="{TABLE_GEOM}" type="box" pos="{_v(to_m(t.center))}" '
                f'size="{_v(to_m(t.dims))}" rgba="{_RGBA["table"]}" {_collide("table")}/>'
            )
    friction = f"{p.friction!r} {p.torsional_friction_m!r} 0.0001"
    return f"""<mujoco model="ilgm">
  <compiler angle="radian" autolimits="true" boundmass="1e-6" boundinertia="1e-12"/>
  <option timestep="{p.timestep_s!r}" gravity="0 {-p.gravity_m_s2!r} 0"
          integrator="implicitfast" cone="{p.cone}" impratio="{p.impratio!r}"
          noslip_iterations="{int(p.noslip_iterations)}"/>
  <visual><global offwidth="1280" offheight="960"/></visual>
  <default>
    <geom density="{p.body_density_kg_m3!r}" friction="{friction}" condim="4"
          solref="{p.solref_timeconst_s!r} 1"/>
  </default>
  <asset>
{asset}  </asset>
  <worldbody>
    <light pos="0 1 -0.5" dir="0 -1 0.5" directional="true"/>
{_body_xml(p, hand, arm_holds, arm)}
{obj_body.replace('rgba="', f'density="{p.object_density_kg_m3!r}" rgba="', 1)}
{table_geom}
  </worldbody>
  <actuator>
{_actuators_xml(p, arm)}
  </actuator>
</mujoco>
"""


def build_model(
    scene: Scene | None = None,
    params: LiftParams = DEFAULT_PARAMS,
    *,
    table: bool = True,
    hand: str = "ours",
    arm_holds: bool = True,
    arm: str = "servo",
) -> mujoco.MjModel:
    """The compiled `mujoco.MjModel` of `scene_mjcf`."""
    import mujoco

    xml = scene_mjcf(scene, params, table=table, hand=hand, arm_holds=arm_holds, arm=arm)
    return mujoco.MjModel.from_xml_string(xml)


__all__ = [
    "OBJECT_BODY",
    "OBJECT_GEOM",
    "OBJECT_JOINT",
    "LIFT_JOINT",
    "SHOULDER_BODY",
    "TABLE_GEOM",
    "build_model",
    "scene_mjcf",
]
