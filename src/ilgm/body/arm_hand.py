"""The arm/hand of ILGM (Appendix 2, Figs. 15-16): 19 named joints, 17 named capsule segments.

Geometry and limits come from Oztop's original simulator (DESIGN, "Facts from the original
simulator"); `docs/body.md` lists every figure with its source. Lengths are in the original
simulator's units (an infant hand's wrist-to-knuckle is about 160 of them).

Frame: the paper's simulator frame, y up, x to the right of the (right) arm's body, z away from
the body. The chain is stored as plain arrays so that the compiled kinematics can walk it:
joint j has a parent joint (-1 for the shoulder base), an offset from its parent's origin in the
parent's frame, and an axis in its own frame. A segment is a capsule fixed in one joint's frame.

Positive rotation is right-handed about each stored axis; the axes are chosen so that positive
angles mean what the original's limits imply (elbow and finger flexion positive, supination
negative on the wrist's BANK joint, abduction negative on the shoulder's second joint).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import NamedTuple

import numpy as np

from ilgm.config.profiles import switch_choices

SHOULDER = np.array([0.0, 0.0, -750.0])
UPPER_ARM_LENGTH = 800.0
FOREARM_LENGTH = 700.0
ARM_RADIUS = 40.0
FINGER_RADIUS = 11.0
THUMB_RADIUS = 13.0
PALM_RADIUS = 16.0

# Finger layout in the hand frame (origin at the wrist, palm normal -y, fingers +z).
# Metacarpal (wrist to knuckle) lengths and proximal/distal phalanx lengths from the original.
_FINGERS = {
    #          knuckle x, metacarpal, proximal, distal, wrist-end x of the metacarpal
    "index": (-39.0, 162.0, 88.5, 76.5, -24.0),
    "middle": (-13.0, 159.0, 108.1, 89.7, -8.0),
    "ring": (13.0, 159.0, 93.6, 84.5, 8.0),
    "little": (39.0, 166.0, 55.2, 63.4, 24.0),
}
_THUMB_BASE = (-30.0, -8.0, 30.0)  # the thumb's carpometacarpal joint, a short base from the wrist

# The original simulator's hand as it babbles (switch handModel = simulator): `erharm.seg`
# after `Hand.adjustHand` (its `extendPalm` moves the knuckles in to 97 apart), read from the
# running simulator in its start posture (wrist at (0, -800, -50), the hand frame the world's).
# Its fingers fan out: each phalanx points its own way in the palm plane and flexes about the
# axis (0, -1, 0) x (its joint - its tip) (`Segment` axis type -1), so each finger curls in its
# own plane; ours are parallel. Per finger: the metacarpal's wrist end, the knuckle, the
# proximal and the distal phalanx as vectors. The thumb's base: THUMBin's joint (THUMB turns
# about z through the same point).
_SIMULATOR_FINGERS = {
    "index": ((8.467, 0.0, 0.0), (-34.533, 0.0, 156.0), (-16.0, 0.0, 87.0), (-9.0, 0.0, 76.0)),
    "middle": ((10.233, 0.0, 0.0), (10.233, 0.0, 159.0), (5.0, 0.0, 108.0), (11.0, 0.0, 89.0)),
    "ring": ((-10.233, 0.0, 0.0), (34.767, 0.0, 152.0), (22.0, 0.0, 91.0), (30.0, 0.0, 79.0)),
    "little": ((-20.467, 0.0, 0.0), (62.533, 0.0, 144.0), (32.0, 0.0, 45.0), (39.0, 0.0, 50.0)),
}
_SIMULATOR_THUMB_BASE = (-35.0, 0.0, 10.0)
HAND_MODELS = switch_choices("handModel")  # the switch handModel (o): its geometries
_THUMB_LENGTHS = (98.0, 90.0, 50.0)  # metacarpal, proximal, distal

_X = (1.0, 0.0, 0.0)
_Y = (0.0, 1.0, 0.0)
_Z = (0.0, 0.0, 1.0)
_NX = (-1.0, 0.0, 0.0)
_NZ = (0.0, 0.0, -1.0)


@dataclass(frozen=True)
class Joint:
    name: str
    parent: int  # index of the parent joint, -1 for the base at the shoulder
    offset: tuple[float, float, float]  # origin in the parent's frame (zero posture)
    axis: tuple[float, float, float]  # rotation axis in this joint's frame
    lower_deg: float
    upper_deg: float
    group: str  # "arm", "wrist", "finger", "thumb"


@dataclass(frozen=True)
class Segment:
    name: str
    joint: int  # the joint whose frame carries it (and whose flexion moves it, D1)
    start: tuple[float, float, float]
    end: tuple[float, float, float]
    radius: float
    part: str  # "arm", "palm", "finger", "thumb"
    digit: str  # "index".."little", "thumb", "palm", or "" for the arm


def _flexion_axis(v) -> tuple[float, float, float]:
    """The simulator's flexion axis of a phalanx v lying in the palm plane: (0, -1, 0) x (-v),
    normalised; positive flexion then curls it toward the palm (-y)."""
    n = float(np.hypot(v[0], v[2]))
    return (v[2] / n, 0.0, -v[0] / n)


def _build(hand: str = "ours") -> tuple[list[Joint], list[Segment]]:
    j: list[Joint] = []
    s: list[Segment] = []

    def add(name, parent, offset, axis, lo, hi, group) -> int:
        j.append(Joint(name, parent, offset, axis, lo, hi, group))
        return len(j) - 1

    # Shoulder: a ball joint as three rotations (flexion about -x so positive raises the arm
    # forward, abduction about -z so negative swings it out to the right, humeral rotation).
    sf = add("shoulder_flexion", -1, (0.0, 0.0, 0.0), _NX, -180.0, 180.0, "arm")
    sa = add("shoulder_abduction", sf, (0.0, 0.0, 0.0), _NZ, -90.0, 20.0, "arm")
    sr = add("shoulder_rotation", sa, (0.0, 0.0, 0.0), _Y, -90.0, 90.0, "arm")
    el = add("elbow", sr, (0.0, -UPPER_ARM_LENGTH, 0.0), _NX, -90.0, 80.0, "arm")
    # Wrist (the paper's BANK, PITCH, HEADING): supination/pronation about the forearm's axis,
    # extension/flexion about the palm's transverse axis, radial/ulnar deviation.
    wb = add("wrist_bank", el, (0.0, 0.0, FOREARM_LENGTH), _Z, -180.0, 80.0, "wrist")
    wp = add("wrist_pitch", wb, (0.0, 0.0, 0.0), _X, -90.0, 90.0, "wrist")
    wh = add("wrist_heading", wp, (0.0, 0.0, 0.0), _Y, -20.0, 80.0, "wrist")
    s.append(Segment("upper_arm", sr, (0, 0, 0), (0, -UPPER_ARM_LENGTH, 0), ARM_RADIUS, "arm", ""))
    s.append(Segment("forearm", el, (0, 0, 0), (0, 0, FOREARM_LENGTH), ARM_RADIUS, "arm", ""))
    sim = hand == "simulator"
    for digit, (kx, meta, _prox, _dist, wx) in _FINGERS.items():
        start, end = _SIMULATOR_FINGERS[digit][:2] if sim else ((wx, 0, 15.0), (kx, 0, meta))
        s.append(Segment(f"{digit}_metacarpal", wh, start, end, PALM_RADIUS, "palm", "palm"))
    for digit, (kx, meta, prox, dist, _wx) in _FINGERS.items():
        if sim:  # the simulator's fanned fingers, each flexing about its own axis
            _, knuckle, pv, dv = _SIMULATOR_FINGERS[digit]
            mcp = add(f"{digit}_mcp", wh, knuckle, _flexion_axis(pv), 0.0, 108.0, "finger")
            dip = add(f"{digit}_dip", mcp, pv, _flexion_axis(dv), 0.0, 108.0, "finger")
        else:
            # Finger joints flex about +x: a positive angle curls the finger toward the palm (-y).
            mcp = add(f"{digit}_mcp", wh, (kx, 0.0, meta), _X, 0.0, 108.0, "finger")
            dip = add(f"{digit}_dip", mcp, (0.0, 0.0, prox), _X, 0.0, 108.0, "finger")
            pv, dv = (0.0, 0.0, prox), (0.0, 0.0, dist)
        s.append(Segment(f"{digit}_proximal", mcp, (0, 0, 0), pv, FINGER_RADIUS, "finger", digit))
        s.append(Segment(f"{digit}_distal", dip, (0, 0, 0), dv, FINGER_RADIUS, "finger", digit))
    # Thumb (D15): a rotation at its base that swings it under the palm, then three flexions
    # that curl it forward toward the fingertips. It points out along -x in the zero posture.
    t_meta, t_prox, t_dist = _THUMB_LENGTHS
    base = _SIMULATOR_THUMB_BASE if sim else _THUMB_BASE
    tr = add("thumb_rotation", wh, base, _Z, 0.0, 90.0, "thumb")
    tc = add("thumb_cmc", tr, (0.0, 0.0, 0.0), _Y, 0.0, 39.0, "thumb")
    tm = add("thumb_mcp", tc, (-t_meta, 0.0, 0.0), _Y, 0.0, 90.0, "thumb")
    ti = add("thumb_ip", tm, (-t_prox, 0.0, 0.0), _Y, 0.0, 90.0, "thumb")
    s.append(
        Segment("thumb_metacarpal", tc, (0, 0, 0), (-t_meta, 0, 0), THUMB_RADIUS, "thumb", "thumb")
    )
    s.append(
        Segment("thumb_proximal", tm, (0, 0, 0), (-t_prox, 0, 0), THUMB_RADIUS, "thumb", "thumb")
    )
    s.append(
        Segment("thumb_distal", ti, (0, 0, 0), (-t_dist, 0, 0), THUMB_RADIUS, "thumb", "thumb")
    )
    return j, s


JOINTS, SEGMENTS = _build()
JOINT_NAMES: tuple[str, ...] = tuple(jt.name for jt in JOINTS)
SEGMENT_NAMES: tuple[str, ...] = tuple(sg.name for sg in SEGMENTS)
JOINT_INDEX = MappingProxyType({n: i for i, n in enumerate(JOINT_NAMES)})
SEGMENT_INDEX = MappingProxyType({n: i for i, n in enumerate(SEGMENT_NAMES)})
N_JOINTS = len(JOINTS)
N_SEGMENTS = len(SEGMENTS)
assert N_JOINTS == 19, N_JOINTS  # Fig. 15: 19 DOF (D15)

ARM_JOINTS = np.array([JOINT_INDEX[n] for n in JOINT_NAMES[:4]], dtype=np.int64)
WRIST_JOINTS = np.array(
    [JOINT_INDEX[n] for n in ("wrist_bank", "wrist_pitch", "wrist_heading")], dtype=np.int64
)
HAND_JOINT = JOINT_INDEX["wrist_heading"]  # its frame is the hand frame
ELBOW_JOINT = JOINT_INDEX["elbow"]
WRIST_JOINT = JOINT_INDEX["wrist_bank"]

# Digits for the enclosure reflex: each digit's joints from proximal to distal, and the
# segment each joint drives (the segments in the joint's frame).
DIGITS: tuple[str, ...] = ("index", "middle", "ring", "little", "thumb")
DIGIT_JOINTS = MappingProxyType(
    {
        **{d: (JOINT_INDEX[f"{d}_mcp"], JOINT_INDEX[f"{d}_dip"]) for d in DIGITS[:4]},
        "thumb": tuple(
            JOINT_INDEX[n] for n in ("thumb_rotation", "thumb_cmc", "thumb_mcp", "thumb_ip")
        ),
    }
)
FINGER_JOINTS = np.array([j for d in DIGITS for j in DIGIT_JOINTS[d]], dtype=np.int64)
HAND_SEGMENTS = np.array([i for i, sg in enumerate(SEGMENTS) if sg.part != "arm"], dtype=np.int64)
PALM_SEGMENTS = np.array([i for i, sg in enumerate(SEGMENTS) if sg.part == "palm"], dtype=np.int64)

# Packed arrays for the compiled kinematics.
JOINT_PARENT = np.array([jt.parent for jt in JOINTS], dtype=np.int64)
# Our hand's axes; the compiled arm Jacobian reads the arm's from here (every hand model's). A
# hand model's offsets, axes and segment ends: `hand_geometry`.
JOINT_AXIS = np.array([jt.axis for jt in JOINTS], dtype=np.float64)
LOWER = np.radians([jt.lower_deg for jt in JOINTS])
UPPER = np.radians([jt.upper_deg for jt in JOINTS])
SEGMENT_JOINT = np.array([sg.joint for sg in SEGMENTS], dtype=np.int64)
SEGMENT_RADIUS = np.array([sg.radius for sg in SEGMENTS], dtype=np.float64)


class HandGeometry(NamedTuple):
    """What a hand model changes, as the compiled kinematics reads it: every joint's offset
    and axis, every segment's ends in its joint's frame. The chain itself (names, parents,
    limits, which joint carries which segment) is the same for every hand model."""

    joint_offset: np.ndarray  # (N_JOINTS, 3)
    joint_axis: np.ndarray  # (N_JOINTS, 3)
    segment_start: np.ndarray  # (N_SEGMENTS, 3)
    segment_end: np.ndarray  # (N_SEGMENTS, 3)
    segments: tuple[Segment, ...]


def _geometry(hand: str) -> HandGeometry:
    joints, segments = (JOINTS, SEGMENTS) if hand == "ours" else _build(hand)
    same = [(jt.name, jt.parent, jt.lower_deg, jt.upper_deg) for jt in joints] == [
        (jt.name, jt.parent, jt.lower_deg, jt.upper_deg) for jt in JOINTS
    ] and [(sg.name, sg.joint, sg.part) for sg in segments] == [
        (sg.name, sg.joint, sg.part) for sg in SEGMENTS
    ]
    assert same, f"hand model {hand!r} changes the chain, not only its geometry"
    arrays = (
        np.array([jt.offset for jt in joints], dtype=np.float64),
        np.array([jt.axis for jt in joints], dtype=np.float64),
        np.array([sg.start for sg in segments], dtype=np.float64),
        np.array([sg.end for sg in segments], dtype=np.float64),
    )
    for a in arrays:
        a.flags.writeable = False
    return HandGeometry(*arrays, tuple(segments))


HAND_GEOMETRY = MappingProxyType({h: _geometry(h) for h in HAND_MODELS})


def hand_geometry(hand: str = "ours") -> HandGeometry:
    """The geometry of a hand model (handModel): "ours" (docs/body.md) or "simulator"."""
    if hand not in HAND_GEOMETRY:
        raise ValueError(f"unknown hand model {hand!r}: expected one of {', '.join(HAND_MODELS)}")
    return HAND_GEOMETRY[hand]


# Reach2Target (D11): [INDEX, MIDDLE, THUMB] x [0, 1, 2], 0 the knuckle, 2 the tip. Each names
# a point fixed in one joint's frame: (joint index, point in that frame).
_R2T_DIGIT = {"INDEX": "index", "MIDDLE": "middle", "THUMB": "thumb"}


def reach_target_point(code: str, hand: str = "ours") -> tuple[int, np.ndarray]:
    """The end effector named by a Reach2Target code, as (joint frame index, local point), on
    a hand model's geometry."""
    if (
        not isinstance(code, str)
        or len(code) < 2
        or code[:-1] not in _R2T_DIGIT
        or code[-1] not in "012"
    ):
        raise ValueError(
            f"unknown Reach2Target code {code!r}: expected one of "
            f"{', '.join(d + k for d in _R2T_DIGIT for k in '012')}"
        )
    digit = _R2T_DIGIT[code[:-1]]
    level = int(code[-1])
    segments = hand_geometry(hand).segments
    if digit == "thumb":
        names = ("thumb_mcp", "thumb_ip", "thumb_ip")
        seg = segments[SEGMENT_INDEX["thumb_distal"]]
    else:
        names = (f"{digit}_mcp", f"{digit}_dip", f"{digit}_dip")
        seg = segments[SEGMENT_INDEX[f"{digit}_distal"]]
    joint = JOINT_INDEX[names[level]]
    point = np.array(seg.end if level == 2 else (0.0, 0.0, 0.0), dtype=np.float64)
    return joint, point


