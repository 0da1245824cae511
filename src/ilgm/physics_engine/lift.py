"""The lift test of one final posture (issue 12): does the hand hold the object in physics?

The protocol, every constant in `LiftParams` (docs/decisions.md, "The lift test"):

1. The body set to the trial's final posture, each joint held there by a position servo;
   the object free, at its place, with its mass; no table (the hand alone must carry it);
   gravity off.
2. The squeeze: the digits' targets move `squeeze_deg` further into flexion (within their
   limits) and the grip settles for `settle_s`.
3. The hold: gravity on for `hold_s`. Held: the object moved less than `max_slip_m` in the
   hand's frame over the hold.
4. The stricter variant (`lift=True`): then the shoulder rises `lift_m` over `lift_s` and
   shakes up and down (`shake_amplitude_m` at `shake_hz` for `shake_s`); lifted: the object
   moved less than `max_slip_m` in the hand's frame from the start of the hold to the end.
5. The six-direction test (`directions=True`, issue 29): from the squeezed state, the
   object's weight along each of +x, -x, +y, -y, +z, -z in turn (`direction_hold_s` each,
   the state restored between them); a grip holds in all six (eq. 4 balances the contact
   forces with no gravity at all: a grasp it accepts holds whatever the load's direction).
   The -y hold is step 3's, at its length.

The arm's bodies are gravity-compensated: the test is of the grip, not of the arm's strength.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ilgm.body.arm_hand import HAND_JOINT, JOINT_NAMES, JOINTS, check_posture, hand_geometry
from ilgm.physics_engine.mjcf import LIFT_JOINT, OBJECT_BODY, OBJECT_GEOM, build_model
from ilgm.physics_engine.params import DEFAULT_PARAMS, LiftParams
from ilgm.world.scene import Scene

HAND_BODY = JOINT_NAMES[HAND_JOINT]  # its frame is the hand frame (ilgm.body)
_DIGIT = np.array([jt.group in ("finger", "thumb") for jt in JOINTS])


@dataclass(frozen=True)
class LiftResult:
    """What the lift test found. Forces in newtons, lengths in metres."""

    held: bool  # the object stayed in the hand through the hold (gravity on)
    slip_m: float  # how far the object moved in the hand's frame over the hold
    contact_force_n: float  # the body's normal forces on the object summed, at the hold's end
    contact_segments: tuple[str, ...]  # the segments touching the object then
    lifted: bool | None = None  # the stricter variant: still held after the lift and shake
    lift_slip_m: float | None = None  # its slip, from the start of the hold to the end
    reason: str = ""  # in words
    # two of the contacts at the hold's end push from opposing sides (outward normals more
    # than 90 degrees apart): a grip, not the object resting on the hand
    opposed: bool = False
    # the six-direction test (directions=True): the slip with the load along each of
    # DIRECTIONS (the -y one the hold's), and whether it stayed under max_slip_m
    direction_slips_m: tuple[float, ...] | None = None
    directions_held: tuple[bool, ...] | None = None

    @property
    def grip(self) -> bool | None:
        """Held with the load along all six directions (None: not tested)."""
        return None if self.directions_held is None else all(self.directions_held)

    @property
    def n_contacts(self) -> int:
        return len(self.contact_segments)


# The six directions of the load, in the paper's frame (y up): the order of
# LiftResult.directions_held.
DIRECTIONS = ("+x", "-x", "+y", "-y", "+z", "-z")
_UNIT = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)
_DOWN = DIRECTIONS.index("-y")  # gravity's own direction: the hold of step 3


@dataclass
class _Rig:
    """One compiled model a scene, with its one MjData (reset for each test, not made anew)
    and the ids the test reads."""

    m: object
    d: object
    hand: int
    obj: int
    obj_geom: int
    lifter: int
    qadr: np.ndarray  # qpos addresses of the joints that move (-1: welded)
    act: np.ndarray  # actuator ids of those joints (-1: welded)
    welded_bodies: np.ndarray  # the welded arm's bodies, whose quat follows the posture
    welded_joints: np.ndarray  # ... and the body joints they stand for
    welded_axes: np.ndarray  # ... and those joints' unit axes
    upper: np.ndarray  # each body joint's upper limit (radians)


@lru_cache(maxsize=32)
def _rig(scene: Scene, params: LiftParams, hand: str, arm_holds: bool, arm: str) -> _Rig:
    # one compiled model a scene (a run's test trials share a few); the table is left out
    import mujoco

    m = build_model(scene, params, table=False, hand=hand, arm_holds=arm_holds, arm=arm)
    moving = [n for n in JOINT_NAMES if mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) >= 0]
    qadr = np.array([m.jnt_qposadr[m.joint(n).id] if n in moving else -1 for n in JOINT_NAMES])
    act = np.array([m.actuator(n).id if n in moving else -1 for n in JOINT_NAMES])
    welded = [j for j, n in enumerate(JOINT_NAMES) if n not in moving]
    upper = np.radians([jt.upper_deg for jt in JOINTS])
    axes = hand_geometry(hand).joint_axis[welded].reshape(-1, 3)
    axes = axes / np.linalg.norm(axes, axis=1, keepdims=True)
    return _Rig(
        m, mujoco.MjData(m), m.body(HAND_BODY).id, m.body(OBJECT_BODY).id,
        m.geom(OBJECT_GEOM).id, m.actuator(LIFT_JOINT).id, qadr, act,
        np.array([m.body(JOINT_NAMES[j]).id for j in welded], dtype=np.int64),
        np.array(welded, dtype=np.int64), axes, upper,
    )  # fmt: skip


def _set_posture(mujoco, r: _Rig, q: np.ndarray, params: LiftParams) -> None:
    """The rig reset to posture `q`: the moving joints there with their servos' targets
    (the digits' `squeeze_deg` further into flexion, within their limits), a welded arm's
    bodies turned by their joints' angles (a hinge at the body's origin: R(axis, q))."""
    m, d = r.m, r.d
    mujoco.mj_resetData(m, d)
    on = r.qadr >= 0
    d.qpos[r.qadr[on]] = q[on]
    target = q.copy()
    squeeze = _DIGIT & on
    target[squeeze] = np.minimum(q[squeeze] + math.radians(params.squeeze_deg), r.upper[squeeze])
    d.ctrl[r.act[on]] = target[on]
    if len(r.welded_joints):
        half = 0.5 * q[r.welded_joints]
        m.body_quat[r.welded_bodies] = np.column_stack(
            [np.cos(half), r.welded_axes * np.sin(half)[:, None]]
        )


def _in_hand(d, hand: int, obj: int) -> np.ndarray:
    """The object's centre in the hand's frame (metres)."""
    rot = d.xmat[hand].reshape(3, 3)
    return rot.T @ (d.xpos[obj] - d.xpos[hand])


def _contacts(mujoco, m, d, obj_geom: int) -> tuple[float, tuple[str, ...], bool]:
    """The body's normal forces on the object summed, the segments touching it, and whether
    two of its contacts oppose each other (outward normals more than 90 degrees apart)."""
    force = np.zeros(6)
    total, names, normals = 0.0, [], []
    for k in range(d.ncon):
        c = d.contact[k]
        g1, g2 = int(c.geom1), int(c.geom2)
        if obj_geom not in (g1, g2):
            continue
        other = g2 if g1 == obj_geom else g1
        mujoco.mj_contactForce(m, d, k, force)
        total += float(force[0])  # the normal component, in the contact frame
        if force[0] > 0.0:  # the frame's normal points from geom1 to geom2
            normals.append(c.frame[:3] if g1 == obj_geom else -c.frame[:3])
        name = m.geom(other).name
        if name not in names:
            names.append(name)
    n = np.array(normals).reshape(-1, 3)
    opposed = bool(len(n) >= 2 and np.min(n @ n.T) < 0.0)
    return total, tuple(names), opposed


def _steps(seconds: float, dt: float) -> int:
    return max(1, int(round(seconds / dt)))


# stop_early: the state is looked at every CHECK_STEPS steps (a look costs about one step)
CHECK_STEPS = 10


def _settle(mujoco, m, d, n: int, p: LiftParams, stop_early: bool) -> None:
    """The squeeze's settling with gravity off: n steps, or (stop_early) until every joint,
    the object's included, moves slower than `rest_speed` after `min_settle_s`."""
    if not stop_early:
        mujoco.mj_step(m, d, n)
        return
    done, first = 0, _steps(p.min_settle_s, p.timestep_s)
    while done < n:
        k = min(CHECK_STEPS, n - done)
        mujoco.mj_step(m, d, k)
        done += k
        if done >= first and float(np.max(np.abs(d.qvel))) < p.rest_speed:
            return


