"""Testing a run's learner (``test``): the conditions chosen, the test log written under
``tests/`` with its ``.json``, and the table by location (``object_at``); ``TestSummary``.
"""

from __future__ import annotations

import os
import re
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ilgm import bounds
from ilgm.config import SimulationConfig
from ilgm.experiments.conditions import Condition, training_conditions
from ilgm.naming import arg
from ilgm.session.callbacks import (
    ProgressBar,
    config_digest,
    now_iso,
)
from ilgm.session.loop import Callback, TestLoop
from ilgm.session.reading import load_run
from ilgm.session.records import LogBuffer, TrialRecord
from ilgm.session.run_folder import (
    CHECKPOINT,
    TESTS_DIR,
    RunLock,
    SessionError,
    check_npz_stamp,
    load_checkpoint,
    run_identity,
    stamped,
    test_log_names,
    write_json_atomic,
    write_parquet_atomic,
    write_text_atomic,
)

DEFAULT_TEST_TRIALS = 100
INITIAL_WEIGHTS = "initial"  # test(weights=...): the untrained learner


@dataclass(frozen=True)
class TestSummary:
    """A test session's outcome; its log is ``log_path`` (phase "test")."""

    __test__ = False  # not a pytest test class

    run_dir: Path
    name: str
    log_path: Path
    trials: int
    successes: int
    complete: bool
    per_condition: dict[str, tuple[int, int]]  # label -> (successes, trials)
    # With object_at: one row per location (see ``location_rows``), and the table's file.
    locations: list[dict[str, Any]] | None = None
    locations_path: Path | None = None

    @property
    def success_rate(self) -> float:
        return self.successes / self.trials if self.trials else float("nan")


# -- testing ---------------------------------------------------------------------------------

_NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


def _norm(label: str) -> str:
    return " ".join(label.lower().replace(" =", "=").replace("= ", "=").split())


def select_conditions(
    config: SimulationConfig, conditions: str | Condition | Sequence[str | Condition] | None
) -> list[tuple[int, Condition]]:
    """(index in the training conditions, or -1, condition) for each wanted condition:
    None for all training conditions; labels ("tilt=90", "object", "PAR=0 MER=45") pick
    among them; Condition objects (e.g. off-grid SE4 locations) are taken as they are."""
    train_conds = training_conditions(config)
    if conditions is None:
        return list(enumerate(train_conds))
    if isinstance(conditions, str | Condition):
        conditions = [conditions]
    by_label = {_norm(c.label): (i, c) for i, c in enumerate(train_conds)}
    out = []
    for c in conditions:
        if isinstance(c, Condition):
            out.append((-1, c))
            continue
        hit = by_label.get(_norm(str(c)))
        if hit is None:
            known = ", ".join(repr(x.label) for x in train_conds[:12])
            more = f" and {len(train_conds) - 12} more" if len(train_conds) > 12 else ""
            raise SessionError(f"no condition {str(c)!r} in this run (known: {known}{more})")
        out.append(hit)
    if not out:
        raise SessionError("no conditions to test")
    return out


def _next_test_name(run_dir: Path) -> str:
    used = set(test_log_names(run_dir))
    i = 1
    while f"test-{i:03d}" in used:
        i += 1
    return f"test-{i:03d}"


class _Buffer(Callback):
    def __init__(self) -> None:
        self.buffer = LogBuffer()
        self.per_condition: dict[str, tuple[int, int]] = {}

    def on_trial(self, record: TrialRecord) -> None:
        self.buffer.append(record.row())
        s, n = self.per_condition.get(record.condition.label, (0, 0))
        self.per_condition[record.condition.label] = (s + bool(record.success), n + 1)


LOCATION_COLUMNS = (
    "location",
    "x",
    "y",
    "z",
    "par",
    "mer",
    "rad",
    "tilt",
    "trials",
    "successes",
    "success_rate",
    "ci95_lo",
    "ci95_hi",
)


