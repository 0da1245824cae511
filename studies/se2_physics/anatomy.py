"""What one SE2 trial's mechanics did: the faces touched, what stopped each digit, where the
thumb ended (issue 31, item 4). Shared by ``ceiling.py`` (counts, pictures) and ``judged.py``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ilgm.body.arm_hand import DIGIT_JOINTS, DIGITS, SEGMENTS, UPPER
from ilgm.body.kinematics import segment_endpoints
from ilgm.world.contact import capsule_gap

TOUCH = 1.0  # the movement's touch tolerance (MotorSettings.touch_tolerance), su
FACES = ("top", "bottom", "+x", "-x", "far", "near")  # +y, -y, +x, -x, +z, -z (outward)
_AXES = {("y", 1): "top", ("y", -1): "bottom", ("x", 1): "+x", ("x", -1): "-x"}
_AXES |= {("z", 1): "far", ("z", -1): "near"}
_DIGIT_SEGMENTS = {d: [i for i, sg in enumerate(SEGMENTS) if sg.digit == d] for d in DIGITS}


def face_of(normal, tol: float = 0.99) -> str:
    """The cube face of a contact whose normal points into the object (``Contact.normal``):
    the face the outward normal is within acos(tol) of, else "edge" (an edge or a vertex)."""
    n = -np.asarray(normal, dtype=float)
    a = int(np.argmax(np.abs(n)))
    if abs(n[a]) < tol:
        return "edge"
    return _AXES[("xyz"[a], int(np.sign(n[a])))]


def pair_kind(normals) -> str:
    """The best-opposed pair of contacts on the cube: "opposite" (normals > 90 degrees apart:
    the necessary condition's test), "adjacent" (90 degrees within 1e-9: fails it),
    "same" (one face, or < 90 degrees), or "single" / "none"."""
    n = np.asarray(normals, dtype=float).reshape(-1, 3)
    if len(n) == 0:
        return "none"
    if len(n) == 1:
        return "single"
    d = float(np.min((n @ n.T)[np.triu_indices(len(n), 1)]))
    if d < 0.0:
        return "opposite"
    return "adjacent" if d < 1e-9 else "same"


@dataclass(frozen=True)
class DigitEnd:
    digit: str
    stop: str  # "cube", "table", "limit", "free" (stopped by nothing: the reflex's steps)
    flexion: float  # the digit's joints' sum over their upper limits' sum, 0 open .. 1 full
    tip: np.ndarray  # the distal segment's end, world


def digit_ends(q, scene, hand: str = "ours") -> list[DigitEnd]:
    """What stopped each digit in the final posture ``q``: a segment of it touching the cube
    (within the touch tolerance), else the table, else every joint at its limit, else none."""
    ends = segment_endpoints(q, hand)
    obj = scene.object.solid().geometry()[0]
    tab = None if scene.table is None else scene.table.solid().geometry()[0]
    out = []
    for d in DIGITS:
        segs = _DIGIT_SEGMENTS[d]
        joints = list(DIGIT_JOINTS[d])

        def gap(g, segs=segs):
            return min(
                capsule_gap(g, *ends[i, 0], *ends[i, 1], SEGMENTS[i].radius, np.inf)[0]
                for i in segs
            )

        if gap(obj) <= TOUCH:
            stop = "cube"
        elif tab is not None and gap(tab) <= TOUCH:
            stop = "table"
        elif all(q[j] >= UPPER[j] - 1e-9 for j in joints):
            stop = "limit"
        else:
            stop = "free"
        flex = float(np.sum(q[joints]) / np.sum(UPPER[joints]))
        out.append(DigitEnd(d, stop, flex, ends[segs[-1], 1].copy()))
    return out


def thumb_place(tip, scene) -> str:
    """Where the thumb's tip ended against the cube: "beside" (below the cube's top, off its
    footprint: at a side face's height), "above" (over its top), "below" (under its bottom,
    SE2b), or "away" (more than a cube side from it)."""
    c = np.asarray(scene.center, dtype=float)
    h = scene.object.side / 2.0
    rel = np.asarray(tip, dtype=float) - c
    if np.max(np.abs(rel)) > 3 * h:
        return "away"
    if rel[1] > h:
        return "above"
    if rel[1] < -h:
        return "below"
    return "beside"