def _hold(mujoco, m, d, n: int, slipped, stop_early: bool) -> None:
    """n steps, or (stop_early) until `slipped()`: the object has left the grip for good.
    (Ending a hold at rest, or once the creep's rate made the verdict sure, was measured
    and lost verdicts: the object creeps on under a steady load; docs/benchmarks.md.)"""
    if not stop_early:
        mujoco.mj_step(m, d, n)
        return
    done = 0
    while done < n:
        k = min(CHECK_STEPS, n - done)
        mujoco.mj_step(m, d, k)
        done += k
        if slipped():
            return


def lift_test(
    q_final: np.ndarray,
    scene: Scene,
    params: LiftParams = DEFAULT_PARAMS,
    *,
    lift: bool = False,
    directions: bool = False,
    hand: str = "ours",
    arm_holds: bool = True,
    arm: str = "servo",
    stop_early: bool = False,
) -> LiftResult:
    """The lift test of the final posture `q_final` (19 joint angles, radians, of the hand
    model `hand`) holding the object of `scene` (see the module's docstring for the
    protocol).

    `arm_holds` False: the upper arm and forearm pass through the object, so only the hand
    can carry it. `arm` "welded": the shoulder, elbow and wrist fixed at their angles (no
    servo: the test is of the grip, and the arm's seven stiff servos are a third of the
    rig's degrees of freedom); "servo": each held by its position servo. `directions`: the
    six-direction test too (step 5). `stop_early`: the settling ends once everything is at
    rest, each hold (and the lift) as soon as the object has slipped past `max_slip_m`, the
    verdict then known (a dropped object's slip is then the slip at that moment, not after
    the fall)."""
    q = check_posture(q_final, "lift_test: q_final")
    if not isinstance(scene, Scene):
        raise TypeError(f"lift_test: scene must be an ilgm.world.Scene, got {scene!r}")
    if not isinstance(params, LiftParams):
        raise TypeError(f"lift_test: params must be a LiftParams, got {params!r}")
    if arm not in ARMS:
        raise ValueError(f"lift_test: arm must be one of {', '.join(ARMS)}, got {arm!r}")
    if arm == "welded" and arm_holds:
        raise ValueError("lift_test: a welded arm cannot hold the object (arm_holds=True)")
    import mujoco

    p = params
    r = _rig(scene, p, hand, arm_holds, arm)
    m, d = r.m, r.d
    _set_posture(mujoco, r, q, p)
    dt = p.timestep_s
    g = np.array([0.0, -p.gravity_m_s2, 0.0])
    held_along = slips = None
    try:
        m.opt.gravity[:] = 0.0
        mujoco.mj_forward(m, d)
        _settle(mujoco, m, d, _steps(p.settle_s, dt), p, stop_early)
        start = _in_hand(d, r.hand, r.obj)
        squeezed = _state(mujoco, m, d) if directions else None

        def slip() -> float:
            return float(np.linalg.norm(_in_hand(d, r.hand, r.obj) - start))

        def slipped() -> bool:
            return not slip() < p.max_slip_m

        m.opt.gravity[:] = g
        _hold(mujoco, m, d, _steps(p.hold_s, dt), slipped, stop_early)
        slip_m = slip()
        force, names, opposed = _contacts(mujoco, m, d, r.obj_geom)
        held = bool(np.isfinite(slip_m) and slip_m < p.max_slip_m)
        lifted = lift_slip = None
        if lift and (held or not stop_early):
            _lift_and_shake(mujoco, r, p, slipped, stop_early)
            lift_slip = slip()
            lifted = bool(held and np.isfinite(lift_slip) and lift_slip < p.max_slip_m)
        elif lift:  # dropped in the hold, stopped early: not lifted either
            lift_slip, lifted = slip_m, False
        if directions:
            slips = [slip_m] * len(DIRECTIONS)
            n = _steps(p.direction_hold_s, dt)
            for k, unit in enumerate(_UNIT):
                if k == _DOWN:
                    continue
                _restore(mujoco, m, d, squeezed)
                m.opt.gravity[:] = p.gravity_m_s2 * unit
                _hold(mujoco, m, d, n, slipped, stop_early)
                slips[k] = slip()
            held_along = [bool(np.isfinite(x) and x < p.max_slip_m) for x in slips]
    finally:
        m.opt.gravity[:] = g  # the cached model as built
    if held:
        reason = (
            f"held: slipped {1000 * slip_m:.2f} mm in {p.hold_s:g} s on {len(names)} contact(s)"
        )
    else:
        reason = f"dropped: slipped {1000 * slip_m:.1f} mm (limit {1000 * p.max_slip_m:g} mm)"
    if lift:
        reason += "; lifted and shaken: " + (
            "held" if lifted else f"dropped ({1000 * lift_slip:.1f} mm)"
        )
    if held_along is not None:
        lost = [DIRECTIONS[k] for k, h in enumerate(held_along) if not h]
        reason += "; the load along all six directions: " + (
            "held" if not lost else "dropped along " + ", ".join(lost)
        )
    return LiftResult(
        held, slip_m, force, names, lifted, lift_slip, reason, opposed,
        None if slips is None else tuple(slips),
        None if held_along is None else tuple(held_along),
    )  # fmt: skip