def location_rows(
    conds: Sequence[Condition], per_condition: Mapping[str, tuple[int, int]]
) -> list[dict[str, Any]]:
    """The success per tested location: its world point, its PAR/MER/RAD from the shoulder,
    the dowel tilt (if any), trials, successes, the rate and its Wilson 95% interval."""
    from ilgm.analysis.intervals import wilson
    from ilgm.experiments.conditions import location_from_shoulder

    rows = []
    for c in conds:
        k, n = per_condition.get(c.label, (0, 0))
        x, y, z = (float(v) for v in c.scene.center)
        par, mer, rad = location_from_shoulder(c.scene.center)
        ci = wilson(k, n)
        rows.append(
            {
                "location": c.label,
                "x": x,
                "y": y,
                "z": z,
                "par": par,
                "mer": mer,
                "rad": rad,
                "tilt": c.tilt,
                "trials": n,
                "successes": k,
                "success_rate": k / n if n else None,
                "ci95_lo": None if ci is None else ci[0],
                "ci95_hi": None if ci is None else ci[1],
            }
        )
    return rows


def _write_locations(path: Path, rows: Sequence[Mapping[str, Any]]) -> None:
    import csv
    import io

    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(LOCATION_COLUMNS), lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: "" if r[k] is None else r[k] for k in LOCATION_COLUMNS})
    write_text_atomic(path, buf.getvalue())


def test(
    run_dir: str | os.PathLike[str],
    n: int = DEFAULT_TEST_TRIALS,
    conditions: str | Condition | Sequence[str | Condition] | None = None,
    *,
    name: str | None = None,
    seed: int | None = None,
    weights: str | os.PathLike[str] | None = None,
    object_at: Sequence[Sequence[float]] | None = None,
    callbacks: Sequence[Callback] = (),
    progress: bool = False,
    force: bool = False,
) -> TestSummary:
    """Test a trained run: ``n`` trials in testing mode (the learned distributions alone, no
    learning), cycling through ``conditions`` (default: the training conditions), logged as
    phase "test" into ``RUN/tests/<name>.parquet`` with a ``<name>.json`` beside it.

    ``seed``: the test stream's seed (default the run's, so a repeated test repeats);
    ``weights``: another weights file (e.g. ``weights/trial-00004500.npz``) instead of the
    final ones, or ``"initial"`` for the untrained learner's (its plans drawn uniformly over
    its units: the random-plan baseline); ``name``: default the next free ``test-NNN``.
    ``object_at``: world points (x, y, z) to test at instead of ``conditions``: the config's
    object there, its affordance coded as the run's experiment codes it
    (``experiments.conditions.conditions_at``); a table of the success per location is
    written beside the log (``<name>-locations.csv``, with Wilson 95% intervals) and returned
    in the summary's ``locations``.
    """
    # The bounds where the values enter (before the run is loaded, let alone a trial).
    try:
        n = bounds.count(n, "n (test trials)")
        seed = None if seed is None else bounds.seed(seed, "seed")
        if object_at is not None:
            object_at = [
                bounds.object_center(p, f"object_at[{i}]") for i, p in enumerate(object_at)
            ]
    except bounds.BoundError as e:
        raise SessionError(str(e)) from None
    for i, p in enumerate(object_at or ()):
        note = bounds.beyond_reach(p, f"object_at[{i}]")
        if note:  # allowed (a test of failure), but said: it reported 0 success silently
            warnings.warn(note, bounds.ReachWarning, stacklevel=2)
    run = load_run(run_dir)
    with RunLock(run.path):
        return _test(run, n, conditions, name, seed, weights, object_at, callbacks, progress, force)


