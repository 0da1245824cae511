"""A trial's grasp judged in physics (successModel = physics, issue 23): the paper's "natural
continuation", a success when the hand holds the object in MuJoCo.

One trial's final posture, as the movement left it, goes through (docs/decisions.md, "The
physics success model"; every constant in `LiftParams`):

1. The necessary condition (`may_hold`): fewer than two touching segments, or no two of
   them on opposing sides of the object (their surface normals less than 90 degrees apart),
   cannot hold; such a trial is not simulated (it costs nothing and loses no grasp physics
   would hold: the loss is measured, docs/benchmarks.md).
2. No start in penetration (`out_of_the_object`): each digit that is more than
   `max_overlap_m` inside the object opens along its flexion, `backoff_deg` at a time (the
   enclosure reflex run backwards), until it is not; the overlap before and after is kept.
   The arm's overlap does not count (the arm does not touch the object in the test); a palm
   still too deep after the digits opened leaves the trial not held ("starts in
   penetration").
3. The lift test (ilgm.physics_engine.lift) with the upper arm and forearm passing through the
   object, so that only the hand can carry it: the digits' squeeze (the paper's spinal
   reflex that stabilises a grasped object), gravity, then the lift and the shake, stopped
   as soon as the verdict is known. Held means gripped: at the hold's end two of the hand's
   contacts push from opposing sides (an object resting on an upturned palm is carried, not
   grasped).

The grasp's physical quality is its slip from the start of the hold to the end of the shake
over `max_slip_m`: 0 for an object that did not move in the hand, 1 at the limit. The reward
is eq. 5's shape on it (ilgm.trial).
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ilgm.body.arm_hand import FINGER_JOINTS, JOINTS, SEGMENTS
from ilgm.body.kinematics import segment_endpoints
from ilgm.physics_engine.params import DEFAULT_PARAMS, LiftParams
from ilgm.physics_engine.units import METRES_PER_UNIT
from ilgm.world.contact import capsule_depths
from ilgm.world.scene import Scene

# physicsTest's values: what a success is (judge)
TESTS = ("lift", "six", "both")
ARM = "servo"  # the lift test's arm in the judge (ilgm.physics_engine.lift.lift_test)

# Each segment's digit (None: the arm or the palm) and each digit's flexion joints: the
# thumb's rotation about its own axis is no flexion and stays.
_DIGIT_OF = tuple(
    JOINTS[sg.joint].name.split("_")[0] if sg.part in ("finger", "thumb") else None
    for sg in SEGMENTS
)
# the joints the enclosure reflex flexes (ilgm.motor.enclosure: FINGER_JOINTS), by digit
_FLEXION = {
    d: np.array([j for j in FINGER_JOINTS if JOINTS[j].name.startswith(d + "_")])
    for d in {x for x in _DIGIT_OF if x is not None}
}
_SEGMENTS_OF = {
    d: np.array([i for i, x in enumerate(_DIGIT_OF) if x == d], dtype=np.int64) for d in _FLEXION
}
_HAND = np.array([i for i, sg in enumerate(SEGMENTS) if sg.part != "arm"], dtype=np.int64)
COARSE = (
    4  # back-off steps tried at a time before the bisection (ilgm.physics_engine.judge._opened)
)


@dataclass(frozen=True)
class PhysicalOutcome:
    """What physics made of one trial's grasp. Lengths in metres."""

    simulated: bool  # False: the necessary condition failed (or the start was too deep)
    held: bool  # through the hold, gravity on
    lifted: bool  # through the lift and the shake too: the lift test's success
    slip_m: float | None  # the object's motion in the hand over the hold
    lift_slip_m: float | None  # ... from the start of the hold to the end of the shake
    overlap_m: float  # the hand's deepest overlap with the object as the test starts
    overlap_before_m: float  # ... as the movement left it, before the digits opened
    quality: float | None  # lift_slip_m / max_slip_m: 0 best, < 1 when lifted
    segments: tuple[str, ...] = ()  # the segments touching the object at the end
    reason: str = ""
    # the six-direction test (issue 29): held with the load along each of lift.DIRECTIONS
    directions_held: tuple[bool, ...] | None = None
    test: str = "lift"  # physicsTest: which verdict is the success (TESTS)

    @property
    def grip(self) -> bool | None:
        """Held with the load along all six directions (None: not simulated)."""
        return None if self.directions_held is None else all(self.directions_held)

    @property
    def success(self) -> bool:
        """The trial's success by `test`: lifted (the lift test), grip (the six-direction
        test), or both."""
        grip = bool(self.grip)
        return {"lift": self.lifted, "six": grip, "both": self.lifted and grip}[self.test]

    @classmethod
    def not_simulated(
        cls, reason: str, overlap_m: float = 0.0, overlap_before_m: float = 0.0
    ) -> PhysicalOutcome:
        """A trial physics was not asked about: not held (`reason` says why)."""
        return cls(
            False, False, False, None, None, overlap_m, overlap_before_m, None,
            reason=f"not simulated: {reason}",
        )  # fmt: skip


