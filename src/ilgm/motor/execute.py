"""Movement generation: the paper's MG algorithm, steps 1-7, as one compiled call.

1. Start from the rest posture (the zero posture, Fig. 16, unless the scene needs another),
   the wrist at its start, the fingers open.
2. Transport to the via point o + h (`transport.transport`).
3. Approach o, the fingers pre-flexing at rate v (`transport.approach`).
4. No touch by the end: an empty contact list.
5. Touch: the enclosure reflex (`enclosure.enclosure_reflex`).
6. The contact list, push directions, force-bearing contacts and the virtual palm
   (`contacts`).
7. The record: `Trial` (`ilgm.motor.trial`), built once in Python.

`execute_plan` is the compiled whole; `execute` validates its arguments and builds the record.
"""

from __future__ import annotations

import math
import threading
from collections import namedtuple
from types import SimpleNamespace

import numba as nb
import numpy as np

from ilgm.body.arm_hand import (
    ARM_JOINTS,
    IS_PALM,
    N_JOINTS,
    N_SEGMENTS,
    SEGMENT_NAMES,
    SHOULDER,
    WRIST_JOINT,
    WRIST_JOINTS,
    arm_reach_length,
    chain_length,
    check_posture,
    reach_target_point,
)
from ilgm.motor.collision import contact_model_gaps
from ilgm.motor.contacts import contact_list, palm_frame, virtual_palm
from ilgm.motor.enclosure import enclosure_reflex
from ilgm.motor.moves import check
from ilgm.motor.plan import MotorPlan
from ilgm.motor.settings import DEFAULT_SETTINGS, MotorSettings
from ilgm.motor.state import FREE, TABLE, WHOLE_BODY, copy_posture, new_postures
from ilgm.motor.transport import (
    COMMAND,
    approach,
    new_path,
    reach2,
    record,
    transport,
)
from ilgm.motor.trial import PHASE_TRANSPORT, Contact, Trial
from ilgm.world.scene import Scene
from ilgm.world.solids import KIND_BOX, records, solid_geometry

OUTCOME_CONTACT = 0
OUTCOME_NO_CONTACT = 1
OUTCOME_TABLE = 2
OUTCOMES = ("contact", "no contact", "table collision")
WHY_TRANSPORT_TABLE = 0
WHY_APPROACH_TABLE = 1
WHY_NO_TOUCH = 2
WHY_ENCLOSURE_TABLE = 3
WHY_CLOSED = 4
REASONS = (
    "the arm or hand hit the table on the way to the via point",
    "the arm or hand hit the table during the approach",
    "",  # said by `_no_touch_reason`
    "a digit hit the table during the enclosure reflex",
    "the hand touched the object and the enclosure reflex closed it",
)


# How a movement ended (a record; execute_plan returns an array of one).
ENDING = np.dtype(
    [
        ("outcome", np.int64),  # OUTCOME_*
        ("why", np.int64),  # WHY_*
        ("via_reached", np.bool_),
        ("via_residual", np.float64),
        ("effector_distance", np.float64),  # from o after an approach without touch, else nan
        ("q_final", np.float64, (N_JOINTS,)),
        ("n_table_hits", np.int64),  # segments within touch tolerance of the table
        ("table_hit", np.uint8, (N_SEGMENTS,)),  # 1: the segment is one of them
        ("n_non_bearing", np.int64),  # contacts that bear no force (D1)
        ("palm_center", np.float64, (3,)),
        ("palm_normal", np.float64, (3,)),
        ("has_virtual_palm", np.bool_),  # D10 (outcome "contact", palm_threshold >= 0)
        ("virtual_palm_point", np.float64, (3,)),
        ("virtual_palm_normal", np.float64, (3,)),
        ("virtual_palm_distance", np.float64),
        ("behind_palm", np.bool_),  # palmModel virtual: the object's centre behind the palm
    ],
    align=True,
)


