"""One trial end to end, as data flowing one way (DESIGN, "The house"):

    plan -> execute (MG) -> contacts -> virtual palm (D10) -> grasp_error (ME) -> reward (eq. 5)

`run_trial` executes a plan and evaluates it: one compiled movement call (MG steps 1-7 with
the contact list, the force-bearing contacts and the virtual palm) and one compiled grasp
error. `evaluate_trial` evaluates an executed trial's record the same way. Neither knows of
learning: the session hands the reward to the learner.

With successModel = physics (issue 23) the success and the reward come from MuJoCo instead
(ilgm.physics_engine.judge: the grasp held by the hand through a squeeze, gravity, a lift and a
shake), the criterion's grasp error still computed and logged beside it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from ilgm.analysis.grasp_class import grasp_class, lockman_grasp
from ilgm.body.arm_hand import PALM_SEGMENTS, SEGMENT_INDEX
from ilgm.config.extras import config_needs_physics, require_physics
from ilgm.config.profiles import switch_choices
from ilgm.config.schema import PULLING_CONTACTS, pulling_contacts_for
from ilgm.motor import DEFAULT_SETTINGS, MotorPlan, MotorSettings, Trial
from ilgm.motor.contacts import CONTACT, virtual_palm
from ilgm.motor.execute import OUTCOME_CONTACT, movement, scene_geometry, trial_record
from ilgm.motor.trial import Contact
from ilgm.physics_engine.params import DEFAULT_PARAMS as DEFAULT_PHYSICS
from ilgm.physics_engine.params import FRICTION_MODELS, LiftParams
from ilgm.stability import GraspError
from ilgm.stability.grasp_error import (
    COST_MODELS,
    _check_scalar,
    solved_grasp_error,
    solved_simulator_cost,
)
from ilgm.stability.reward import REWARD_FORMS, _check_reward_params, stable_reward
from ilgm.world import Scene

if TYPE_CHECKING:  # mujoco is optional: the judge's module loads when a trial needs it
    from ilgm.physics_engine.judge import PhysicalOutcome


@dataclass(frozen=True)
class EvaluationParams:
    """The ME module's parameters (Appendix 3 eq. 29 and D1, D2)."""

    cost_threshold: float = 0.8  # costThreshold, E_threshold
    neg_reinforcement: float = -0.05  # negReinforcement, rs_neg
    palm_threshold: float = 150.0  # palmThreshold (D10)
    alpha: float = 0.5
    beta: float = 0.1  # costBeta's default (docs/decisions.md, "Stability and reward")
    f_min: float = 1.0
    length_scale: float | None = None  # None: the object's grasp radius (D2, docs/decisions.md)
    reward_form: str = "exp"  # switch rewardForm (k): "exp" eq. 5, "linear" 1.5 - E (simulator)
    # switch costModel (c): "eq4" (alpha, beta, length_scale above) or "simulator"
    # (ContactList.costNewton: TORW 1, torque over 100, slip_cost x the largest tan(d, N) > 1)
    cost_model: str = "eq4"
    slip_cost: float = 0.1  # slipCost of the simulator's cost (its resource file's value)
    # tag pullingContacts: contacts whose push leaves the object "apart" (D1) or "counted" in
    # the cost (the simulator's ContactList.newton); None: counted with cost_model simulator
    pulling_contacts: str | None = None
    # switch successModel (s): "criterion" (eq. 5 on E_min) or "physics" (ilgm.physics_engine.judge,
    # with these physical constants)
    success_model: str = "criterion"
    physics: LiftParams = DEFAULT_PHYSICS
    physics_test: str = "lift"  # switch physicsTest (u): what a physics success is (judge)

    @classmethod
    def from_config(cls, config) -> EvaluationParams:
        """The parameters of ``config``'s sessions. A physics success model without MuJoCo
        installed raises MissingExtra (a ConfigError) here, before any trial (issue 30)."""
        if config_needs_physics(config):
            require_physics("successModel = physics (the mujoco profile)")
        physics = DEFAULT_PHYSICS
        changed = dict(FRICTION_MODELS[config.physicsFrictionModel])
        if config.physicsFriction != physics.friction:
            changed["friction"] = config.physicsFriction
        if config.objectDensity != physics.object_density_kg_m3:
            changed["object_density_kg_m3"] = config.objectDensity
        if changed:
            physics = replace(physics, **changed)
        return cls(
            cost_threshold=config.costThreshold,
            neg_reinforcement=config.negReinforcement,
            palm_threshold=config.palmThreshold,
            alpha=config.costAlpha,
            beta=config.costBeta,
            reward_form=config.rewardForm,
            cost_model=config.costModel,
            pulling_contacts=config.pullingContacts,
            success_model=config.successModel,
            physics=physics,
            physics_test=config.physicsTest,
        )