def may_hold(normals: np.ndarray) -> bool:
    """The necessary condition: at least two contacts, two of them on opposing sides of the
    object (outward surface normals more than 90 degrees apart)."""
    n = np.asarray(normals, dtype=np.float64).reshape(-1, 3)
    if len(n) < 2:
        return False
    return bool(np.min(n @ n.T) < 0.0)


@lru_cache(maxsize=64)
def _solid_geometry(scene: Scene):
    return scene.object.solid().geometry()


_RADIUS = np.array([sg.radius for sg in SEGMENTS], dtype=np.float64)


def _overlaps(q: np.ndarray, scene: Scene, hand: str, segments=_HAND) -> np.ndarray:
    """Each of `segments`' depth inside the object (body units; 0 when outside, and for the
    segments not asked), by ilgm's own capsule query (the one the movement stops on)."""
    ends = segment_endpoints(q, hand)
    return capsule_depths(_solid_geometry(scene), ends[:, 0], ends[:, 1], _RADIUS, segments)


def _opened(q, digit, scene, hand, limit, step, lower) -> np.ndarray:
    """The digit's joints opened by the least multiple of `step` (radians) that leaves its
    segments at most `limit` deep, found COARSE steps at a time, then by bisection within the
    last coarse step (the depth falls as the digit opens); a digit still deep when fully open
    (its base inside the object: no flexion put it there) is left as it is."""
    joints, mine = _FLEXION[digit], _SEGMENTS_OF[digit]
    start = q[joints].copy()
    trial = q.copy()

    def ok(k: int) -> bool:
        trial[joints] = np.maximum(start - k * step, lower[joints])
        return _overlaps(trial, scene, hand, mine)[mine].max() <= limit

    full = int(math.ceil(np.max(start - lower[joints]) / step))  # fully open at this many
    if full == 0 or not ok(full):  # deep even fully open (its base is inside): left as it is
        return start
    lo, hi = 0, full  # ok(lo) is false (the digit is deep), ok(hi) true
    for k in range(COARSE, full, COARSE):
        if ok(k):
            hi = k
            break
        lo = k
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (lo, mid) if ok(mid) else (mid, hi)
    return np.maximum(start - hi * step, lower[joints])


def out_of_the_object(
    q_final: np.ndarray, scene: Scene, params: LiftParams = DEFAULT_PARAMS, hand: str = "ours"
) -> tuple[np.ndarray, float, float]:
    """The final posture with every digit opened along its flexion until it is at most
    `max_overlap_m` inside the object (or fully open): (posture, overlap before, overlap
    after), metres."""
    q = np.array(q_final, dtype=np.float64)
    limit = params.max_overlap_m / METRES_PER_UNIT
    step = math.radians(params.backoff_deg)
    lower = np.radians([jt.lower_deg for jt in JOINTS])
    depth = _overlaps(q, scene, hand)
    before = float(depth.max(initial=0.0))
    deep = {_DIGIT_OF[i] for i in np.flatnonzero(depth > limit) if _DIGIT_OF[i] is not None}
    for digit in sorted(deep):
        q[_FLEXION[digit]] = _opened(q, digit, scene, hand, limit, step, lower)
    after = float(_overlaps(q, scene, hand).max(initial=0.0))
    return q, before * METRES_PER_UNIT, after * METRES_PER_UNIT