# What `execute_plan` returns, the ENDING record's fields unpacked (derived from it, so the
# two cannot drift apart), then the contact list (CONTACT records) and the path.
Movement = namedtuple(
    "Movement", (*ENDING.names, "contacts", "path_q", "path_phase", "path_hand_rotation")
)


@nb.njit(cache=True)
def execute_plan(
    q0, via, center, v, wrist_target, wrist_start, auto_palm, effector_joint, effector_local,
    via_joint, via_local, s, solids, tables, has_table, capacity, palm_threshold, commands,
    postures,
):  # fmt: skip
    """MG steps 1-7 from posture q0 with the Steps `s`: the plan (via point, object centre,
    enclosure rate, wrist target and start, automatic palm, Reach2Target point, the point the
    transport brings to the via point) goes into the
    COMMAND record commands[0], the movement runs in the two POSTURE records given (a
    workspace: their contents on entry do not matter), against the SOLID records solids[0]
    (the object) and tables[0]; the virtual palm too when palm_threshold >= 0."""
    solid = solids[0]
    table = tables[0]
    cmd = commands[0]
    for a in range(3):  # (element by element: see state.copy_posture)
        cmd.via[a] = via[a]
        cmd.center[a] = center[a]
        cmd.wrist_target[a] = wrist_target[a]
        cmd.wrist_start[a] = wrist_start[a]
        cmd.effector_local[a] = effector_local[a]
        cmd.via_local[a] = via_local[a]
    cmd.v = v
    cmd.auto_palm = auto_palm
    cmd.effector_joint = effector_joint
    cmd.via_joint = via_joint
    cur = postures[0]
    new = postures[1]
    for j in range(N_JOINTS):
        cur.q[j] = q0[j]
    check(cur, np.int64(WHOLE_BODY), s, solid, table, has_table)
    copy_posture(new, cur)
    path = new_path(capacity)
    n = record(path, np.int64(0), cur, np.int64(PHASE_TRANSPORT))
    # MG step 2
    event, via_reached, via_residual, step, n = transport(
        cur, new, cmd, s, solid, table, has_table, path, n
    )
    outcome, why = OUTCOME_CONTACT, WHY_CLOSED
    distance = np.nan
    if event == TABLE:
        outcome, why = OUTCOME_TABLE, WHY_TRANSPORT_TABLE
    elif event == FREE:
        # MG step 3
        if s.simulator_reach:  # reachModel = simulator: REACH2's jumps and back-off
            event, distance, n = reach2(cur, new, cmd, s, solid, table, has_table, path, n)
        else:
            event, distance, n = approach(cur, new, cmd, s, solid, table, has_table, path, n, step)
        if event == TABLE:
            outcome, why = OUTCOME_TABLE, WHY_APPROACH_TABLE
        elif event == FREE:
            outcome, why = OUTCOME_NO_CONTACT, WHY_NO_TOUCH  # MG step 4
    if outcome == OUTCOME_CONTACT:
        # MG step 5
        table_touched, n = enclosure_reflex(cur, new, s, solid, table, has_table, path, n)
        if table_touched:
            outcome, why = OUTCOME_TABLE, WHY_ENCLOSURE_TABLE
    # MG step 6
    if s.point_collisions:  # point gaps steered the movement; the contact model finds contacts
        contact_model_gaps(cur, solid, s.cut, s.centreline)
    # (no contact: an empty list, whatever the last posture's gaps)
    touch = -np.inf if outcome == OUTCOME_NO_CONTACT else s.touch_tolerance
    contacts = contact_list(
        cur,
        touch,
        s.centreline,
        not (s.centreline or s.palm_virtual),
        solid,
        s.keep_inside,
        s.crossed_face,
    )
    endings = np.zeros(1, ENDING)
    e = endings[0]
    e["outcome"], e["why"], e["via_reached"] = outcome, why, via_reached
    e["via_residual"], e["effector_distance"] = via_residual, distance
    for j in range(N_JOINTS):
        e["q_final"][j] = cur.q[j]
    for i in range(N_SEGMENTS):
        if cur.table_gap[i] <= s.touch_tolerance:
            e["table_hit"][i] = 1
            e["n_table_hits"] += 1
    for r in range(contacts.shape[0]):
        if not contacts[r]["bears_force"]:
            e["n_non_bearing"] += 1
    center, normal = palm_frame(cur)
    for a in range(3):
        e["palm_center"][a] = center[a]
        e["palm_normal"][a] = normal[a]
    behind_palm = False
    if s.palm_virtual:  # the simulator rejects a grasp with the object behind the palm
        o = cmd.center
        behind = 0.0
        for a in range(3):
            behind += (o[a] - center[a]) * normal[a]
        behind_palm = behind <= 0.0
        e["behind_palm"] = behind_palm
    # (a rejected grasp has no virtual palm: Hand.contact returns before its palm test)
    if outcome == OUTCOME_CONTACT and palm_threshold >= 0 and not behind_palm:
        joins, point, inward, distance = virtual_palm(
            solid,
            contacts,
            center,
            normal,
            palm_threshold,
            not s.palm_virtual,
            s.palm_through_centre,
        )
        e["has_virtual_palm"] = joins
        for a in range(3):
            e["virtual_palm_point"][a] = point[a]
            e["virtual_palm_normal"][a] = inward[a]
        e["virtual_palm_distance"] = distance
    return (
        endings,
        contacts,
        path.q[:n].copy(),
        path.phase[:n].copy(),
        path.hand_rotation[:n].copy(),
    )


