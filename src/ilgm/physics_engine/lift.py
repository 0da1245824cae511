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

The arm's bodies are gravity-compensated: the test is of the grip, not of the arm's strength.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ilgm.body.arm_hand import HAND_JOINT, JOINT_NAMES, JOINTS, check_posture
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

    @property
    def n_contacts(self) -> int:
        return len(self.contact_segments)


@lru_cache(maxsize=32)
def _model(scene: Scene, params: LiftParams, hand: str = "ours", arm_holds: bool = True):
    # one compiled model a scene (a run's test trials share a few); the table is left out
    import mujoco

    m = build_model(scene, params, table=False, hand=hand, arm_holds=arm_holds)
    ids = (
        m.body(HAND_BODY).id,
        m.body(OBJECT_BODY).id,
        m.geom(OBJECT_GEOM).id,
        m.actuator(LIFT_JOINT).id,
        np.array([m.jnt_qposadr[m.joint(n).id] for n in JOINT_NAMES]),
        np.array([m.actuator(n).id for n in JOINT_NAMES]),
    )
    return m, ids, mujoco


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
    """n steps, or (stop_early) until `slipped()`: the object has left the grip for good."""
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
    hand: str = "ours",
    arm_holds: bool = True,
    stop_early: bool = False,
) -> LiftResult:
    """The lift test of the final posture `q_final` (19 joint angles, radians, of the hand
    model `hand`) holding the object of `scene` (see the module's docstring for the
    protocol).

    `arm_holds` False: the upper arm and forearm pass through the object, so only the hand
    can carry it. `stop_early`: the settling ends once everything is at rest, and the hold
    (and the lift) as soon as the object has slipped past `max_slip_m`, the verdict then
    known (a dropped object's slip is then the slip at that moment, not after the fall)."""
    q = check_posture(q_final, "lift_test: q_final")
    if not isinstance(scene, Scene):
        raise TypeError(f"lift_test: scene must be an ilgm.world.Scene, got {scene!r}")
    if not isinstance(params, LiftParams):
        raise TypeError(f"lift_test: params must be a LiftParams, got {params!r}")
    p = params
    m, (hand, obj, obj_geom, lifter, qadr, act), mujoco = _model(scene, p, hand, arm_holds)
    d = mujoco.MjData(m)
    d.qpos[qadr] = q
    target = q.copy()
    upper = m.jnt_range[:, 1][[m.joint(n).id for n in JOINT_NAMES]]
    target[_DIGIT] = np.minimum(q[_DIGIT] + math.radians(p.squeeze_deg), upper[_DIGIT])
    d.ctrl[act] = target
    dt = p.timestep_s
    g = np.array([0.0, -p.gravity_m_s2, 0.0])
    try:
        m.opt.gravity[:] = 0.0
        mujoco.mj_forward(m, d)
        _settle(mujoco, m, d, _steps(p.settle_s, dt), p, stop_early)
        start = _in_hand(d, hand, obj)

        def slipped() -> bool:
            moved = float(np.linalg.norm(_in_hand(d, hand, obj) - start))
            return not moved < p.max_slip_m

        m.opt.gravity[:] = g
        _hold(mujoco, m, d, _steps(p.hold_s, dt), slipped, stop_early)
        slip = float(np.linalg.norm(_in_hand(d, hand, obj) - start))
        force, names, opposed = _contacts(mujoco, m, d, obj_geom)
        held = bool(np.isfinite(slip) and slip < p.max_slip_m)
        lifted = lift_slip = None
        if lift and (held or not stop_early):
            n_lift, n_shake = _steps(p.lift_s, dt), _steps(p.shake_s, dt)
            for k in range(1, n_lift + n_shake + 1):
                if k <= n_lift:  # a smooth rise: no jerk at either end
                    y = p.lift_m * 0.5 * (1.0 - math.cos(math.pi * k / n_lift))
                else:
                    t = (k - n_lift) * dt
                    y = p.lift_m + p.shake_amplitude_m * math.sin(2.0 * math.pi * p.shake_hz * t)
                d.ctrl[lifter] = y
                mujoco.mj_step(m, d)
                if stop_early and k % CHECK_STEPS == 0 and slipped():
                    break
            lift_slip = float(np.linalg.norm(_in_hand(d, hand, obj) - start))
            lifted = bool(held and np.isfinite(lift_slip) and lift_slip < p.max_slip_m)
        elif lift:  # dropped in the hold, stopped early: not lifted either
            lift_slip, lifted = slip, False
    finally:
        m.opt.gravity[:] = g  # the cached model as built
    if held:
        reason = f"held: slipped {1000 * slip:.2f} mm in {p.hold_s:g} s on {len(names)} contact(s)"
    else:
        reason = f"dropped: slipped {1000 * slip:.1f} mm (limit {1000 * p.max_slip_m:g} mm)"
    if lift:
        reason += "; lifted and shaken: " + (
            "held" if lifted else f"dropped ({1000 * lift_slip:.1f} mm)"
        )
    return LiftResult(held, slip, force, names, lifted, lift_slip, reason, opposed)


__all__ = ["HAND_BODY", "LiftResult", "lift_test"]