def judge(
    q_final: np.ndarray,
    scene: Scene,
    contact_normals: np.ndarray,
    params: LiftParams = DEFAULT_PARAMS,
    *,
    hand: str = "ours",
    necessary: bool = True,
    test: str = "lift",
    arm: str = ARM,
) -> PhysicalOutcome:
    """The physical outcome of a trial whose movement ended in `q_final` with the touching
    segments' surface normals `contact_normals` (see the module's docstring). `necessary`
    False simulates every trial with a contact (to measure what the condition loses).

    `test` (the switch physicsTest) says what a success is: "lift" the lift test (held,
    gripped, lifted and shaken), "six" the six-direction test (held with the object's weight
    along each of +-x, +-y, +-z), "both" the two. Both verdicts are found and kept whatever
    `test` says (the logs hold them side by side). `arm`: the lift test's arm (lift_test)."""
    if test not in TESTS:
        raise ValueError(f"judge: test must be one of {', '.join(TESTS)}, got {test!r}")
    normals = np.asarray(contact_normals, dtype=np.float64).reshape(-1, 3)
    if not (may_hold(normals) if necessary else len(normals) > 0):
        return PhysicalOutcome.not_simulated("fewer than two contacts, or none opposing")
    q = np.ascontiguousarray(q_final, dtype=np.float64)
    # The verdict is a pure function of its inputs (the rig is reset for each test: the
    # same inputs give the same outcome to the bit), so a plan tried again at the same place
    # (a learner that exploits, a test at a fixed location) is not simulated again.
    key = (scene, params, hand, test, arm, q.shape, q.tobytes(), normals.tobytes())
    hit = _VERDICTS.get(key)
    if hit is not None:
        _VERDICTS.move_to_end(key)
        return hit
    out = _simulated(q, scene, params, hand, test, arm)
    _VERDICTS[key] = out
    if len(_VERDICTS) > VERDICT_CACHE:
        _VERDICTS.popitem(last=False)
    return out


# judge's memory of its verdicts (least recently used first out)
VERDICT_CACHE = 20_000
_VERDICTS: OrderedDict = OrderedDict()


def forget_verdicts() -> None:
    """Empty judge's memory of its verdicts (a benchmark of the physics itself calls it)."""
    _VERDICTS.clear()


def _simulated(q_final, scene, params, hand, test, arm) -> PhysicalOutcome:
    """The verdict of a trial that passed the necessary condition (judge's steps 2-3)."""
    from ilgm.physics_engine.lift import lift_test

    q, before, after = out_of_the_object(q_final, scene, params, hand)
    if after > params.max_overlap_m:  # a palm too deep: no digit can take it out
        return PhysicalOutcome.not_simulated(
            f"starts {1000 * after:.1f} mm inside the object", after, before
        )
    r = lift_test(
        q, scene, params, lift=True, directions=True, hand=hand, arm_holds=False, arm=arm,
        stop_early=True,
    )  # fmt: skip
    # a grip: the object resting on the hand (an upturned palm, fingers on one side) is
    # carried through the test but not grasped (docs/decisions.md)
    held = bool(r.held and r.opposed)
    lifted = bool(held and r.lifted)
    # the quality: the largest slip of the parts of the test that make the success
    slips = {"lift": [r.lift_slip_m], "six": list(r.direction_slips_m)}
    slips["both"] = [*slips["lift"], *slips["six"]]
    success = {"lift": lifted, "six": bool(r.grip), "both": lifted and bool(r.grip)}[test]
    quality = max(slips[test]) / params.max_slip_m if success else None
    reason = r.reason if r.opposed or not r.held else r.reason + "; but resting, not gripped"
    return PhysicalOutcome(
        True,
        held,
        lifted,
        float(r.slip_m),
        None if r.lift_slip_m is None else float(r.lift_slip_m),
        after,
        before,
        quality,
        r.contact_segments,
        reason,
        r.directions_held,
        test,
    )


__all__ = ["TESTS", "PhysicalOutcome", "forget_verdicts", "judge", "may_hold", "out_of_the_object"]