@dataclass(frozen=True)
class TrialEvaluation:
    trial: Trial
    # The force-bearing contacts the ME module evaluates: the trial's contacts whose push
    # direction goes into the object (d . N > 0), plus the virtual palm when D10 adds it.
    contacts: tuple
    error: GraspError
    reward: float
    success: bool  # positive reward: a stable (or nearly stable) grasp
    grasp_class: str  # power / precision / lateral pinch / none (D14)
    n_digits: int
    lockman: bool  # Lockman et al.'s criterion (a stable grasp or a finger wrapped round)
    # Touches that bear no force: flexing would move the segment away from the object (the
    # back of a finger or of the hand against it), so it could only pull (D1).
    non_bearing: tuple = ()
    # successModel = physics: what MuJoCo made of the grasp (ilgm.physics_engine.judge); None with
    # the criterion
    physics: PhysicalOutcome | None = None


SUCCESS_MODELS = switch_choices("successModel")
PHYSICS_TESTS = switch_choices("physicsTest")


def bears_force(contact) -> bool:
    """A contact can push on the object only if its push direction goes into it: d . N > 0.
    One with d . N <= 0 (the back of a finger or of the hand against the object) would have
    to pull, which a touch cannot; eq. 4's slip term alone (beta per radian) charges it too
    little to keep it out of the force balance. See docs/decisions.md (D1)."""
    return float(np.dot(contact.direction, contact.normal)) > 0.0


_PARAMS: dict[tuple[int, int], tuple] = {}
# The forces of a list of fewer than two contacts (all nan), read-only as grasp_error's.
_NO_FORCES = (np.full(0, np.nan), np.full(1, np.nan))
for _f in _NO_FORCES:
    _f.flags.writeable = False
# ... and their records (immutable, so one of each serves every trial)
_NOT_EVALUABLE = tuple(GraspError.not_evaluable(f) for f in _NO_FORCES)


class _Checked:
    """EvaluationParams validated against a scene, as grasp_error and reward validate them."""

    __slots__ = (
        "alpha", "beta", "f_min", "cost_threshold", "rs_neg", "palm", "palm_ok", "scale", "form",
        "simulator_cost", "slip_cost", "every_contact", "physics",
    )  # fmt: skip

    def __init__(self, p: EvaluationParams, scene: Scene):
        self.alpha = _check_scalar("alpha", p.alpha, lo=0.0, lo_open=False, hi=1.0)
        self.beta = _check_scalar("beta", p.beta, lo=0.0, lo_open=False, hi=math.inf)
        self.f_min = _check_scalar("f_min", p.f_min, lo=0.0, lo_open=True, hi=math.inf)
        _check_reward_params(p.cost_threshold, p.neg_reinforcement)
        self.cost_threshold = float(p.cost_threshold)
        self.rs_neg = float(p.neg_reinforcement)
        t = p.palm_threshold
        self.palm_ok = bool(np.isfinite(t) and t >= 0)
        self.palm = float(t) if self.palm_ok else -1.0
        scale = p.length_scale if p.length_scale is not None else scene.object.grasp_radius
        self.scale = _check_scalar("length_scale", scale, lo=0.0, lo_open=True, hi=math.inf)
        if p.reward_form not in REWARD_FORMS:
            raise ValueError(
                f"reward_form must be one of {', '.join(REWARD_FORMS)}, got {p.reward_form!r}"
            )
        self.form = p.reward_form
        if p.cost_model not in COST_MODELS:
            raise ValueError(
                f"cost_model must be one of {', '.join(COST_MODELS)}, got {p.cost_model!r}"
            )
        self.simulator_cost = p.cost_model == "simulator"
        pulling = p.pulling_contacts
        if pulling is None:
            pulling = pulling_contacts_for(p.cost_model)
        if pulling not in PULLING_CONTACTS:
            raise ValueError(
                f"pulling_contacts must be one of {', '.join(PULLING_CONTACTS)}, got {pulling!r}"
            )
        self.every_contact = pulling == "counted"
        self.slip_cost = _check_scalar("slip_cost", p.slip_cost, lo=0.0, lo_open=False, hi=math.inf)
        if p.success_model not in SUCCESS_MODELS:
            raise ValueError(
                f"success_model must be one of {', '.join(SUCCESS_MODELS)}, got {p.success_model!r}"
            )
        if not isinstance(p.physics, LiftParams):
            raise ValueError(f"physics must be a LiftParams, got {p.physics!r}")
        if p.physics_test not in PHYSICS_TESTS:
            raise ValueError(
                f"physics_test must be one of {', '.join(PHYSICS_TESTS)}, got {p.physics_test!r}"
            )
        self.physics = p.success_model == "physics"


