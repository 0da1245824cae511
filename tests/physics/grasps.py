"""Hand-built grasps for the lift tests: postures found against the objects by inverse
kinematics and by closing joints until they touch, each checked by ilgm's own contact query
(the segments that touch are the ones the grasp's name says, and no others)."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.optimize import least_squares

from ilgm.body import JOINT_NAMES, SEGMENT_NAMES, segment_endpoints
from ilgm.body.arm_hand import LOWER, SEGMENTS, UPPER
from ilgm.world import Cube, Scene, Sphere, capsule_contact
from ilgm.world.contact import capsule_gap

J = {n: i for i, n in enumerate(JOINT_NAMES)}
S = {n: i for i, n in enumerate(SEGMENT_NAMES)}
HAND = [i for i, sg in enumerate(SEGMENTS) if sg.part != "arm"]
TOUCH = 0.5  # a segment within this gap (body units) touches, ilgm's tolerance halved
CLEAR = 5.0  # a segment that is not part of the grasp stays at least this far away


@dataclass(frozen=True)
class Grasp:
    name: str
    q: np.ndarray
    scene: Scene
    touching: tuple[str, ...]  # the segments within TOUCH of the object, by ilgm's query
    gaps: dict[str, float]


def gaps(q: np.ndarray, scene: Scene, only: list[str] | None = None) -> dict[str, float]:
    """ilgm's skin-to-surface gap (body units) of every segment, or of those named in `only`
    (ilgm.world's capsule query, the one the movement uses)."""
    ends = segment_endpoints(q)
    geom = _geometry(scene)
    names = SEGMENT_NAMES if only is None else only
    return {
        n: float(
            capsule_gap(geom, *ends[S[n], 0], *ends[S[n], 1], SEGMENTS[S[n]].radius, np.inf)[0]
        )
        for n in names
    }


@lru_cache(maxsize=512)
def _geometry(scene: Scene):
    return scene.object.solid().geometry()[0]


def normal_at(q: np.ndarray, scene: Scene, segment: str) -> np.ndarray:
    ends = segment_endpoints(q)
    i = S[segment]
    return capsule_contact(ends[i, 0], ends[i, 1], SEGMENTS[i].radius, scene.object.solid()).normal


def grasp(name: str, q: np.ndarray, scene: Scene) -> Grasp:
    g = gaps(q, scene)
    return Grasp(name, q, scene, tuple(n for n, v in g.items() if v <= TOUCH), g)


def _tip(q: np.ndarray, segment: str) -> np.ndarray:
    return segment_endpoints(q)[S[segment], 1]


# --- the antipodal pinch of the cube: the index's pad on the far face, the thumb's on the near
_INDEX_PINCH_DEG = {"index_mcp": 40.0, "index_dip": 50.0}  # the distal segment points down
_THUMB = [J[n] for n in ("thumb_rotation", "thumb_cmc", "thumb_mcp", "thumb_ip")]
_THUMB_START = np.radians([80.0, 20.0, 40.0, 40.0])
_PINCHING = ("index_distal", "thumb_distal")
_PAD = 0.75  # where along the index's distal segment its pad touches (0 its joint, 1 the tip)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _pad(q: np.ndarray, segment: str) -> tuple[np.ndarray, np.ndarray]:
    a, b = segment_endpoints(q)[S[segment]]
    return a + _PAD * (b - a), _unit(b - a)


def cube_pinch(side: float = 66.0) -> Grasp:
    """The pads of the index's and the thumb's distal segments on opposite faces of the cube
    (faces normal to z): the index (explicit angles, its distal segment pointing down, its pad
    on the face) pushes back (-z) on the far face; the thumb's tip, placed by inverse
    kinematics opposite the index's pad, forward (+z) on the near one."""
    h = side / 2.0
    r_i, r_t = SEGMENTS[S["index_distal"]].radius, SEGMENTS[S["thumb_distal"]].radius
    base = np.zeros(19)
    for n, v in _INDEX_PINCH_DEG.items():
        base[J[n]] = np.radians(v)
    pad, _ = _pad(base, "index_distal")
    cube = Cube(side, tuple(pad - [0.0, 0.0, h + r_i]))
    target = np.asarray(cube.center) - [0.0, 0.0, h + r_t]  # the tip's centre: its cap touches

    def posture(x):
        q = base.copy()
        q[_THUMB] = x
        return q

    def residual(x):
        q = posture(x)
        tip = segment_endpoints(q)[S["thumb_distal"], 1]
        g = gaps(q, Scene(cube))
        clear = [max(0.0, 2 * CLEAR - v) for k, v in g.items() if k not in _PINCHING]
        return np.concatenate([tip - target, clear, 0.05 * (x - _THUMB_START)])

    sol = least_squares(
        residual, _THUMB_START, bounds=(LOWER[_THUMB], UPPER[_THUMB]), xtol=1e-12, ftol=1e-12
    )
    return grasp("cube pinch", posture(sol.x), Scene(cube))


def pinch_thumb_off(pinch: Grasp, open_deg: float = 30.0) -> Grasp:
    """The same pinch with the thumb moved off the cube: its two distal flexions opened by
    `open_deg` each, the index as it was."""
    q = pinch.q.copy()
    for n in ("thumb_mcp", "thumb_ip"):
        q[J[n]] = max(LOWER[J[n]], q[J[n]] - np.radians(open_deg))
    return grasp("cube pinch, thumb off", q, pinch.scene)


# --- the sphere: the palm on it and the digits closed until they touch (an enclosure)
_CLOSE_ORDER = {
    "index": ("index_mcp", "index_dip"),
    "middle": ("middle_mcp", "middle_dip"),
    "ring": ("ring_mcp", "ring_dip"),
    "little": ("little_mcp", "little_dip"),
    "thumb": ("thumb_rotation", "thumb_cmc", "thumb_mcp", "thumb_ip"),
}


def _moved(joint: int) -> list[str]:
    from ilgm.body.arm_hand import SUBTREE_N_SEGMENTS, SUBTREE_SEGMENTS

    return [SEGMENT_NAMES[i] for i in SUBTREE_SEGMENTS[joint, : SUBTREE_N_SEGMENTS[joint]]]


def close_until_touch(q: np.ndarray, scene: Scene, joint: str) -> np.ndarray:
    """Flex `joint` until a segment it moves touches the object (bisected to a gap in
    [0, TOUCH]) or its upper limit."""
    j = J[joint]
    moved = _moved(j)

    def touching(x: float) -> float:
        qq = q.copy()
        qq[j] = x
        return min(gaps(qq, scene, moved).values())

    lo, hi = q[j], UPPER[j]
    if touching(lo) <= TOUCH:  # touching already
        return q.copy()
    if touching(hi) > 0.0:
        out = q.copy()
        out[j] = hi
        return out
    for x in np.linspace(lo, hi, 100):  # the first step that reaches the object
        if touching(x) <= TOUCH:
            hi = x
            break
        lo = x
    for _ in range(60):  # bisect back out of the object onto its surface
        if touching(hi) >= 0.0:
            break
        mid = (lo + hi) / 2
        if touching(mid) > TOUCH:
            lo = mid
        else:
            hi = mid
    out = q.copy()
    out[j] = hi
    return out


def palm_center(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """ilgm's palm centre (mean of the index and little knuckles and the wrist) and the unit
    palm normal out of the palm."""
    from ilgm.body import forward_kinematics
    from ilgm.body.arm_hand import HAND_JOINT, PALM_NORMAL_LOCAL

    rot, pos = forward_kinematics(q)
    c = (pos[J["index_mcp"]] + pos[J["little_mcp"]] + pos[J["wrist_bank"]]) / 3
    return c, rot[HAND_JOINT] @ PALM_NORMAL_LOCAL


def _place_against(q, make_scene, origin, direction, segments) -> Scene:
    """The object moved along `direction` from `origin` until the nearest of `segments`
    touches it (bisection on the object's distance)."""

    def nearest(t):
        sc = make_scene(origin + t * direction)
        return min(gaps(q, sc, segments).values())

    lo, hi = 0.0, 2000.0
    for _ in range(40):
        mid = (lo + hi) / 2
        if nearest(mid) < TOUCH / 2:
            lo = mid
        else:
            hi = mid
    return make_scene(origin + hi * direction)


def sphere_enclosure(forward: float = 0.0, thumb_rotation_deg: float | None = 90.0) -> Grasp:
    """The palm down on the sphere and every digit closed around it until it touches, proximal
    joints first: a power grasp. `forward`: the sphere's centre this far ahead (toward the
    fingers) of the palm centre; `thumb_rotation_deg`: the thumb swung under the palm by this
    much first (opposition: its flexion then pushes forward against the fingers), or None to
    close its rotation until it touches too."""
    q = np.zeros(19)
    if thumb_rotation_deg is not None:
        q[J["thumb_rotation"]] = np.radians(thumb_rotation_deg)
    c, n = palm_center(q)
    c = c + forward * _unit(segment_endpoints(q)[S["middle_metacarpal"], 1] - c)
    hand = [SEGMENT_NAMES[i] for i in HAND]
    scene = _place_against(q, lambda x: Scene(Sphere(132.0, tuple(x))), c, n, hand)
    for digit, joints in _CLOSE_ORDER.items():
        for jn in joints:
            if digit == "thumb" and jn == "thumb_rotation" and thumb_rotation_deg is not None:
                continue
            q = close_until_touch(q, scene, jn)
    return grasp("sphere enclosure", q, scene)


def fingertip_touch() -> Grasp:
    """The open hand of the zero posture, the sphere straight ahead of the middle finger's
    tip (the longest digit) and touching it: one fingertip touch."""
    q = np.zeros(19)
    a, b = segment_endpoints(q)[S["middle_distal"]]
    scene = _place_against(
        q, lambda x: Scene(Sphere(132.0, tuple(x))), b, _unit(b - a), ["middle_distal"]
    )
    return grasp("fingertip touch", q, scene)