# ---------------------------------------------------------------------------------------------
# The Python side: validate, pack (cached: scenes and settings are immutable), build the record.

_CACHE_MAX = 256
_SCENES: dict[int, tuple] = {}
_SETTINGS: dict[int, tuple] = {}
_TARGETS: dict[tuple[str, str], tuple] = {}  # (Reach2Target code, hand model)
_STARTS: dict[tuple, np.ndarray] = {}
_NO_TABLE = solid_geometry(KIND_BOX, np.zeros(3), np.eye(3), None, None, None, np.ones(3))
CONTACT_NAMES = tuple("palm" if IS_PALM[i] else SEGMENT_NAMES[i] for i in range(N_SEGMENTS))


def _cached(cache: dict, obj, make):
    hit = cache.get(id(obj))
    if hit is not None and hit[0] is obj:
        return hit[1]
    value = make(obj)
    if len(cache) >= _CACHE_MAX:
        cache.clear()
    cache[id(obj)] = (obj, value)  # the entry holds the object: its id stays unique
    return value


def _scene_records(sc: Scene) -> tuple:
    if not isinstance(sc, Scene):
        raise TypeError(f"execute: scene must be a Scene, got {type(sc).__name__}")
    t = sc.table_solid()
    table = _NO_TABLE if t is None else t.geometry()
    o = np.ascontiguousarray(sc.center, dtype=np.float64)
    span = float(np.linalg.norm(o - SHOULDER))
    return sc.object_solid().geometry(), table, t is not None, o, span


def scene_geometry(scene: Scene) -> tuple[np.ndarray, np.ndarray, bool, np.ndarray, float]:
    """(object, table or a stand-in (SOLID records, arrays of one), has table, centre o, o's
    distance from the shoulder), cached per scene."""
    return _cached(_SCENES, scene, _scene_records)


def _steps(st: MotorSettings) -> tuple:
    if not isinstance(st, MotorSettings):
        raise TypeError(f"execute: settings must be MotorSettings, got {type(st).__name__}")
    return st.steps(), np.radians(np.asarray(st.start_wrist_deg, dtype=np.float64))


def _target(code: str, hand: str = "ours") -> tuple:
    hit = _TARGETS.get((code, hand)) if isinstance(code, str) else None
    if hit is None:
        joint, local = reach_target_point(code, hand)  # validates the code
        reach = arm_reach_length(code, hand)
        hit = (int(joint), np.ascontiguousarray(local, dtype=np.float64), reach)
        _TARGETS[(code, hand)] = hit
    return hit


