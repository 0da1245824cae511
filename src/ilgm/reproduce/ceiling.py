"""The ceiling diagnostic (issue 14, item 4): a limit of the body and the criterion told apart
from a limit of the learner.

Per test condition of an experiment (SE4: the 100 untrained locations; SE3: the three dowel
tilts; otherwise the one scene):

- the **random-plan density**: the success share of plans drawn uniformly over the learner's
  units (the untrained learner in testing mode, so its choice rule and the profile's switches
  apply as in a test), with its Wilson 95% interval;
- whether **some plan succeeds** there (of those drawn): the share of conditions where the
  body and the criterion allow a grasp at all;
- for SE4, the **robust** plans: successful random plans that also succeed, unchanged, at every
  training node next to the test location (a learner that stores what worked at the nodes can
  only carry such a plan over);
- the **learned test success** at the condition, when trained runs are given.

A learner limited by the body shows learned success near what some plan allows; a learner that
learns nothing condition-specific shows learned success near the random density.

    ilgm ceiling EXPERIMENT [--plans N] [--profile P] [--set TAG=VALUE ...] [--runs DIR ...]
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ilgm.analysis.intervals import wilson
from ilgm.config import SimulationConfig, load_config
from ilgm.experiments.conditions import Condition, make_learner, training_conditions
from ilgm.motor import MotorPlan, MotorSettings
from ilgm.reproduce.ceiling_scope import CEILING_EXPERIMENTS, DEFAULT_PLANS, MAIN_TEST
from ilgm.trial import EvaluationParams

__all__ = [
    "CEILING_EXPERIMENTS",
    "MAIN_TEST",
    "Ceiling",
    "ConditionCeiling",
    "ceiling",
    "ceiling_conditions",
    "learned_from_tests",
]

# Random plans per condition in a reproduction, by budget.
REPRODUCE_PLANS: dict[str, int] = {"full": 200, "quick": 50, "tiny": 2}


@dataclass(frozen=True)
class ConditionCeiling:
    """One condition: ``successes`` of ``plans`` random plans; ``robust`` (SE4) of those
    successes, the plans that also succeed at every neighbouring training node (of
    ``neighbours``); ``learned`` = (successes, trials) of the trained runs' tests there."""

    label: str
    plans: int
    successes: int
    robust: int | None = None
    neighbours: int | None = None
    learned: tuple[int, int] | None = None

    @property
    def density(self) -> float:
        return self.successes / self.plans if self.plans else math.nan

    @property
    def learned_rate(self) -> float | None:
        if self.learned is None or not self.learned[1]:
            return None
        return self.learned[0] / self.learned[1]

    def to_dict(self) -> dict[str, Any]:
        ci = wilson(self.successes, self.plans)
        d: dict[str, Any] = {
            "label": self.label,
            "plans": self.plans,
            "successes": self.successes,
            "density": self.density,
            "density_ci95": None if ci is None else list(ci),
        }
        if self.robust is not None:
            d.update(robust=self.robust, neighbours=self.neighbours)
        if self.learned is not None:
            lci = wilson(*self.learned)
            d.update(
                learned_successes=self.learned[0],
                learned_trials=self.learned[1],
                learned=self.learned_rate,
                learned_ci95=None if lci is None else list(lci),
            )
        return d


@dataclass
class Ceiling:
    """The diagnostic for one experiment and profile (see the module docstring)."""

    experiment: str
    profile: str
    plans: int
    seed: int
    conditions: list[ConditionCeiling] = field(default_factory=list)

    def _pooled(self, k: float, n: float) -> dict[str, Any]:
        ci = wilson(k, n)
        return {
            "k": k,
            "n": n,
            "value": k / n if n else None,
            "ci95": None if ci is None else list(ci),
        }

    def summary(self) -> dict[str, Any]:
        """Pooled over the conditions: the random density, the share of conditions where some
        plan succeeds (and, SE4, some robust plan), the learned success."""
        c = self.conditions
        out = {
            "random_density": self._pooled(sum(x.successes for x in c), sum(x.plans for x in c)),
            "some_plan": self._pooled(sum(x.successes > 0 for x in c), len(c)),
        }
        if any(x.robust is not None for x in c):
            out["some_robust_plan"] = self._pooled(sum(bool(x.robust) for x in c), len(c))
        learned = [x.learned for x in c if x.learned is not None]
        if learned:
            out["learned"] = self._pooled(sum(k for k, _ in learned), sum(n for _, n in learned))
            out["learned_conditions"] = self._pooled(sum(k > 0 for k, _ in learned), len(learned))
        return out

    def to_dict(self) -> dict[str, Any]:
        return {
            "experiment": self.experiment,
            "profile": self.profile,
            "plans_per_condition": self.plans,
            "seed": self.seed,
            "summary": self.summary(),
            "conditions": [x.to_dict() for x in self.conditions],
        }

    def lines(self) -> list[str]:
        """The diagnostic as a few lines of text (the CLI's output)."""
        s = self.summary()

        pct = format_share
        out = [
            f"{self.experiment} ({self.profile} profile), {self.plans} random plans per condition, "
            f"{len(self.conditions)} condition(s):",
            f"  random-plan density        {pct(s['random_density'])}",
            f"  conditions with a success  {pct(s['some_plan'])}",
        ]
        if "some_robust_plan" in s:
            out.append(
                f"  ... with a plan that also succeeds at every neighbouring training node "
                f"{pct(s['some_robust_plan'])}"
            )
        if "learned" in s:
            out.append(f"  learned test success       {pct(s['learned'])}")
            out.append(f"  conditions learned         {pct(s['learned_conditions'])}")
        if 1 < len(self.conditions) <= 12:
            for x in self.conditions:
                extra = "" if x.learned_rate is None else f", learned {x.learned_rate:.3f}"
                counts = f"({x.successes}/{x.plans})"
                out.append(f"    {x.label}: random {x.density:.3f} {counts}{extra}")
        return out