REACH_TARGETS: tuple[str, ...] = tuple(d + k for d in _R2T_DIGIT for k in "012")


def zero_posture() -> np.ndarray:
    """The zero posture of Fig. 16: upper arm down, forearm forward, hand open, palm down."""
    return np.zeros(N_JOINTS)


def check_posture(q: np.ndarray, where: str = "posture") -> np.ndarray:
    """Validate a joint vector: shape (19,), finite, within limits (a tiny slack for rounding)."""
    q = np.asarray(q, dtype=np.float64)
    if q.shape != (N_JOINTS,):
        raise ValueError(f"{where}: expected {N_JOINTS} joint angles, got shape {q.shape}")
    if not np.all(np.isfinite(q)):
        bad = [JOINT_NAMES[i] for i in np.flatnonzero(~np.isfinite(q))]
        raise ValueError(f"{where}: non-finite joint angle(s) at {', '.join(bad)}")
    eps = 1e-9
    out = np.flatnonzero((q < LOWER - eps) | (q > UPPER + eps))
    if out.size:
        i = int(out[0])
        raise ValueError(
            f"{where}: {JOINT_NAMES[i]} = {np.degrees(q[i]):.3f} deg is outside its limits "
            f"[{JOINTS[i].lower_deg:g}, {JOINTS[i].upper_deg:g}]"
        )
    return q


