"""Movement generation: the paper's MG algorithm, steps 1-7 (section "Movement generation").

1. Start from the zero posture with the hand horizontal, palm down (the SE3 start).
2. Transport: Jacobian-transpose steps (eq. 20) bring the Reach2Target point to the via point
   o + h while the wrist interpolates linearly from its start toward r.
3. Approach: steps toward o along the straight line from the via point, the wrist still
   interpolating, the fingers flexing at rate v (v = 1 closes the hand fully by the end).
   Every step of 2 and 3 checks the hand against the object and every segment against the
   table. A step that ends inside a solid is bisected back to the first touch.
4. No touch by the end: an empty contact list.
5. Touch: the enclosure reflex. Each digit joint flexes on its own (0.15 rad a step, at most 40
   steps, the original's figures) until a segment it moves touches the object or its limit.
6. The contact list: one contact per touching segment, the palm's capsules as one "palm"
   contact, each with its surface point, inward normal and push direction (D1).

Contact is checked during transport too (the paper checks it only in step 3): a hand that
passes through the object on the way to a far-side via point would be a ghost; see
docs/decisions.md.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ilgm.body.arm_hand import (
    ARM_JOINTS,
    DIGIT_JOINTS,
    DIGITS,
    ELBOW_JOINT,
    FINGER_JOINTS,
    HAND_JOINT,
    HAND_SEGMENTS,
    JOINT_AXIS,
    JOINT_INDEX,
    JOINT_OFFSET,
    JOINT_PARENT,
    LOWER,
    N_JOINTS,
    PALM_SEGMENTS,
    SEGMENT_END,
    SEGMENT_JOINT,
    SEGMENT_NAMES,
    SEGMENT_RADIUS,
    SEGMENT_START,
    SEGMENTS,
    SHOULDER,
    UPPER,
    WRIST_JOINT,
    WRIST_JOINTS,
    arm_reach_length,
    check_posture,
    reach_target_point,
)
from ilgm.body.ik import arm_step
from ilgm.motor.hand_state import body_gaps
from ilgm.motor.palm_orientation import cross3, palm_orientation_angle
from ilgm.motor.plan import MotorPlan
from ilgm.motor.trial import (
    PHASE_APPROACH,
    PHASE_ENCLOSURE,
    PHASE_TRANSPORT,
    Contact,
    Trial,
)
from ilgm.world.scene import Scene

_PITCH = JOINT_INDEX["wrist_pitch"]
_INDEX_MCP = JOINT_INDEX["index_mcp"]
_LITTLE_MCP = JOINT_INDEX["little_mcp"]
_PALM_SET = frozenset(int(i) for i in PALM_SEGMENTS)
_NO_TABLE = (
    1,
    np.zeros(3),
    np.eye(3),
    np.zeros((1, 4)),
    np.zeros((1, 3)),
    np.zeros((1, 1), np.int64),
    np.ones(3),
)


def _subtree_segments() -> dict[int, np.ndarray]:
    """For each digit joint, the segments it moves (its own and those of its descendants)."""
    out = {}
    for j in FINGER_JOINTS:
        segs = []
        for i, sg in enumerate(SEGMENTS):
            k = sg.joint
            while k >= 0 and k != j:
                k = int(JOINT_PARENT[k])
            if k == j:
                segs.append(i)
        out[int(j)] = np.array(segs, dtype=np.int64)
    return out


_SUBTREE = _subtree_segments()
_ALL_SEGMENTS = np.arange(len(SEGMENTS), dtype=np.int64)


@dataclass(frozen=True)
class MotorSettings:
    """Step sizes and tolerances of movement generation (lengths in body units)."""

    max_transport_steps: int = 200
    via_tolerance: float = 5.0  # the via point counts as reached within this distance
    approach_step: float = 12.0  # path length per approach step
    wrist_steps: int = 40  # steps the wrist takes from its start to r
    max_joint_step: float = 0.06  # rad, cap on an arm joint's change per step
    enclosure_step: float = 0.15  # rad per reflex step (original simulator)
    enclosure_iterations: int = 40  # reflex steps at most (original simulator)
    touch_tolerance: float = 1.0  # a segment within this gap touches
    penetration_tolerance: float = 2.0  # deepest allowed penetration after bisection
    bisection_steps: int = 16
    start_wrist_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)  # horizontal, palm down

    def __post_init__(self):
        for name in (
            "via_tolerance",
            "approach_step",
            "max_joint_step",
            "enclosure_step",
            "touch_tolerance",
            "penetration_tolerance",
        ):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise ValueError(f"MotorSettings.{name} must be positive, got {v!r}")
        for name in (
            "max_transport_steps",
            "wrist_steps",
            "enclosure_iterations",
            "bisection_steps",
        ):
            v = getattr(self, name)
            if int(v) != v or v < 1:
                raise ValueError(f"MotorSettings.{name} must be a positive integer, got {v!r}")


DEFAULT_SETTINGS = MotorSettings()


class _World:
    """The packed scene and a posture check against it."""

    def __init__(self, scene: Scene, settings: MotorSettings):
        self.obj = scene.object_solid().packed()
        t = scene.table_solid()
        self.has_table = t is not None
        self.tab = t.packed() if t is not None else _NO_TABLE
        self.s = settings

    def check(self, q, moved: np.ndarray | None = None, base: _State | None = None):
        """The posture's gaps. With `moved` (segment indices) only those segments are queried
        and the others keep their values from `base`: a digit joint moves only its subtree."""
        if moved is None:
            hand, every = HAND_SEGMENTS, _ALL_SEGMENTS
        else:
            hand = every = moved
        ogap, opoint, onormal, tgap, rot, pos, segs = body_gaps(
            q,
            JOINT_PARENT,
            JOINT_OFFSET,
            JOINT_AXIS,
            SHOULDER,
            SEGMENT_JOINT,
            SEGMENT_START,
            SEGMENT_END,
            SEGMENT_RADIUS,
            hand,
            every,
            *self.obj,
            self.has_table,
            *self.tab,
        )
        if moved is not None and base is not None:
            keep = np.ones(ogap.shape[0], dtype=bool)
            keep[moved] = False
            ogap[keep] = base.ogap[keep]
            opoint[keep] = base.opoint[keep]
            onormal[keep] = base.onormal[keep]
            tgap[keep] = base.tgap[keep]
        return _State(q, ogap, opoint, onormal, tgap, rot, pos, segs)


class _State:
    __slots__ = ("q", "ogap", "opoint", "onormal", "tgap", "rot", "pos", "segs")

    def __init__(self, q, ogap, opoint, onormal, tgap, rot, pos, segs):
        self.q, self.ogap, self.opoint, self.onormal = q, ogap, opoint, onormal
        self.tgap, self.rot, self.pos, self.segs = tgap, rot, pos, segs

    def worst(self, segs=None) -> tuple[float, float]:
        """(smallest object gap, smallest table gap) over the given segments (default all)."""
        if segs is None:
            return float(np.min(self.ogap)), float(np.min(self.tgap))
        return float(np.min(self.ogap[segs])), float(np.min(self.tgap[segs]))


def _classify(st: _State, s: MotorSettings, segs=None) -> str:
    og, tg = st.worst(segs)
    if og < -s.penetration_tolerance or tg < -s.penetration_tolerance:
        return "inside"
    if tg <= s.touch_tolerance:
        return "table"
    if og <= s.touch_tolerance:
        return "touch"
    return "free"


def _bisect(world: _World, free: _State, hit: _State, segs=None) -> _State:
    """Back a step that ended inside a solid off to the first touch (gap within tolerance)."""
    s = world.s
    a, b = free.q, hit.q
    best = hit
    for _ in range(s.bisection_steps):
        m = world.check(0.5 * (a + b), segs, free)
        c = _classify(m, s, segs)
        if c == "inside":
            b = m.q
            best = m
        elif c == "free":
            a = m.q
        else:
            return m
    # The band was not hit (the gap jumps, e.g. at a solid's edge): keep the least deep side.
    return best if _classify(best, s, segs) != "inside" else world.check(a, segs, free)


def _wrist_at(plan_r, w0, step, s: MotorSettings):
    frac = min(1.0, step / s.wrist_steps)
    return w0 + (plan_r - w0) * frac


def _auto_palm_pitch(st: _State, center: np.ndarray) -> float:
    """Eqs. 21-23 applied through the extension/flexion joint: the new pitch angle."""
    pinky = st.pos[_LITTLE_MCP]
    index = st.pos[_INDEX_MCP]
    wrist = st.pos[WRIST_JOINT]
    elbow = st.pos[ELBOW_JOINT]
    phi, x, d_prj = palm_orientation_angle(pinky, index, wrist, elbow, center)
    if phi == 0.0:
        return float(st.q[_PITCH])
    # Turn in the sense that brings X toward d_prj: dX/dpitch = axis x X.
    axis = st.rot[_PITCH] @ JOINT_AXIS[_PITCH]
    sign = 1.0 if np.dot(cross3(axis, x), d_prj) >= 0 else -1.0
    return float(np.clip(st.q[_PITCH] - sign * phi, LOWER[_PITCH], UPPER[_PITCH]))


def palm_frame(st_rot: np.ndarray, st_pos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Palm centre (mean of the index and little knuckles and the wrist, as the original) and
    the palm normal (out of the palm)."""
    center = (st_pos[_INDEX_MCP] + st_pos[_LITTLE_MCP] + st_pos[WRIST_JOINT]) / 3.0
    normal = st_rot[HAND_JOINT] @ np.array([0.0, -1.0, 0.0])
    return center, normal