def format_share(p: Mapping[str, Any] | None) -> str:
    """A pooled share of ``Ceiling.summary`` as "12.5% [10.1, 15.2] (25/200)"."""
    if not p or p.get("value") is None:
        return "-"
    lo, hi = p["ci95"] or (math.nan, math.nan)
    return f"{100 * p['value']:.1f}% [{100 * lo:.1f}, {100 * hi:.1f}] ({p['k']:g}/{p['n']:g})"


def _config(experiment: str, overrides: Mapping[str, str] | None) -> SimulationConfig:
    if experiment not in CEILING_EXPERIMENTS:
        raise ValueError(
            f"unknown experiment {experiment!r} (known: {', '.join(CEILING_EXPERIMENTS)})"
        )
    return load_config(
        CEILING_EXPERIMENTS[experiment], dict(overrides or {}), override_source="--set"
    )


def ceiling_conditions(config: SimulationConfig) -> list[Condition]:
    """The test conditions of an experiment as the reproduction tests it: SE4's untrained
    locations (the grid shifted by half a step), else the training conditions."""
    if config.affordance == "location":
        from ilgm.reproduce.runner import off_grid_conditions
        from ilgm.reproduce.se4 import untrained_locations

        return off_grid_conditions(config, untrained_locations(config))
    return training_conditions(config)


def _neighbours(config: SimulationConfig, cond: Condition, nodes: dict) -> list[Condition]:
    """The training nodes next to an SE4 test location: the corners of its grid square (one
    or two past the grid's edges)."""
    from ilgm.reproduce.se4 import grid_steps

    dp, dm = grid_steps(config)
    p, m = cond.location
    out = []
    for sp in (-0.5, 0.5):
        for sm in (-0.5, 0.5):
            key = (round(p + sp * dp, 6), round(m + sm * dm, 6))
            if key in nodes:
                out.append(nodes[key])
    return out


def trial_as_tested(config, plan, cond, params, settings):
    """The trial of ``plan`` in ``cond`` as a test runs it, and whether the test scores it a
    success (a missed via point is a failure with viaMiss = abort, as in ``TestLoop``)."""
    from ilgm.session.loop import condition_trial

    ev = condition_trial(MotorPlan(plan.v, plan.h, plan.r), cond, config, params, settings)
    aborted = config.viaMiss == "abort" and not ev.trial.via_reached
    return ev, bool(ev.success) and not aborted


def _success(config, plan, cond, params, settings) -> bool:
    return trial_as_tested(config, plan, cond, params, settings)[1]