def chain_length(joint: int, hand: str = "ours") -> float:
    """Upper bound on the shoulder-to-joint distance: the offsets along the chain summed."""
    offset = hand_geometry(hand).joint_offset
    total = 0.0
    j = int(joint)
    while j >= 0:
        total += float(np.linalg.norm(offset[j]))
        j = int(JOINT_PARENT[j])
    return total


def arm_reach_length(code: str, hand: str = "ours") -> float:
    """Upper bound on the shoulder-to-effector distance for a Reach2Target code."""
    joint, point = reach_target_point(code, hand)
    return chain_length(joint, hand) + float(np.linalg.norm(point))


# What each digit joint moves, for the enclosure reflex (only the moved part is re-checked)
# and the push directions (D1). Padded with -1 to a fixed width.
def _padded(rows: list[list[int]], width: int = 4) -> tuple[np.ndarray, np.ndarray]:
    arr = np.full((len(rows), width), -1, dtype=np.int64)
    for i, r in enumerate(rows):
        arr[i, : len(r)] = r
    return arr, np.array([len(r) for r in rows], dtype=np.int64)


def _moved_by(j: int, k: int) -> bool:
    """Does joint j move joint k's frame (k is j or one of its descendants)?"""
    while k >= 0 and k != j:
        k = int(JOINT_PARENT[k])
    return k == j