def _test(run, n, conditions, name, seed, weights, object_at, callbacks, progress, force):
    weights_path = run.weights_path
    if weights is None and not run.complete:
        raise SessionError(
            f"{run.path}: the run is not complete ({run.trials_done} of "
            f"{run.config.MAXBABBLE} trials); "
            + arg(f"resume({str(run.path)!r})", f"`ilgm resume {run.path}`")
            + " finishes it, or test the weights it has with "
            + arg(f"weights={CHECKPOINT!r}", f"--weights {CHECKPOINT}")
        )
    if isinstance(weights, str) and weights == INITIAL_WEIGHTS:
        run.learner.reset_weights()  # the untrained learner: random plans over its units
        weights_path = None
    elif weights is not None:
        weights_path = Path(weights)
        if not weights_path.is_absolute() and not weights_path.exists():
            weights_path = run.path / weights_path
        identity = run_identity(run.meta)
        try:
            if weights_path.name == CHECKPOINT:
                run.learner.set_state(load_checkpoint(weights_path, identity)[1])
            else:
                hint = "give a weights file of this run (weights.npz, weights/trial-N.npz)"
                check_npz_stamp(weights_path, identity, "weights", hint)
                run.learner.load(weights_path)
        except SessionError:
            raise
        except FileNotFoundError:
            raise SessionError(f"{weights_path}: no such weights file") from None
        except Exception as e:  # BadZipFile, EOFError, shapes of another config, ...
            raise SessionError(
                f"{weights_path}: cannot load weights ({type(e).__name__}: {e}); give a "
                "weights file of this run (weights.npz, weights/trial-N.npz)"
            ) from None
    at: list[Condition] = []
    if object_at:
        from ilgm.experiments.conditions import conditions_at

        points = list(object_at)  # checked in test()
        try:
            at = conditions_at(run.config, points)
        except ValueError as e:  # e.g. no rest posture above a table there
            raise SessionError(f"cannot test at {points}: {e}") from None
        if conditions is None:
            conditions = list(at)
        else:
            given = [conditions] if isinstance(conditions, str | Condition) else conditions
            conditions = [*given, *at]
    chosen = select_conditions(run.config, conditions)
    name = name or _next_test_name(run.path)
    if not _NAME_RE.match(name):
        raise SessionError(f"test name {name!r}: use letters, digits, '_', '-', '.'")
    log_path = run.path / TESTS_DIR / f"{name}.parquet"
    if log_path.exists() and not force:
        raise SessionError(
            f"{log_path}: exists; choose another {arg('name (or force=True)', '--name')}"
        )
    test_seed = int(run.config.seed if seed is None else seed)
    loop = TestLoop(run.config, run.learner, chosen, n, test_seed)
    buf = _Buffer()
    cbs: list[Callback] = [buf]
    if progress:
        cbs.append(ProgressBar(desc=name))
    cbs.extend(callbacks)
    complete = loop.run(cbs)
    log_path.parent.mkdir(exist_ok=True)
    table = stamped(buf.buffer.table(), config_digest(run.config), run.meta.get("run_id"))
    write_parquet_atomic(log_path, table)
    successes = sum(s for s, _ in buf.per_condition.values())
    write_json_atomic(
        log_path.with_suffix(".json"),
        {
            "name": name,
            "trials": loop.trial,
            "requested": n,
            "complete": complete,
            "seed": test_seed,
            "stream": "test",
            "weights": INITIAL_WEIGHTS
            if weights_path is None
            else os.path.relpath(weights_path, run.path),
            "trained_trials": run.trials_done,
            "conditions": [c.label for _, c in chosen],
            "successes": successes,
            "created": now_iso(),
        },
    )
    rows = locations_path = None
    if at:
        rows = location_rows(at, buf.per_condition)
        locations_path = log_path.with_name(f"{name}-locations.csv")
        _write_locations(locations_path, rows)
    return TestSummary(
        run.path,
        name,
        log_path,
        loop.trial,
        successes,
        complete,
        dict(buf.per_condition),
        rows,
        locations_path,
    )


test.__test__ = False  # not a pytest test, whatever its name