def ceiling(
    experiment: str,
    *,
    plans: int = DEFAULT_PLANS,
    overrides: Mapping[str, str] | None = None,
    config: SimulationConfig | None = None,
    seed: int = 0,
    learned: Mapping[str, tuple[int, int]] | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> Ceiling:
    """The diagnostic for ``experiment`` with ``plans`` random plans per condition under the
    config's profile and ``overrides``; ``learned``: condition label -> (successes, trials) of
    trained runs (``learned_from_tests``, ``learned_from_runs``). ``config``: a resolved
    config to use instead of loading ``experiment``'s (a reproduction's run; ``experiment`` is
    then only its label)."""
    from ilgm import bounds
    from ilgm.session.loop import make_streams

    plans = bounds.count(plans, "plans")
    seed = bounds.seed(seed, "seed")
    if config is None:
        config = _config(experiment, overrides)
    conds = ceiling_conditions(config)
    if learned is not None:
        # Runs of another experiment were tested at their own conditions: none of this one's
        # would have a learned line, and the diagnostic would drop them silently. (A short
        # test may miss some conditions: that is not refused.)
        missing = [c.label for c in conds if c.label not in learned]
        if learned and len(missing) == len(conds):
            shown = ", ".join(missing[:3]) + (", ..." if len(missing) > 3 else "")
            raise bounds.BoundError(
                f"--runs: no learned success at any of {experiment}'s {len(conds)} "
                f"conditions ({shown}): runs of another experiment? "
                f"(theirs: {', '.join(sorted(learned)[:3])}{', ...' if len(learned) > 3 else ''})"
            )
    learner = make_learner(config)  # untrained: every layer uniform over its units
    rng = make_streams(seed, ("test",))["test"]
    params = EvaluationParams.from_config(config)
    settings = MotorSettings.from_config(config)
    nodes = {}
    if config.affordance == "location":
        nodes = {
            (round(c.location[0], 6), round(c.location[1], 6)): c
            for c in training_conditions(config)
        }
    result = Ceiling(experiment, str(config.profile), int(plans), int(seed))
    for i, cond in enumerate(conds):
        ok = 0
        robust = 0 if nodes else None
        near = _neighbours(config, cond, nodes) if nodes else []
        for _ in range(plans):
            plan = learner.plan(cond.affordance, rng, testing=True)
            if not _success(config, plan, cond, params, settings):
                continue
            ok += 1
            if nodes and all(_success(config, plan, c, params, settings) for c in near):
                robust += 1
        got = None if learned is None else learned.get(cond.label)
        result.conditions.append(
            ConditionCeiling(
                cond.label,
                int(plans),
                ok,
                robust,
                len(near) if nodes else None,
                None if got is None else (int(got[0]), int(got[1])),
            )
        )
        if progress is not None:
            progress(i + 1, len(conds))
    return result


def learned_from_tests(tests: Sequence[Any]) -> dict[str, tuple[int, int]]:
    """Condition label -> (successes, trials), pooled over test logs (``TestData`` or any
    mapping with ``condition`` and ``success`` columns)."""
    out: dict[str, list[int]] = {}
    for t in tests:
        labels = np.asarray(t["condition"], dtype=object)
        ok = np.asarray(t["success"], dtype=bool)
        for lab, s in zip(labels, ok, strict=True):
            k = out.setdefault(str(lab), [0, 0])
            k[0] += int(s)
            k[1] += 1
    return {lab: (k, n) for lab, (k, n) in out.items()}


def learned_from_runs(
    run_dirs: Sequence[str | os.PathLike[str]], trials_per_condition: int = 10
) -> dict[str, tuple[int, int]]:
    """Test each trained run at its experiment's test conditions (``trials_per_condition``
    each, testing mode, in memory: nothing is written to the run folders) and pool."""
    from ilgm.session import load_run
    from ilgm.session.loop import TestLoop

    tables = []
    for d in run_dirs:
        run = load_run(d)
        conds = ceiling_conditions(run.config)
        loop = TestLoop(
            run.config,
            run.learner,
            [(-1, c) for c in conds],
            trials_per_condition * len(conds),
            int(run.config.seed),
        )
        labels, ok = [], []
        for _ in range(loop.total):
            rec = loop.step()
            labels.append(rec.condition.label)
            ok.append(bool(rec.evaluation.success))
        tables.append({"condition": labels, "success": ok})
    return learned_from_tests(tables)


def reproduction_ceilings(
    keys: Sequence[str],
    data: Mapping[int, Mapping[str, Any]],
    seeds: Sequence[int],
    budget_name: str,
) -> list[Ceiling]:
    """The diagnostic for every run of a reproduction (``results._report``'s ``data``: seed
    -> run key -> ``RunData``): the first seed's config, the learned success pooled over the
    seeds' main tests (``MAIN_TEST``), ``REPRODUCE_PLANS[budget_name]`` plans a condition."""
    plans = REPRODUCE_PLANS.get(budget_name, DEFAULT_PLANS)
    out = []
    first = data[seeds[0]]
    for run_key, rd in first.items():
        if rd.spec.experiment not in keys or not rd.ok:
            continue
        test = MAIN_TEST.get(rd.spec.experiment, "test")
        tests = [
            data[s][run_key].tests[test]
            for s in seeds
            if run_key in data[s] and data[s][run_key].ok and test in data[s][run_key].tests
        ]
        out.append(
            ceiling(run_key, plans=plans, config=rd.config, learned=learned_from_tests(tests))
        )
    return out


def write(result: Ceiling, path: str | os.PathLike[str]) -> Path:
    """The diagnostic as JSON (atomically)."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(result.to_dict(), indent=1, allow_nan=False) + "\n")
    tmp.replace(path)
    return path