def start_posture(start_arm_deg, wrist_start: np.ndarray) -> np.ndarray:
    """MG step 1: the rest posture (zero, or the four arm angles given in degrees), the wrist
    at its start, the fingers open."""
    arm = start_arm_deg
    if arm is not None and not isinstance(arm, tuple):
        arm = tuple(float(x) for x in arm)
    key = (arm, wrist_start.tobytes())
    q = _STARTS.get(key)
    if q is None:
        q = np.zeros(N_JOINTS)
        if start_arm_deg is not None:
            q[ARM_JOINTS] = np.radians(np.asarray(start_arm_deg, dtype=np.float64))
        q[WRIST_JOINTS] = wrist_start
        check_posture(q, "execute start posture")
        if len(_STARTS) >= _CACHE_MAX:
            _STARTS.clear()
        _STARTS[key] = q
    return q


_RAD = math.pi / 180.0
_LOCAL = threading.local()


def _workspace(hand: str):
    """This thread's records for `execute_plan` (a command, and two postures of the hand
    model), made once."""
    space = getattr(_LOCAL, "space", None)
    if space is None:
        space = _LOCAL.space = SimpleNamespace(commands=records(COMMAND, 1), postures={})
    if hand not in space.postures:
        space.postures[hand] = new_postures(hand=hand)
    return space.commands, space.postures[hand]


_PREPARED: dict[tuple, tuple] = {}
_ORIGIN = np.zeros(3)  # a joint frame's origin (the wrist: joint wrist_bank's)
_WRIST_REACH = chain_length(WRIST_JOINT)


def _prepare(scene, settings, reach_target, start_arm_deg) -> tuple:
    """What a movement needs of its scene, settings, Reach2Target point and rest posture,
    validated once (`movement` caches it)."""
    eff_joint, eff_local, reach = _target(reach_target, settings.hand_model)
    via_joint, via_local, via_reach = eff_joint, eff_local, reach
    if settings.via_point == "wrist":  # hpRanges = simulator: the wrist to the via point
        via_joint, via_local, via_reach = WRIST_JOINT, _ORIGIN, _WRIST_REACH
    solid, table, has_table, o, span = scene_geometry(scene)
    steps, w0 = _cached(_SETTINGS, settings, _steps)
    q0 = start_posture(start_arm_deg, w0)
    # The path's capacity: the start, every transport step, the approach (at most the
    # effector's distance to o in approach steps: the effector stays within reach of the
    # shoulder) and every reflex iteration.
    capacity = (
        3
        + steps.max_transport_steps
        + math.ceil((span + reach) / steps.approach_step)
        + steps.enclosure_iterations
    )
    return (
        solid, table, has_table, o, steps, w0, q0, eff_joint, eff_local, via_joint, via_local,
        via_reach, capacity,
    )  # fmt: skip