def _checked(p: EvaluationParams, scene: Scene) -> _Checked:
    """Cached per params and scene (both immutable)."""
    key = (id(p), id(scene))
    hit = _PARAMS.get(key)
    if hit is not None and hit[0] is p and hit[1] is scene:
        return hit[2]
    out = _Checked(p, scene)
    if len(_PARAMS) > 256:
        _PARAMS.clear()
    _PARAMS[key] = (p, scene, out)
    return out


def _palm_contact(joins, point, inward, distance, palm_normal) -> Contact | None:
    if not joins:
        return None
    return Contact("palm", point, inward, palm_normal.copy(), gap=float(distance), virtual=True)


def _evaluate(
    trial: Trial, contacts: tuple, non_bearing: tuple, arrays, scene: Scene, c: _Checked
) -> TrialEvaluation:
    """The grasp error (eq. 4) of the force-bearing contacts (arrays: their points, normals,
    directions) and the reward (eq. 5)."""
    m = len(contacts)
    if m < 2:
        err = _NOT_EVALUABLE[m]
    else:
        if c.simulator_cost:
            virtual = np.array([k.virtual for k in contacts], dtype=np.bool_)
            err = solved_simulator_cost(*arrays, virtual, scene.center, c.slip_cost, c.f_min)
        else:
            err = solved_grasp_error(*arrays, scene.center, c.alpha, c.beta, c.f_min, c.scale)
    # eq. 5 (D9), as ilgm.stability.reward: its checks once per params, not per trial
    collided = trial.table_collision
    rejected = trial.behind_palm  # palmModel virtual: the object's centre behind the palm
    if m < 2 or collided or rejected or not err.evaluable or not err.value <= c.cost_threshold:
        rs = c.rs_neg
    else:
        rs = stable_reward(err.value, c.form)
    success = rs > 0
    cls, n_digits = grasp_class(contacts, trial.path_hand_rotation[-1], success)
    return TrialEvaluation(
        trial,
        contacts,
        err,
        float(rs),
        bool(success),
        cls,
        n_digits,
        lockman_grasp(contacts, success) and not collided,
        non_bearing,
    )


def _in_physics(ev: TrialEvaluation, scene: Scene, p: EvaluationParams, c: _Checked):
    """successModel = physics: the success is the grasp lifted and shaken in MuJoCo, its
    reward eq. 5's shape on the physical quality (the slip over its limit) in place of E_min;
    rs_neg when dropped, and for a movement that hit the table (eq. 5's first case)."""
    from ilgm.physics_engine.judge import PhysicalOutcome, judge

    tr = ev.trial
    if tr.table_collision:
        out = PhysicalOutcome.not_simulated("table collision")
    else:
        normals = np.array([k.normal for k in tr.contacts if not k.virtual]).reshape(-1, 3)
        out = judge(tr.q_final, scene, normals, p.physics, hand=tr.hand, test=p.physics_test)
    success = out.success and not tr.behind_palm
    rs = stable_reward(out.quality, c.form) if success else c.rs_neg
    cls, n_digits = grasp_class(ev.contacts, tr.path_hand_rotation[-1], success)
    return replace(
        ev,
        reward=float(rs),
        success=bool(success),
        grasp_class=cls,
        n_digits=n_digits,
        lockman=lockman_grasp(ev.contacts, success) and not tr.table_collision,
        physics=out,
    )


def _arrays(contacts: tuple) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    if not contacts:
        z = np.zeros((0, 3))
        return z, z, z
    return (
        np.array([k.point for k in contacts]),
        np.array([k.normal for k in contacts]),
        np.array([k.direction for k in contacts]),
    )


