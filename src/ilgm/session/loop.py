"""The simulation loop (Appendix 1; DESIGN D8) as a resumable state machine.

Training makes MAXBABBLE trials in all. An input condition (a dowel tilt, an SE4 grid node,
or the one scene) is drawn at random among the conditions (the paper: "the dowel orientation
was selected randomly"; SE4 "randomly encoding the place of the target") and kept for MAXREACH
reaches; each reach (one ``plan_reach``: v*, h*) gets MAXROTATE grasp attempts (one
``plan_rotation``: r* each). Without a Wrist Rotation layer each attempt is a fresh
``plan_reach`` (repeating a plan without r would repeat the same movement). N/A counts as 1.
After each trial the learner learns from its reward (Step 11).

Two switches of the original simulator act here (D17, docs/decisions.md "Profiles"):
``viaMiss = abort``: an attempt whose via point is not reached is aborted, its Hand Position
choice alone punished with VIA_MISS_FACTOR x rs_neg; it ends its reach, is not logged and does
not count toward MAXBABBLE (``via_aborts`` counts them). After MAX_VIA_ABORTS aborts in a row
the next attempt counts whatever its via point, so that every trial ends. ``contactRepeats =
N``: an attempt that touched the object is learned from N times (the session's first such
attempt once, as the simulator's ``babble_succ % 30`` branch does).

The loop's position is held in explicit counters (trial, condition, visit, reach, attempt
and the current reach's plan), so a checkpoint taken between any two trials holds all of it,
and ``step`` can be re-entered from a restored state: stop-and-resume equals straight through.
Files, progress and the like are callbacks (``Callback``); the loop does no I/O.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterable, Sequence
from dataclasses import asdict, replace
from typing import Any

import numpy as np
from threadpoolctl import threadpool_limits

from ilgm.config import SimulationConfig
from ilgm.experiments.conditions import Condition, make_learner, training_conditions
from ilgm.learn import Learner, Plan
from ilgm.motor import MotorPlan, MotorSettings
from ilgm.session.records import TrialRecord
from ilgm.trial import EvaluationParams, TrialEvaluation, run_trial

__all__ = [
    "STREAMS",
    "Callback",
    "TestLoop",
    "TrainingLoop",
    "aborted",
    "condition_trial",
    "make_streams",
]

# Child streams of SeedSequence(seed), by spawn key: a new stream gets a new key, so adding one
# never shifts the others (as Nengo derives every object's seed from the network's).
STREAMS: dict[str, int] = {"learner": 0, "conditions": 1, "test": 2}

# viaMiss = abort (Object3d.chmod, REACH1FAIL: Motor.reinforceOff(negReinforcement * 10)).
VIA_MISS_FACTOR = 10.0
# Aborted attempts in a row after which the next attempt counts whatever its via point (ours:
# the simulator had no bound; with random plans it misses 2-3% of via points, so 50 in a row
# means a config whose via points cannot be reached).
MAX_VIA_ABORTS = 50


def make_streams(seed: int, names: Iterable[str] = ("learner", "conditions")) -> dict[str, Any]:
    """Generators for the named child streams of ``SeedSequence(seed)``; identical to
    ``SeedSequence(seed).spawn(n)[STREAMS[name]]``."""
    return {
        name: np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(k,))))
        for name, k in ((n, STREAMS[n]) for n in names)
    }


class Callback:
    """Hooks the loop calls; override the ones you need. A ``KeyboardInterrupt`` raised by a
    hook asks the loop to stop at the current trial boundary (with a checkpoint) instead of
    unwinding it, so a hook can stop a run cleanly."""

    def on_start(self, loop: TrainingLoop | TestLoop) -> None:
        """Before the first trial of this session (also on resume)."""

    def on_trial(self, record: TrialRecord) -> None:
        """After each trial, once the learner has learned from it."""

    def on_checkpoint(self, loop: TrainingLoop, reason: str) -> None:
        """At a checkpoint boundary: ``reason`` "periodic", "interrupted", "until" or
        "complete". ``loop.state_dict()`` and ``loop.learner`` are the state to save."""

    def on_end(self, loop: TrainingLoop | TestLoop) -> None:
        """After the last trial of this session and its checkpoint."""


def _plan_from_dict(d: dict[str, Any]) -> Plan:
    d = dict(d)
    d["h"] = tuple(d["h"])
    d["r"] = None if d["r"] is None else tuple(d["r"])
    return Plan(**d)


def _restore_reach(learner: Learner, A: np.ndarray, plan: Plan) -> None:
    """Put ``learner`` back inside a reach after ``set_state``, as ``plan_reach`` left it."""
    learner.restore_reach(A, plan)


def condition_trial(
    plan: MotorPlan,
    cond: Condition,
    config: SimulationConfig,
    params: EvaluationParams,
    settings: MotorSettings,
) -> TrialEvaluation:
    """One trial of ``plan`` in an input condition, as the config sets it up (its reach
    target, the automatic palm, the condition's start posture)."""
    return run_trial(
        plan,
        cond.scene,
        reach_target=config.Reach2Target,
        auto_palm=bool(config.autoPalm),
        params=params,
        settings=settings,
        start_arm_deg=cond.start_arm_deg,
    )


def aborted(evaluation: TrialEvaluation, rs_neg: float) -> TrialEvaluation:
    """A test trial whose via point was not reached, as the simulator scored it with viaMiss =
    abort: no grasp (its PDF test stops at the via point: Object3d's "Cannot reach 1st via
    point"), whatever the movement went on to touch."""
    return replace(
        evaluation,
        reward=float(rs_neg),
        success=False,
        grasp_class="none",
        n_digits=0,
        lockman=False,
    )


def blas_on_one_thread():
    """BLAS limited to one thread while trials run: a threaded BLAS sums matrix-vector
    products in an order that depends on its thread count, which changes the last bits of
    the layers' net inputs and, trials later, the run. With one thread a seed gives the same
    run on any machine and under any parallel engine (and the small products are faster)."""
    return threadpool_limits(limits=1)


# Ctrl-C, what a scheduler sends, the terminal closed (as ilgm.signals.STOP_SIGNALS, issue 25)
STOP_SIGNALS = tuple(
    getattr(signal, n) for n in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, n)
)