def _lift_and_shake(mujoco, r: _Rig, p: LiftParams, slipped, stop_early: bool) -> None:
    """Step 4: the shoulder's slide rises `lift_m` (a smooth rise: no jerk at either end),
    then shakes; the target changes every step."""
    dt = p.timestep_s
    n_lift, n_shake = _steps(p.lift_s, dt), _steps(p.shake_s, dt)
    for k in range(1, n_lift + n_shake + 1):
        if k <= n_lift:
            y = p.lift_m * 0.5 * (1.0 - math.cos(math.pi * k / n_lift))
        else:
            t = (k - n_lift) * dt
            y = p.lift_m + p.shake_amplitude_m * math.sin(2.0 * math.pi * p.shake_hz * t)
        r.d.ctrl[r.lifter] = y
        mujoco.mj_step(r.m, r.d)
        if stop_early and k % CHECK_STEPS == 0 and slipped():
            break


def _state(mujoco, m, d) -> np.ndarray:
    """The state everything mj_step reads (mjSTATE_INTEGRATION: the solver's warm start
    too), to restore between the six holds."""
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    out = np.empty(mujoco.mj_stateSize(m, spec))
    mujoco.mj_getState(m, d, out, spec)
    return out


def _restore(mujoco, m, d, state: np.ndarray) -> None:
    mujoco.mj_setState(m, d, state, mujoco.mjtState.mjSTATE_INTEGRATION)
    mujoco.mj_forward(m, d)


ARMS = ("servo", "welded")


__all__ = ["ARMS", "DIRECTIONS", "HAND_BODY", "LiftResult", "lift_test"]