def movement(
    plan: MotorPlan,
    scene: Scene,
    *,
    reach_target: str = "INDEX1",
    auto_palm: bool = False,
    settings: MotorSettings = DEFAULT_SETTINGS,
    start_arm_deg: tuple[float, float, float, float] | None = None,
    palm_threshold: float = -1.0,
) -> tuple[Movement, np.ndarray, float]:
    """Validate and run `execute_plan`: (its result, the via point, the arm's reach)."""
    if not isinstance(plan, MotorPlan):
        raise TypeError(f"execute: plan must be a MotorPlan, got {type(plan).__name__}")
    if auto_palm and plan.r is not None:
        raise ValueError("execute: auto_palm drives the wrist, so plan.r must be None")
    if not isinstance(reach_target, str):
        _target(reach_target)  # raises, naming the bad code
    if start_arm_deg is not None and not isinstance(start_arm_deg, tuple):
        start_arm_deg = tuple(float(x) for x in start_arm_deg)
    key = (id(scene), id(settings), reach_target, start_arm_deg)
    hit = _PREPARED.get(key)
    if hit is None or hit[0] is not scene or hit[1] is not settings:
        hit = (scene, settings, _prepare(scene, settings, reach_target, start_arm_deg))
        if len(_PREPARED) >= _CACHE_MAX:
            _PREPARED.clear()
        _PREPARED[key] = hit  # the entry holds scene and settings: their ids stay unique
    solid, table, has_table, o, steps, w0, q0, eff_joint, eff_local, via_joint, via_local, reach, \
        capacity = hit[2]  # fmt: skip
    az, el, rad = plan.h  # eq. 17
    a, b = az * _RAD, el * _RAD
    via = np.array(
        (
            o[0] + rad * math.cos(b) * math.sin(a),
            o[1] + rad * math.sin(b),
            o[2] - rad * math.cos(b) * math.cos(a),
        )
    )
    r = plan.r
    wr = w0 if r is None else np.array((r[0] * _RAD, r[1] * _RAD, r[2] * _RAD))
    commands, postures = _workspace(settings.hand_model)
    endings, contacts, path_q, path_phase, path_rot = execute_plan(
        q0, via, o, float(plan.v), wr, w0, bool(auto_palm), eff_joint, eff_local, via_joint,
        via_local, steps, solid, table, has_table, capacity, float(palm_threshold),
        commands, postures,
    )  # fmt: skip
    return Movement(*endings[0].item(), contacts, path_q, path_phase, path_rot), via, reach


def _no_touch_reason(
    via_reached: bool, via_res: float, far: float, reach: float, dist: float
) -> str:
    if not via_reached:
        why = f"the via point was not reached (residual {via_res:.0f} units"
        if far > reach:
            why += f"; it lies {far:.0f} units from the shoulder, beyond the arm's reach"
            why += f" of {reach:.0f}"
        why += ")"
    else:
        why = "the via point was reached"
    return (
        f"the approach ended without touching the object ({why}; the effector stopped "
        f"{dist:.0f} units from the object's centre)"
    )


def trial_record(
    plan: MotorPlan, res: Movement, via: np.ndarray, reach: float, hand: str = "ours"
) -> Trial:
    """MG step 7: the `Trial` record of a movement."""
    c = res.contacts
    names = CONTACT_NAMES
    seg, pts, nrm, dirs, gaps = c["segment"], c["point"], c["normal"], c["direction"], c["gap"]
    contacts = tuple(
        Contact(names[seg[k]], pts[k], nrm[k], dirs[k], float(gaps[k])) for k in range(len(seg))
    )
    collided = ()
    if res.n_table_hits:
        collided = tuple(SEGMENT_NAMES[i] for i in np.flatnonzero(res.table_hit))
    via_res = float(res.via_residual)
    if res.why == WHY_NO_TOUCH:
        far = float(np.linalg.norm(via - SHOULDER))
        reason = _no_touch_reason(
            bool(res.via_reached), via_res, far, reach, float(res.effector_distance)
        )
    else:
        reason = REASONS[res.why]
    return Trial(
        plan=plan,
        contacts=contacts,
        outcome=OUTCOMES[res.outcome],
        reason=reason,
        via_reached=bool(res.via_reached),
        via_residual=via_res,
        table_collision=bool(collided),
        collided_segments=collided,
        q_final=res.q_final,
        path_q=res.path_q,
        path_phase=res.path_phase,
        path_hand_rotation=res.path_hand_rotation,
        palm_center=res.palm_center,
        palm_normal=res.palm_normal,
        behind_palm=bool(res.behind_palm),
        hand=hand,
    )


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
    res, via, reach = movement(
        plan,
        scene,
        reach_target=reach_target,
        auto_palm=auto_palm,
        settings=settings,
        start_arm_deg=start_arm_deg,
    )
    return trial_record(plan, res, via, reach, settings.hand_model)