_DIGIT_JOINT_SET = frozenset(int(j) for j in FINGER_JOINTS)
# SUBTREE_JOINTS[j]: the joints whose frames digit joint j moves (itself and its descendants,
# parents first); SUBTREE_SEGMENTS[j]: the segments it moves. Empty rows for non-digit joints.
SUBTREE_JOINTS, SUBTREE_N_JOINTS = _padded(
    [
        [k for k in range(N_JOINTS) if _moved_by(j, k)] if j in _DIGIT_JOINT_SET else []
        for j in range(N_JOINTS)
    ]
)
SUBTREE_SEGMENTS, SUBTREE_N_SEGMENTS = _padded(
    [
        [i for i in range(N_SEGMENTS) if _moved_by(j, int(SEGMENT_JOINT[i]))]
        if j in _DIGIT_JOINT_SET
        else []
        for j in range(N_JOINTS)
    ]
)


def _digit_chain(i: int) -> list[int]:
    """The digit joints from the digit's base up to the joint carrying segment i."""
    chain = []
    j = int(SEGMENT_JOINT[i])
    while j >= 0 and j in _DIGIT_JOINT_SET:
        chain.append(j)
        j = int(JOINT_PARENT[j])
    return chain[::-1]


# DIGIT_CHAIN[i]: the digit joints whose flexion moves segment i (D1's push direction).
DIGIT_CHAIN, DIGIT_CHAIN_LENGTH = _padded([_digit_chain(i) for i in range(N_SEGMENTS)])
IS_PALM = np.zeros(N_SEGMENTS, dtype=np.bool_)
IS_PALM[PALM_SEGMENTS] = True
IS_HAND = np.zeros(N_SEGMENTS, dtype=np.bool_)
IS_HAND[HAND_SEGMENTS] = True
PITCH_JOINT = JOINT_INDEX["wrist_pitch"]
INDEX_KNUCKLE = JOINT_INDEX["index_mcp"]
LITTLE_KNUCKLE = JOINT_INDEX["little_mcp"]
PALM_NORMAL_LOCAL = np.array([0.0, -1.0, 0.0])  # in the hand frame: out of the palm