class _StopFlag:
    """SIGINT (Ctrl-C) and SIGTERM (a cluster scheduler's stop, ``kill``) during the loop
    become a request to stop at the next trial boundary with a checkpoint (a trial stopped
    inside ``learn`` would leave half-updated weights). The handler only records: it never
    raises, so a second or third signal, even one that arrives while the checkpoint is being
    written, waits for that commit instead of cutting it short (a log part half written and
    a checkpoint past it would leave a folder that cannot resume). The stop is one trial away
    (a fraction of a millisecond); SIGKILL remains for a process that must die now, and the
    folder survives that too (it resumes from the last checkpoint)."""

    def __init__(self) -> None:
        self.requested = False
        self.signum: int | None = None  # the first signal that asked for the stop
        self._previous: dict[int, Any] = {}

    def _handler(self, signum, frame) -> None:
        if self.signum is None:
            self.signum = signum
        self.requested = True

    def __enter__(self) -> _StopFlag:
        # Signal handlers can only be set in the main thread; elsewhere signals do not reach us.
        if threading.current_thread() is threading.main_thread():
            for sig in STOP_SIGNALS:
                self._previous[sig] = signal.signal(sig, self._handler)
        return self

    def __exit__(self, *exc) -> None:
        while self._previous:
            sig, previous = self._previous.popitem()
            signal.signal(sig, previous)


