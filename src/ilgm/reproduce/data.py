"""A finished run as the measurements see it: its config, its learner (final weights) and its
test logs joined with the extras (``runner.ExtrasCollector``), as plain numpy columns; and the
re-execution of a logged test trial (for renderings), which is deterministic."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np

from ilgm import session
from ilgm.experiments.conditions import Condition
from ilgm.motor import MotorPlan
from ilgm.reproduce.runner import off_grid_conditions
from ilgm.reproduce.specs import RunSpec
from ilgm.session.replay import run_plan
from ilgm.trial import TrialEvaluation

__all__ = ["RunData", "TestData", "reexecute"]


@dataclass
class TestData:
    """One test session's trials: every log column (``LOG_SCHEMA``) and every extra, each an
    array of length ``n`` (nulls as NaN or None)."""

    __test__ = False  # not a pytest test class

    name: str
    columns: dict[str, np.ndarray]

    @property
    def n(self) -> int:
        return len(next(iter(self.columns.values()))) if self.columns else 0

    def __getitem__(self, key: str) -> np.ndarray:
        return self.columns[key]

    def __contains__(self, key: str) -> bool:
        return key in self.columns

    def select(self, mask) -> TestData:
        m = np.asarray(mask)
        return TestData(self.name, {k: v[m] for k, v in self.columns.items()})

    @classmethod
    def from_columns(cls, name: str, columns: Mapping[str, object]) -> TestData:
        """From hand-made columns (tests, tools): lists become arrays."""
        return cls(name, {k: np.asarray(v) for k, v in columns.items()})


def _column(values: list) -> np.ndarray:
    if values and all(isinstance(v, bool) for v in values if v is not None) and None not in values:
        return np.asarray(values, dtype=bool)
    if all(v is None or isinstance(v, int | float) for v in values):
        return np.asarray([np.nan if v is None else v for v in values], dtype=float)
    return np.asarray(values, dtype=object)


def load_test(run_dir: Path, name: str, extras: Path | None) -> TestData:
    table = session.read_test_log(run_dir, name).to_pydict()
    cols = {k: _column(v) for k, v in table.items()}
    for k in ("condition", "outcome", "grasp_class", "contact_segments", "reason", "phase"):
        if k in cols:
            cols[k] = np.asarray(table[k], dtype=object)
    if extras is not None and extras.is_file():
        with np.load(extras) as f:
            for k in f.files:
                cols[k] = f[k]
    return TestData(name, cols)


@dataclass
class RunData:
    """A run of the reproduction: its spec, its folder, its test data (by test name)."""

    spec: RunSpec
    run_dir: Path
    tests: dict[str, TestData] = field(default_factory=dict)
    ok: bool = True
    error: str | None = None
    train_s: float = float("nan")
    test_s: float = float("nan")
    train_success: float = float("nan")

    @cached_property
    def run(self) -> session.Run:
        return session.load_run(self.run_dir)

    @property
    def config(self):
        return self.run.config

    @classmethod
    def load(cls, spec: RunSpec, run_dir: Path, extras_dir: Path, **info) -> RunData:
        data = cls(spec, run_dir, **info)
        if data.ok:
            for t in spec.tests:
                data.tests[t.name] = load_test(
                    run_dir, t.name, extras_dir / spec.folder / f"{t.name}.npz"
                )
        return data

    def condition(self, test: TestData, i: int) -> Condition:
        """The condition of test trial ``i`` (a training condition by label, or an off-grid
        SE4 location rebuilt from the logged PAR/MER)."""
        label = str(test["condition"][i])
        if label.startswith("x="):  # a world point (TestSpec.points, `ilgm test --object-at`)
            from ilgm.experiments.conditions import conditions_at

            xyz = tuple(float(part.split("=")[1]) for part in label.split()[:3])
            return conditions_at(self.config, [xyz])[0]
        if int(test["condition_index"][i]) < 0 and "loc_par" in test:
            p, m = float(test["loc_par"][i]), float(test["loc_mer"][i])
            return off_grid_conditions(self.config, [(p, m)])[0]
        ((_, cond),) = session.select_conditions(self.config, [label])
        return cond


def reexecute(run: RunData, test: TestData, i: int) -> tuple[TrialEvaluation, Condition]:
    """Execute test trial ``i`` again from its logged plan (v, h and r are the plan's values)
    for a rendering; execution and evaluation are deterministic, so this is the same trial."""
    cfg = run.config
    r = None
    if not np.isnan(float(test["r_bank"][i])):
        r = (float(test["r_bank"][i]), float(test["r_pitch"][i]), float(test["r_heading"][i]))
    plan = MotorPlan(
        float(test["v"][i]),
        (float(test["h_azimuth"][i]), float(test["h_elevation"][i]), float(test["h_radius"][i])),
        r,
    )
    cond = run.condition(test, i)
    return run_plan(cfg, plan, cond), cond