# The original simulator's enclosure synergy (switch enclosureModel = synergy; Motor.java
# nextMotorPlan / nextNoisyMotorPlan set the "torques", Object3d.java's GRASP1 phase flexes):
# each digit joint turns by its ratio x the step at once, in the simulator's order (thumb,
# index, middle, ring, little); the thumb's last joint stays still; middle, ring and little
# take 0.9 and 0.85 of the index's ratios. The enclosure stops once the thumb's three moving
# joints, the index's and the middle's (SYNERGY_COUNTED) are all blocked, or after its steps.
_IX, _MI = (0.8169, 0.2220), (0.8169 * 0.9, 0.2220 * 0.85)
_SYNERGY = (
    ("thumb_rotation", 1.0, True), ("thumb_cmc", 0.3362, True), ("thumb_mcp", 0.3024, True),
    ("index_mcp", _IX[0], True), ("index_dip", _IX[1], True),
    ("middle_mcp", _MI[0], True), ("middle_dip", _MI[1], True),
    ("ring_mcp", _MI[0], False), ("ring_dip", _MI[1], False),
    ("little_mcp", _MI[0], False), ("little_dip", _MI[1], False),
)  # fmt: skip
SYNERGY_JOINTS = np.array([JOINT_INDEX[n] for n, _, _ in _SYNERGY], dtype=np.int64)
SYNERGY_RATIOS = np.array([r for _, r, _ in _SYNERGY], dtype=np.float64)
SYNERGY_COUNTED = np.array([c for _, _, c in _SYNERGY], dtype=np.bool_)