def _digit_chain(seg: int) -> tuple[int, ...]:
    """The digit joints from the digit's base up to the joint carrying the segment."""
    j = SEGMENTS[seg].joint
    chain = []
    while j >= 0 and j in _DIGIT_JOINT_SET:
        chain.append(j)
        j = int(JOINT_PARENT[j])
    return tuple(reversed(chain))


_DIGIT_JOINT_SET = frozenset(int(j) for j in FINGER_JOINTS)
_CHAINS = {i: _digit_chain(i) for i in range(len(SEGMENTS))}
PUSH_MODEL = "digit"  # "digit": the whole digit's flexion; "joint": the segment's own joint


def push_direction(st: _State, seg: int, model: str | None = None) -> np.ndarray:
    """D1: the direction in which the segment's contact point moves when its digit flexes:
    the sum over the digit's joints up to the segment of axis x (point - joint) (model
    "digit"), or the segment's own joint alone (model "joint", the original simulator's
    reading); for the palm, the palm normal. See docs/decisions.md."""
    if seg in _PALM_SET:
        return palm_frame(st.rot, st.pos)[1]
    model = PUSH_MODEL if model is None else model
    chain = _CHAINS[seg] if model == "digit" else (SEGMENTS[seg].joint,)
    d = np.zeros(3)
    for j in chain:
        axis = st.rot[j] @ JOINT_AXIS[j]
        d += cross3(axis, st.opoint[seg] - st.pos[j])
    n = np.linalg.norm(d)
    if n < 1e-12:
        return st.onormal[seg].copy()
    return d / n