class _Dispatcher:
    def __init__(self, callbacks: Sequence[Callback], flag: _StopFlag) -> None:
        self.callbacks = list(callbacks)
        self.flag = flag

    def __call__(self, hook: str, *args: Any) -> None:
        for cb in self.callbacks:
            try:
                getattr(cb, hook)(*args)
            except KeyboardInterrupt:
                self.flag.requested = True
                if hook == "on_checkpoint":
                    # A writer cut short: the hooks after it (the checkpoint) must not commit
                    # a state the files before it do not hold. The stop's own checkpoint
                    # event writes them all again.
                    return
                # Elsewhere every hook still sees the event, so the log and the checkpoint
                # agree.


class TrainingLoop:
    """The training session's algorithm: ``step`` makes one trial; ``run`` makes trials until
    MAXBABBLE (or ``until``), calling the callbacks. ``state_dict``/``load_state_dict`` hold
    its position, the RNG states and (with ``learner.get_state()``) everything to resume."""

    phase = "train"

    def __init__(
        self,
        config: SimulationConfig,
        *,
        conditions: Sequence[Condition] | None = None,
        learner: Learner | None = None,
    ) -> None:
        self.config = config
        self.conditions = list(training_conditions(config) if conditions is None else conditions)
        if not self.conditions:
            raise ValueError("a session needs at least one input condition")
        self.learner = make_learner(config) if learner is None else learner
        self.rngs = make_streams(config.seed)
        self.total = int(config.MAXBABBLE)
        self.max_reach = config.max_reach
        self.max_rotate = config.max_rotate
        self._params = EvaluationParams.from_config(config)
        self._settings = MotorSettings.from_config(config)
        self._has_r = self.learner.has_wrist_rotation
        self._via_abort = config.viaMiss == "abort"
        self._contact_repeats = int(config.contactRepeats)
        # hpUpdate = reach: H learns once a reach is over, from its attempts' largest reward
        self._hp_per_reach = config.hpUpdate == "reach"
        self.reach_best: float | None = None
        self.stop_reason: str | None = None
        self.stop_signal: int | None = None  # the signal that stopped the last run, if one
        # Position: trials done; the current condition (-1: none yet) and its presentation
        # number; reaches begun in it; attempts done in the current reach; that reach's plan.
        self.trial = 0
        self.condition = -1
        self.visit = -1
        self.reach = 0
        self.attempt = 0
        self.reach_plan: Plan | None = None
        # Attempts aborted at their via point (viaMiss = abort); attempts that touched the
        # object so far (contactRepeats).
        self.via_aborts = 0
        self.contact_attempts = 0

    @property
    def done(self) -> bool:
        return self.trial >= self.total

    # -- the algorithm ---------------------------------------------------------------------

    def step(self) -> TrialRecord:
        """One trial (Appendix 1 Steps 1-7) and the loop counters' advance (with viaMiss =
        abort, after the attempts aborted before it)."""
        if self.done:
            raise RuntimeError(f"the session is complete ({self.total} trials)")
        aborted = 0
        while True:
            cond, plan, evaluation = self._attempt()
            if self._via_abort and not evaluation.trial.via_reached and aborted < MAX_VIA_ABORTS:
                # The simulator's REACH1FAIL: H alone punished, the reach over, not counted.
                self._end_reach()
                self.learner.learn_hand_position(VIA_MISS_FACTOR * self.config.negReinforcement)
                self.via_aborts += 1
                aborted += 1
                self.attempt = self.max_rotate
                continue
            break
        repeats = 1
        if evaluation.trial.outcome == "contact":
            self.contact_attempts += 1
            if self.contact_attempts > 1:
                repeats = self._contact_repeats
        self.learner.learn(evaluation.reward, repeats=repeats)
        if self._hp_per_reach:
            rs = float(evaluation.reward)
            self.reach_best = rs if self.reach_best is None else max(self.reach_best, rs)
            if self.attempt + 1 >= self.max_rotate:
                self._end_reach()
        record = TrialRecord(
            trial=self.trial,
            phase=self.phase,
            condition_index=self.condition,
            condition=cond,
            visit=self.visit,
            reach=self.reach - 1,
            attempt=self.attempt,
            plan=plan,
            evaluation=evaluation,
            aborted_before=aborted,
        )
        self.attempt += 1
        self.trial += 1
        return record

    def _end_reach(self) -> None:
        """hpUpdate = reach: the reach is over; its largest reward teaches H once."""
        if self._hp_per_reach and self.reach_best is not None:
            self.learner.learn_reach_hand_position(self.reach_best)
        self.reach_best = None

    def _attempt(self):
        """Choose the condition and the plan of the next attempt (Steps 1-8) and execute it."""
        rng = self.rngs["learner"]
        if self.condition < 0 or (self.attempt >= self.max_rotate and self.reach >= self.max_reach):
            # Step 1: the next input condition, at random (D8).
            self.condition = int(self.rngs["conditions"].integers(len(self.conditions)))
            self.visit += 1
            self.reach = 0
            self.attempt = self.max_rotate  # so that a reach begins below
        cond = self.conditions[self.condition]
        if self.attempt >= self.max_rotate:
            self.reach += 1
            self.attempt = 0
            if self._has_r:
                self.reach_plan = self.learner.plan_reach(cond.affordance, rng)
        if self._has_r:
            plan = self.learner.plan_rotation(rng)
        else:
            plan = self.learner.plan_reach(cond.affordance, rng)
        evaluation = condition_trial(
            MotorPlan(plan.v, plan.h, plan.r), cond, self.config, self._params, self._settings
        )
        return cond, plan, evaluation

    def run(
        self,
        callbacks: Sequence[Callback] = (),
        *,
        until: int | None = None,
        checkpoint_every: int | None = None,
    ) -> str:
        """Trials until MAXBABBLE, or until ``until`` trials are done, or Ctrl-C (or a
        callback's KeyboardInterrupt); a checkpoint event every ``checkpoint_every`` trials
        (default weightSave) and at the end. Returns the stop reason: "complete",
        "interrupted" or "until"."""
        stop_at = self.total if until is None else min(int(until), self.total)
        every = int(checkpoint_every or self.config.weightSave)
        if every < 1:
            raise ValueError(f"checkpoint_every must be >= 1, got {every}")
        self.stop_reason = None  # running: a snapshot's state is the same resumed or not
        with _StopFlag() as flag, blas_on_one_thread():
            emit = _Dispatcher(callbacks, flag)
            emit("on_start", self)
            while self.trial < stop_at and not flag.requested:
                record = self.step()
                emit("on_trial", record)
                if self.trial % every == 0 and self.trial < stop_at and not flag.requested:
                    emit("on_checkpoint", self, "periodic")
            if self.done:
                self.stop_reason = "complete"
            elif flag.requested:
                self.stop_reason = "interrupted"
            else:
                self.stop_reason = "until"
            emit("on_checkpoint", self, self.stop_reason)
            emit("on_end", self)
            self.stop_signal = flag.signum
        return self.stop_reason

    # -- state -----------------------------------------------------------------------------

    def state_dict(self) -> dict[str, Any]:
        """The loop's position and RNG states as plain JSON-able data (weights apart)."""
        mid_reach = self._has_r and self.condition >= 0 and self.attempt < self.max_rotate
        return {
            "format": 1,
            "trial": self.trial,
            "total": self.total,
            "seed": int(self.config.seed),
            "condition": self.condition,
            "visit": self.visit,
            "reach": self.reach,
            "attempt": self.attempt,
            "reach_plan": asdict(self.reach_plan) if mid_reach else None,
            "rng": {name: g.bit_generator.state for name, g in self.rngs.items()},
            "conditions": [c.label for c in self.conditions],
            "stop_reason": self.stop_reason,
            "via_aborts": self.via_aborts,
            "contact_attempts": self.contact_attempts,
            "reach_best": self.reach_best,
        }

    def load_state_dict(self, state: dict[str, Any], weights: dict[str, np.ndarray]) -> None:
        """Restore a ``state_dict`` and the learner's weights (as ``learner.get_state()``)."""
        labels = [c.label for c in self.conditions]
        if state["conditions"] != labels:
            raise ValueError(
                f"the checkpoint's conditions {state['conditions']} differ from this config's "
                f"{labels}"
            )
        if int(state["seed"]) != int(self.config.seed):
            raise ValueError(f"the checkpoint's seed {state['seed']} differs from the config's")
        if not 0 <= int(state["trial"]) <= self.total:
            raise ValueError(f"checkpoint trial {state['trial']} is outside 0..{self.total}")
        self.learner.set_state(weights)
        for name, g in self.rngs.items():
            g.bit_generator.state = state["rng"][name]
        self.trial = int(state["trial"])
        self.condition = int(state["condition"])
        self.visit = int(state["visit"])
        self.reach = int(state["reach"])
        self.attempt = int(state["attempt"])
        self.stop_reason = state.get("stop_reason")
        self.via_aborts = int(state.get("via_aborts", 0))
        self.contact_attempts = int(state.get("contact_attempts", 0))
        best = state.get("reach_best")
        self.reach_best = None if best is None else float(best)
        self.reach_plan = None
        if state["reach_plan"] is not None:
            self.reach_plan = _plan_from_dict(state["reach_plan"])
            with blas_on_one_thread():  # as in the loop: the same bits resumed or not
                _restore_reach(
                    self.learner, self.conditions[self.condition].affordance, self.reach_plan
                )


