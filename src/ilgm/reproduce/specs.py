"""What a reproduction runs: budgets, runs (a training and its tests) and their names.

A ``RunSpec`` is plain, picklable data, so that a worker process can execute it alone; the
experiment modules make them (``runs(budget, seed)``), ``runner`` executes them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ilgm.config import load_config

__all__ = ["FULL", "QUICK", "TINY", "Budget", "RunSpec", "TestSpec"]


@dataclass(frozen=True)
class Budget:
    """Training and test budgets. ``scale`` multiplies each resource file's MAXBABBLE (1.0:
    the paper's Appendix 3 budgets), never below ``min_trials``; ``test_scale`` multiplies the
    larger test counts (200 per object, 100 per orientation, 64 on the vertical dowel), never
    below ``min_tests``. The small fixed tests (SE3a's 10 per orientation, SE4's 100 untrained
    locations and Fig. 12's nine twice) are kept whole: they are what the paper reports."""

    name: str = "full"
    scale: float = 1.0
    min_trials: int = 300
    test_scale: float = 1.0
    min_tests: int = 10

    def trials(self, maxbabble: int) -> int:
        if self.scale >= 1.0:
            return int(round(maxbabble * self.scale))
        return int(max(min(self.min_trials, maxbabble), round(maxbabble * self.scale)))

    def tests(self, n: int) -> int:
        if self.test_scale >= 1.0:
            return int(round(n * self.test_scale))
        return int(max(min(self.min_tests, n), round(n * self.test_scale)))

    def describe(self) -> str:
        if self.scale == 1.0 and self.test_scale == 1.0:
            return "the paper's budgets (MAXBABBLE of Appendix 3), full test counts"
        tests = (
            "full test counts"
            if self.test_scale == 1.0
            else f"the larger test counts x {self.test_scale:g} (at least {self.min_tests})"
        )
        return f"MAXBABBLE x {self.scale:g} (at least {self.min_trials} trials a run), {tests}"


FULL = Budget("full")
QUICK = Budget("quick", scale=0.1, min_trials=300)
# For CI: every run, test and figure, each as small as still makes sense (seconds, not minutes).
TINY = Budget("tiny", scale=0.005, min_trials=40, test_scale=0.1, min_tests=6)


@dataclass(frozen=True)
class TestSpec:
    """One test session of a run: ``n`` trials cycling through ``conditions`` (labels of the
    training conditions; None: all of them) or through off-grid SE4 ``locations`` ((PAR, MER)
    pairs). ``seed_offset`` distinguishes the test streams of one run (Fig. 12's two runs).
    ``weights``: None for the trained weights, "initial" for the untrained learner's (the
    random-plan baseline of "grasps are learned"). ``points``: world points (x, y, z) to test
    at instead, the affordance coded as the experiment codes it (``ilgm test --object-at``,
    ``experiments.conditions.conditions_at``)."""

    __test__ = False  # not a pytest test class

    name: str
    n: int
    conditions: tuple[str, ...] | None = None
    locations: tuple[tuple[float, float], ...] | None = None
    seed_offset: int = 0
    weights: str | None = None
    points: tuple[tuple[float, float, float], ...] | None = None


@dataclass(frozen=True)
class RunSpec:
    """One training run and its tests. ``key`` names the run within its experiment
    (``se1b_cube``); the folder is ``runs/<key>-seed<seed>``."""

    experiment: str  # se1a, se1b, se2a, se2b, se3a, se3b, se4
    key: str
    label: str  # for people: "SE1b, cube"
    config: str  # a shipped config name
    overrides: tuple[tuple[str, str], ...] = ()
    trials: int = 0
    seed: int = 0
    tests: tuple[TestSpec, ...] = field(default_factory=tuple)

    @property
    def folder(self) -> str:
        return f"{self.key}-seed{self.seed}"

    def test_seed(self, test: TestSpec) -> int:
        # Distinct, reproducible test streams: per run seed, per test of the run.
        index = self.tests.index(test)
        return 1000 * (self.seed + 1) + 10 * index + test.seed_offset

    def to_dict(self) -> dict:
        return {
            "experiment": self.experiment,
            "key": self.key,
            "label": self.label,
            "config": self.config,
            "overrides": dict(self.overrides),
            "trials": self.trials,
            "seed": self.seed,
            "folder": self.folder,
            "tests": [
                {
                    "name": t.name,
                    "n": t.n,
                    "conditions": t.conditions,
                    "locations": None if t.locations is None else [list(x) for x in t.locations],
                    "seed_offset": t.seed_offset,
                    "weights": t.weights,
                    "points": None if t.points is None else [list(x) for x in t.points],
                    "seed": self.test_seed(t),
                }
                for t in self.tests
            ],
        }


def spec_from_dict(d: dict) -> RunSpec:
    """The inverse of ``RunSpec.to_dict`` (run.json's "runs")."""
    tests = tuple(
        TestSpec(
            t["name"],
            int(t["n"]),
            None if t["conditions"] is None else tuple(t["conditions"]),
            None if t["locations"] is None else tuple(tuple(x) for x in t["locations"]),
            seed_offset=int(t.get("seed_offset", 0)),
            weights=t.get("weights"),
            points=None if t.get("points") is None else tuple(tuple(x) for x in t["points"]),
        )
        for t in d["tests"]
    )
    return RunSpec(
        d["experiment"],
        d["key"],
        d["label"],
        d["config"],
        tuple((str(k), str(v)) for k, v in d["overrides"].items()),
        int(d["trials"]),
        int(d["seed"]),
        tests,
    )


def paper_trials(config: str, overrides: tuple[tuple[str, str], ...] = ()) -> int:
    """The MAXBABBLE of a shipped config (the paper's budget, Appendix 3)."""
    return int(load_config(config, dict(overrides) or None).MAXBABBLE)