def _contact_list(st: _State, s: MotorSettings) -> tuple[Contact, ...]:
    out: list[Contact] = []
    palm_best = None
    for seg in HAND_SEGMENTS:
        seg = int(seg)
        g = float(st.ogap[seg])
        if g > s.touch_tolerance:
            continue
        if seg in _PALM_SET:
            if palm_best is None or g < st.ogap[palm_best]:
                palm_best = seg
            continue
        out.append(
            Contact(
                SEGMENT_NAMES[seg],
                st.opoint[seg].copy(),
                st.onormal[seg].copy(),
                push_direction(st, seg),
                g,
            )
        )
    if palm_best is not None:
        out.insert(
            0,
            Contact(
                "palm",
                st.opoint[palm_best].copy(),
                st.onormal[palm_best].copy(),
                push_direction(st, palm_best),
                float(st.ogap[palm_best]),
            ),
        )
    return tuple(out)


def execute(
    plan: MotorPlan,
    scene: Scene,
    *,
    reach_target: str = "INDEX1",
    auto_palm: bool = False,
    settings: MotorSettings = DEFAULT_SETTINGS,
    start_arm_deg: tuple[float, float, float, float] | None = None,
) -> Trial:
    """Execute a grasp plan open loop (MG steps 1-7) and return the trial's record.

    The arm starts from the zero posture (Fig. 16), or from `start_arm_deg` (the four arm
    angles in degrees) where a scene needs another rest posture (the hand resting above a
    table); the wrist starts at `settings.start_wrist_deg` and the fingers open.

    With `auto_palm` the wrist's extension/flexion follows the automatic palm orientation of
    Appendix 2 (SE1a) and `plan.r` must be None; otherwise a plan without r keeps the wrist at
    its start.
    """
    if not isinstance(plan, MotorPlan):
        raise TypeError(f"execute: plan must be a MotorPlan, got {type(plan).__name__}")
    if auto_palm and plan.r is not None:
        raise ValueError("execute: auto_palm drives the wrist, so plan.r must be None")
    eff_joint, eff_local = reach_target_point(reach_target)  # validates the code
    s = settings
    world = _World(scene, s)
    o = scene.center
    via = o + plan.offset()
    w0 = np.radians(np.asarray(s.start_wrist_deg, dtype=np.float64))
    wr = w0 if plan.r is None else np.radians(np.asarray(plan.r, dtype=np.float64))
    finger_top = UPPER[FINGER_JOINTS]

    q = np.zeros(N_JOINTS)
    if start_arm_deg is not None:
        q[ARM_JOINTS] = np.radians(np.asarray(start_arm_deg, dtype=np.float64))
    q[WRIST_JOINTS] = w0
    check_posture(q, "execute start posture")
    st = world.check(q)
    path_q, path_phase, path_rot = [q.copy()], [PHASE_TRANSPORT], [st.rot[HAND_JOINT].copy()]

    def record(state: _State, phase: int):
        path_q.append(state.q.copy())
        path_phase.append(phase)
        path_rot.append(state.rot[HAND_JOINT].copy())

    def set_wrist(qn: np.ndarray, state_for_palm: _State, step: int):
        if auto_palm:
            qn[_PITCH] = _auto_palm_pitch(state_for_palm, o)
        else:
            qn[WRIST_JOINTS] = _wrist_at(wr, w0, step, s)

    def move(qn: np.ndarray, phase: int) -> tuple[_State, str]:
        nonlocal st
        new = world.check(qn)
        c = _classify(new, s)
        if c == "inside":
            new = _bisect(world, st, new)
            c = _classify(new, s)
            if c == "free":  # could not reach the band: stop at the last free posture
                c = "touch" if new.worst()[0] <= s.touch_tolerance else "table"
        st = new
        record(st, phase)
        return st, c

    def finish(outcome: str, reason: str, via_reached: bool, via_res: float) -> Trial:
        table_hit = tuple(SEGMENT_NAMES[i] for i in np.flatnonzero(st.tgap <= s.touch_tolerance))
        contacts = _contact_list(st, s) if outcome != "no contact" else ()
        center, normal = palm_frame(st.rot, st.pos)
        return Trial(
            plan=plan,
            contacts=contacts,
            outcome=outcome,
            reason=reason,
            via_reached=via_reached,
            via_residual=via_res,
            table_collision=bool(table_hit),
            collided_segments=table_hit,
            q_final=st.q.copy(),
            path_q=np.array(path_q),
            path_phase=np.array(path_phase, dtype=np.int8),
            path_hand_rotation=np.array(path_rot),
            palm_center=center,
            palm_normal=normal,
        )

    # MG step 2: transport to the via point.
    step = 0
    via_reached = False
    err = np.inf
    event = "free"
    for _ in range(s.max_transport_steps):
        qn, err = arm_step(st.q, via, eff_joint, eff_local, s.max_joint_step)
        if err < s.via_tolerance:
            via_reached = True
            break
        step += 1
        set_wrist(qn, st, step)
        _, event = move(qn, PHASE_TRANSPORT)
        if event != "free":
            break
    via_res = float(err)
    if event == "table":
        return finish(
            "table collision",
            "the arm or hand hit the table on the way to the via point",
            via_reached,
            via_res,
        )

    # MG step 3: approach from the via point toward o, fingers flexing at rate v.
    if event == "free":
        p0 = st.pos[eff_joint] + st.rot[eff_joint] @ eff_local
        n_app = max(1, int(np.ceil(np.linalg.norm(o - p0) / s.approach_step)))
        q_f0 = st.q[FINGER_JOINTS].copy()
        for k in range(1, n_app + 1):
            target = p0 + (o - p0) * (k / n_app)
            qn, _ = arm_step(st.q, target, eff_joint, eff_local, s.max_joint_step)
            step += 1
            set_wrist(qn, st, step)
            qn[FINGER_JOINTS] = q_f0 + (finger_top * plan.v - q_f0) * (k / n_app)
            _, event = move(qn, PHASE_APPROACH)
            if event != "free":
                break
        if event == "table":
            return finish(
                "table collision",
                "the arm or hand hit the table during the approach",
                via_reached,
                via_res,
            )
        if event == "free":
            p = st.pos[eff_joint] + st.rot[eff_joint] @ eff_local
            dist = float(np.linalg.norm(p - o))
            if not via_reached:
                reach = arm_reach_length(reach_target)
                far = float(np.linalg.norm(via - SHOULDER))
                why = (
                    f"the via point was not reached (residual {via_res:.0f} units"
                    + (
                        f"; it lies {far:.0f} units from the shoulder, beyond the arm's reach "
                        f"of {reach:.0f}"
                        if far > reach
                        else ""
                    )
                    + ")"
                )
            else:
                why = "the via point was reached"
            return finish(
                "no contact",
                f"the approach ended without touching the object "
                f"({why}; the effector stopped {dist:.0f} units from the object's "
                "centre)",
                via_reached,
                via_res,
            )

    # MG step 5: the enclosure reflex.
    table_touched = False
    stopped = {int(j): False for j in FINGER_JOINTS}
    for _ in range(s.enclosure_iterations):
        moved = False
        for d in DIGITS:
            for j in DIGIT_JOINTS[d]:
                if stopped[j]:
                    continue
                sub = _SUBTREE[j]
                og, tg = st.worst(sub)
                if og <= s.touch_tolerance or tg <= s.touch_tolerance:
                    stopped[j] = True
                    continue
                qn = st.q.copy()
                qn[j] = min(qn[j] + s.enclosure_step, UPPER[j])
                new = world.check(qn, sub, st)
                c = _classify(new, s, sub)
                if c == "inside":
                    new = _bisect(world, st, new, sub)
                    c = _classify(new, s, sub)
                st = new
                moved = True
                if c == "table":
                    table_touched = True
                if c != "free" or qn[j] >= UPPER[j]:
                    stopped[j] = True
        if moved:
            record(st, PHASE_ENCLOSURE)
        if all(stopped.values()):
            break
    if table_touched or np.min(st.tgap) <= s.touch_tolerance:
        return finish(
            "table collision",
            "a digit hit the table during the enclosure reflex",
            via_reached,
            via_res,
        )
    return finish(
        "contact",
        "the hand touched the object and the enclosure reflex closed it",
        via_reached,
        via_res,
    )