def evaluate_trial(
    trial: Trial,
    scene: Scene,
    params: EvaluationParams | None = None,
    settings: MotorSettings = DEFAULT_SETTINGS,
) -> TrialEvaluation:
    """The movement evaluation (ME) of an executed trial: E_min, its terms and rs (`settings`:
    those it was executed with, for the palm's model)."""
    p = EvaluationParams() if params is None else params
    c = _checked(p, scene)
    every = c.every_contact  # pulling contacts counted too (the simulator's; run_trial)
    bearing = tuple(k for k in trial.contacts if every or bears_force(k))
    non_bearing = tuple(k for k in trial.contacts if not (every or bears_force(k)))
    contacts = bearing
    if trial.outcome == "contact":
        if not c.palm_ok:
            raise ValueError(f"palm_threshold must be >= 0, got {p.palm_threshold!r}")
        listed = np.zeros(len(trial.contacts), CONTACT)
        for r, k in enumerate(trial.contacts):
            listed[r]["segment"] = (
                PALM_SEGMENTS[0] if k.segment == "palm" else SEGMENT_INDEX[k.segment]
            )
            listed[r]["normal"] = k.normal
            listed[r]["direction"] = k.direction
            listed[r]["bears_force"] = bears_force(k)
        solid = scene_geometry(scene)[0][0]
        palm = _palm_contact(
            *virtual_palm(
                solid,
                listed,
                trial.palm_center,
                trial.palm_normal,
                c.palm,
                settings.palm_model != "virtual",
                settings.palm_distance == "throughCentre",
            ),
            trial.palm_normal,
        )
        if palm is not None:
            contacts = (palm, *bearing)
    ev = _evaluate(trial, contacts, non_bearing, _arrays(contacts), scene, c)
    return _in_physics(ev, scene, p, c) if c.physics else ev


def run_trial(
    plan: MotorPlan,
    scene: Scene,
    *,
    reach_target: str = "INDEX1",
    auto_palm: bool = False,
    params: EvaluationParams | None = None,
    settings: MotorSettings = DEFAULT_SETTINGS,
    start_arm_deg: tuple[float, float, float, float] | None = None,
) -> TrialEvaluation:
    """Execute a plan (MG) and evaluate it (ME)."""
    p = EvaluationParams() if params is None else params
    c = _checked(p, scene)
    res, via, reach = movement(
        plan,
        scene,
        reach_target=reach_target,
        auto_palm=auto_palm,
        settings=settings,
        start_arm_deg=start_arm_deg,
        palm_threshold=c.palm,
    )
    if res.outcome == OUTCOME_CONTACT and not c.palm_ok:
        raise ValueError(f"palm_threshold must be >= 0, got {p.palm_threshold!r}")
    trial = trial_record(plan, res, via, reach, settings.hand_model)
    listed = res.contacts
    contacts, non_bearing = trial.contacts, ()
    # D1: only contacts that push bear force; the others apart. The simulator's cost took
    # every contact of its list, pulling ones too (`ContactList.newton` sums each contact's
    # normal component, whatever its sign): pullingContacts = counted, the default with
    # costModel = simulator.
    if res.n_non_bearing and not c.every_contact:
        bears = listed["bears_force"]
        contacts = tuple(k for k, b in zip(trial.contacts, bears, strict=True) if b)
        non_bearing = tuple(k for k, b in zip(trial.contacts, bears, strict=True) if not b)
        listed = listed[bears]
    if res.has_virtual_palm:  # D10: the palm as a virtual finger, first
        palm = Contact(
            "palm",
            res.virtual_palm_point,
            res.virtual_palm_normal,
            trial.palm_normal.copy(),
            gap=float(res.virtual_palm_distance),
            virtual=True,
        )
        contacts = (palm, *contacts)
        row = (palm.point, palm.normal, palm.direction)
        if settings.palm_model == "virtual":
            # the simulator's palm: a free force along the palm normal, no torque, no slip
            row = (scene.center, palm.direction, palm.direction)
        arrays = tuple(
            np.concatenate((v[None, :], listed[name]))
            for v, name in zip(row, ("point", "normal", "direction"), strict=True)
        )
    elif len(contacts) >= 2:
        arrays = tuple(np.ascontiguousarray(listed[n]) for n in ("point", "normal", "direction"))
    else:
        arrays = None  # not evaluable: eq. 5 needs two contacts
    ev = _evaluate(trial, contacts, non_bearing, arrays, scene, c)
    return _in_physics(ev, scene, p, c) if c.physics else ev