class TestLoop:
    """Testing a trained learner: ``n`` full plans in testing mode (distributions alone, D7),
    no learning; condition ``i`` is ``conditions[i % len(conditions)]``."""

    phase = "test"
    __test__ = False  # not a pytest test class, whatever its name

    def __init__(
        self,
        config: SimulationConfig,
        learner: Learner,
        conditions: Sequence[tuple[int, Condition]],
        n: int,
        seed: int,
    ) -> None:
        if n < 1:
            raise ValueError(f"a test needs at least one trial, got {n}")
        if not conditions:
            raise ValueError("a test needs at least one condition")
        self.config = config
        self.learner = learner
        self.conditions = list(conditions)  # (index in the training conditions or -1, condition)
        self.total = int(n)
        self.trial = 0
        self.rng = make_streams(seed, ("test",))["test"]
        self._params = EvaluationParams.from_config(config)
        self._settings = MotorSettings.from_config(config)
        self._via_abort = config.viaMiss == "abort"

    def step(self) -> TrialRecord:
        index, cond = self.conditions[self.trial % len(self.conditions)]
        plan = self.learner.plan(cond.affordance, self.rng, testing=True)
        evaluation = condition_trial(
            MotorPlan(plan.v, plan.h, plan.r), cond, self.config, self._params, self._settings
        )
        if self._via_abort and not evaluation.trial.via_reached:
            evaluation = aborted(evaluation, self.config.negReinforcement)
        record = TrialRecord(
            trial=self.trial,
            phase=self.phase,
            condition_index=index,
            condition=cond,
            visit=self.trial,
            reach=0,
            attempt=0,
            plan=plan,
            evaluation=evaluation,
        )
        self.trial += 1
        return record

    def run(self, callbacks: Sequence[Callback] = ()) -> bool:
        """All ``n`` trials; False when stopped early by Ctrl-C or a callback."""
        with _StopFlag() as flag, blas_on_one_thread():
            emit = _Dispatcher(callbacks, flag)
            emit("on_start", self)
            while self.trial < self.total and not flag.requested:
                emit("on_trial", self.step())
            emit("on_end", self)
        return self.trial >= self.total
