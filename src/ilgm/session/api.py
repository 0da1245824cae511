"""Training, resuming, testing and reading runs: the session's public functions.

Every function takes or makes a run folder (see ``ilgm.session.run_folder`` for its layout).
Setup validates everything (the config, the scenes, the learner, the folder) before it writes
anything, and removes what it created if writing fails, so a bad config leaves no folder.
"""

from __future__ import annotations

import json
import os
import platform
import re
import secrets
import shutil
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from importlib import metadata
from itertools import pairwise
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc

from ilgm import bounds
from ilgm.config import SimulationConfig, load_config
from ilgm.config.schema import NA
from ilgm.experiments.conditions import Condition, make_learner, training_conditions
from ilgm.learn import Learner
from ilgm.naming import arg
from ilgm.session.callbacks import (
    ProgressBar,
    SuccessCounter,
    config_digest,
    now_iso,
    standard_callbacks,
)
from ilgm.session.loop import STREAMS, Callback, TestLoop, TrainingLoop
from ilgm.session.records import LogBuffer, TrialRecord
from ilgm.session.run_folder import (
    CHECKPOINT,
    CONFIG,
    LOCK,
    META,
    TESTS_DIR,
    WEIGHTS,
    RunLock,
    SessionError,
    check_npz_stamp,
    check_provenance,
    check_run_folder,
    foreign_npz,
    is_run_folder,
    is_unstarted,
    iter_log,
    load_checkpoint,
    load_snapshot,
    log_end,
    partial_tests,
    read_meta,
    read_test_log,
    read_trial_log,
    remove_temporaries,
    run_identity,
    run_stamp,
    save_checkpoint,
    save_npz_atomic,
    snapshots,
    stamped,
    test_log_names,
    truncate_log,
    validate_log,
    write_json_atomic,
    write_parquet_atomic,
    write_text_atomic,
)

__all__ = [
    "Run",
    "RunInfo",
    "RunSummary",
    "TestSummary",
    "default_run_dir",
    "load_run",
    "resume",
    "summarize",
    "test",
    "train",
]

RUN_FORMAT = 1
DEFAULT_TEST_TRIALS = 100
INITIAL_WEIGHTS = "initial"  # test(weights=...): the untrained learner


# -- results ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class RunSummary:
    """What a call to ``train`` or ``resume`` did. ``status``: "complete", "interrupted"
    (Ctrl-C or a callback; checkpointed) or "stopped" (``until`` reached; checkpointed)."""

    run_dir: Path
    experiment: str
    seed: int
    status: str
    trials_done: int
    total: int
    session_trials: int  # trials made by this call
    session_successes: int
    elapsed_s: float  # this call's loop time
    success_rate: float  # over the whole log so far
    recent_success_rate: float  # over this call's last 200 trials (NaN if none)
    weights: Path | None  # the final weights, once complete
    stop_signal: int | None = None  # the signal (SIGINT, SIGTERM) that stopped it, if one
    # resume of a complete run: the final weights, written again from the checkpoint because
    # they were missing, damaged or another run's (None: they were this run's)
    rewritten: Path | None = None

    @property
    def complete(self) -> bool:
        return self.status == "complete"

    @property
    def trials_per_s(self) -> float:
        return self.session_trials / self.elapsed_s if self.elapsed_s > 0 else float("nan")

    @property
    def resume_command(self) -> str:
        return f"ilgm resume {self.run_dir}"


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


@dataclass
class Run:
    """A run folder loaded: its config, metadata, and a learner holding the final weights
    (or, for an unfinished run, those of its last checkpoint)."""

    path: Path
    config: SimulationConfig
    meta: dict[str, Any]
    learner: Learner
    trials_done: int
    weights_path: Path

    @property
    def complete(self) -> bool:
        return self.trials_done >= self.config.MAXBABBLE

    @cached_property
    def log(self) -> pa.Table:
        """The training log (read on first use)."""
        return read_trial_log(self.path)

    @cached_property
    def conditions(self) -> list[Condition]:
        return training_conditions(self.config)

    def test_log(self, name: str | None = None) -> pa.Table:
        return read_test_log(self.path, name)

    @property
    def test_names(self) -> list[str]:
        return test_log_names(self.path)


@dataclass(frozen=True)
class RunInfo:
    """``summarize``'s view of a run; ``str()`` is the text ``ilgm summary`` prints."""

    path: Path
    experiment: str
    seed: int
    status: str
    trials_done: int
    total: int
    successes: int
    blocks: list[tuple[int, int, int]]  # (first trial, last trial + 1, successes)
    weights_path: Path
    config_path: Path
    key_values: dict[str, str]
    tests: list[str]
    elapsed_s: float | None
    grasp_classes: dict[str, int] = field(default_factory=dict)
    partial_tests: dict[str, str] = field(default_factory=dict)  # name -> why not complete

    @property
    def success_rate(self) -> float:
        return self.successes / self.trials_done if self.trials_done else float("nan")

    def __str__(self) -> str:
        lines = [f"run       {self.path}  ({self.experiment}, seed {self.seed})"]
        took = f", {self.elapsed_s:.1f} s" if self.elapsed_s else ""
        lines.append(f"status    {self.status}: {self.trials_done} of {self.total} trials{took}")
        if self.trials_done:
            lines.append(
                f"success   {100 * self.success_rate:.1f}% overall "
                f"({self.successes} of {self.trials_done})"
            )
            lines.append("  trials              success")
            for a, b, s in self.blocks:
                rate = s / (b - a)
                bar = "#" * round(40 * rate)
                lines.append(f"  {f'{a + 1}-{b}':<17} {100 * rate:6.1f}%  {bar}")
            classes = ", ".join(f"{k} {v}" for k, v in self.grasp_classes.items())
            if classes:
                lines.append(f"grasps    {classes}")
        lines.append(f"weights   {self.weights_path}")
        lines.append(f"config    {self.config_path}")
        items = [f"{k} {v}" for k, v in self.key_values.items()]
        for i in range(0, len(items), 4):
            lines.append("  " + "   ".join(items[i : i + 4]))
        if self.tests:
            marked = [
                f"{t} ({self.partial_tests[t]})" if t in self.partial_tests else t
                for t in self.tests
            ]
            lines.append(f"tests     {', '.join(marked)}")
        return "\n".join(lines)


# -- setup helpers ---------------------------------------------------------------------------


def default_run_dir(experiment: str, seed: int, root: str | os.PathLike[str] = "runs") -> Path:
    """``runs/<name>-seed<S>``, the name being the experiment's or the file's stem; for a run
    folder's config.toml (or the folder) the folder's name, less its ``-seed<N>``: not
    ``config-seed0`` (issue 24 i), and never the folder itself."""
    given = Path(str(experiment))
    folder = given if given.is_dir() else given.parent
    if (folder / META).is_file() and (given.is_dir() or given.name == CONFIG):
        name = re.sub(r"-seed\d+$", "", folder.resolve().name)
        out = Path(root) / f"{name}-seed{seed}"
        if out.resolve() == folder.resolve():  # run again beside it, not over it
            out = Path(root) / f"{name}-seed{seed}-again"
        return out
    name = given.name
    for suffix in (".res", ".toml"):
        name = name.removesuffix(suffix)
    return Path(root) / f"{name}-seed{seed}"


def resolve_config(
    config: SimulationConfig | str | os.PathLike[str],
    *,
    overrides: Mapping[str, Any] | None = None,
    trials: int | None = None,
    seed: int | None = None,
    sources: Mapping[str, str] | None = None,
) -> SimulationConfig:
    """A config from a SimulationConfig, a shipped name or a file, with ``overrides`` then
    ``trials`` (MAXBABBLE) and ``seed`` applied; errors (ConfigError) name ``sources``'
    labels for ``overrides``/``trials``/``seed`` (the CLI passes its option names)."""
    src = {"overrides": "override", "trials": "trials", "seed": "seed", **(sources or {})}
    if isinstance(config, SimulationConfig):
        cfg = config.with_overrides(overrides, src["overrides"]) if overrides else config
    else:
        cfg = load_config(config, overrides, override_source=src["overrides"])
    if trials is not None:
        cfg = cfg.with_overrides({"MAXBABBLE": trials}, src["trials"])
    if seed is not None:
        cfg = cfg.with_overrides({"seed": seed}, src["seed"])
    return cfg


def _build_loop(config: SimulationConfig) -> TrainingLoop:
    try:
        return TrainingLoop(config)
    except ValueError as e:  # a scene or layer the config allows but the builders refuse
        raise SessionError(f"cannot set up the session: {e}") from None


def _check_out_dir(out: Path, force: bool) -> str:
    """How to make the run folder: "new", "empty" (exists, empty) or "replace" (force)."""
    if not out.exists():
        return "new"
    if not out.is_dir():
        raise SessionError(f"{out}: exists and is not a folder; choose another output folder")
    if not any(p.name != LOCK for p in out.iterdir()):
        return "empty"
    if is_unstarted(out):
        # Killed before its first checkpoint: its config alone determined it, nothing to lose.
        return "replace"
    if not is_run_folder(out):
        # Even --force does not empty a folder that is not a run: it may be anything.
        raise SessionError(
            f"{out}: exists, is not empty and is not a run folder; choose another output folder"
        )
    if not force:
        raise SessionError(
            f"{out}: a run folder is already there; "
            + arg(
                f"resume({str(out)!r}) continues it, force=True replaces it",
                f"`ilgm resume {out}` continues it, --force replaces it",
            )
        )
    return "replace"


def _make_folders(out: Path) -> list[Path]:
    """``out`` and its missing parents, each by a plain mkdir (atomic: of two writers that
    start at once, exactly one makes a folder); the ones this call made, topmost first."""
    missing = []
    p = out
    while not p.exists() and p != p.parent:
        missing.append(p)
        p = p.parent
    made = []
    for d in reversed(missing):
        try:
            d.mkdir()
        except FileExistsError:
            continue  # made by another meanwhile (or a file: the check below says so)
        made.append(d)
    return made


def _clear(folder: Path) -> None:
    for p in folder.iterdir():
        if p.name == LOCK:  # held by this process: removing it would let another one lock
            continue
        if p.is_dir() and not p.is_symlink():
            shutil.rmtree(p)
        else:
            p.unlink()


def _versions() -> dict[str, str]:
    try:
        ilgm_version = metadata.version("ilgm")
    except metadata.PackageNotFoundError:
        ilgm_version = "unknown"
    return {
        "ilgm": ilgm_version,
        "numpy": np.__version__,
        "pyarrow": pa.__version__,
        "python": platform.python_version(),
    }


def _success_stats(run_dir: Path) -> tuple[int, int]:
    """(trials logged, successes), the log read part by part and one column (bounded memory
    however long the run)."""
    n = wins = 0
    for part in iter_log(run_dir, columns=["success"]):
        col = part.column("success")
        n += len(col)
        wins += int(pc.sum(col).as_py() or 0)
    return n, wins


def _os_error(out: Path, e: OSError, doing: str, advice: str) -> SessionError:
    where = e.filename if e.filename is not None else out
    why = e.strerror or str(e) or type(e).__name__
    return SessionError(f"{where}: cannot {doing} ({why}); {advice}")


def _mark_failed(out: Path, error: BaseException) -> None:
    """run.json says "failed", best effort (the disk may be full): the checkpoint is intact."""
    try:
        m = read_meta(out)
        m.update(status="failed", error=f"{type(error).__name__}: {error}", updated=now_iso())
        write_json_atomic(out / META, m)
    except (OSError, SessionError):
        pass
    try:
        remove_temporaries(out)
    except OSError:
        pass


def _run_loop(
    loop: TrainingLoop,
    out: Path,
    meta: dict[str, Any],
    *,
    callbacks: Sequence[Callback],
    progress: bool,
    until: int | None,
    checkpoint_every: int,
) -> RunSummary:
    counter = SuccessCounter()
    cbs: list[Callback] = [*standard_callbacks(out, loop.config.weightSave), counter]
    if progress:
        cbs.append(ProgressBar(desc=meta["experiment"]))
    cbs.extend(callbacks)
    try:
        reason = loop.run(cbs, until=until, checkpoint_every=checkpoint_every)
    except OSError as e:  # a full disk, a folder gone read-only: the last checkpoint holds
        _mark_failed(out, e)
        raise SessionError(
            f"{e.filename or out}: cannot write ({e.strerror or type(e).__name__}); the run "
            f"keeps its last checkpoint: fix that, then `ilgm resume {out}`"
        ) from None
    except Exception as e:
        # The folder keeps its last checkpoint; say so in run.json for whoever gathers runs.
        _mark_failed(out, e)
        raise
    logged, successes = _success_stats(out)
    return RunSummary(
        run_dir=out,
        experiment=meta["experiment"],
        seed=int(loop.config.seed),
        status={"until": "stopped"}.get(reason, reason),
        trials_done=loop.trial,
        total=loop.total,
        session_trials=counter.trials,
        session_successes=counter.successes,
        elapsed_s=counter.elapsed,
        success_rate=successes / logged if logged else float("nan"),
        recent_success_rate=counter.recent_rate,
        weights=out / WEIGHTS if reason == "complete" else None,
        stop_signal=loop.stop_signal,
    )


# -- train / resume --------------------------------------------------------------------------


def train(
    config: SimulationConfig | str | os.PathLike[str],
    out_dir: str | os.PathLike[str],
    *,
    trials: int | None = None,
    seed: int | None = None,
    overrides: Mapping[str, Any] | None = None,
    name: str | None = None,
    sources: Mapping[str, str] | None = None,
    callbacks: Sequence[Callback] = (),
    progress: bool = True,
    force: bool = False,
    checkpoint_every: int | None = None,
    until: int | None = None,
) -> RunSummary:
    """Run a training session (Appendix 1, D8) into the run folder ``out_dir``.

    ``config``: a SimulationConfig, a shipped experiment's name (``"se1a"``, ``"se3b"``) or a
    ``.res``/``.toml`` path; ``overrides`` (tag -> value), ``trials`` (MAXBABBLE) and ``seed``
    apply on top (``sources`` labels them in error messages, as ``resolve_config``);
    ``name``: the experiment's name in run.json (default ``config`` as given). ``callbacks``
    run after the standard ones (log, weights, checkpoint, progress). ``checkpoint_every``:
    trials between checkpoints (default weightSave).
    ``until``: stop, checkpointed, once this many trials are done (``resume`` goes on).
    ``force``: replace an existing run folder. Ctrl-C stops at the current trial boundary with
    a checkpoint (status "interrupted"). Raises ConfigError or SessionError before anything is
    written when the config or the folder is bad.
    """
    cfg = resolve_config(config, overrides=overrides, trials=trials, seed=seed, sources=sources)
    experiment = name or (str(config) if not isinstance(config, SimulationConfig) else "config")
    every = int(checkpoint_every) if checkpoint_every is not None else int(cfg.weightSave)
    if every < 1:
        raise SessionError(f"checkpoint_every must be >= 1, got {every}")
    if until is not None and until < 0:
        raise SessionError(f"until must be >= 0, got {until}")
    loop = _build_loop(cfg)
    out = Path(out_dir)
    mode = _check_out_dir(out, force)

    meta: dict[str, Any] = {
        "format": RUN_FORMAT,
        # the run's identity, with the config's digest (below), stamped on its .npz files
        "run_id": secrets.token_hex(8),
        "experiment": experiment,
        "seed": int(cfg.seed),
        "streams": STREAMS,
        "total": loop.total,
        "trials_done": 0,
        "status": "running",
        "checkpoint_every": every,
        "conditions": [c.label for c in loop.conditions],
        # What was asked on top of the experiment (config.toml has the resolved whole).
        "overrides": {
            **{k: str(v) for k, v in (overrides or {}).items()},
            **({"MAXBABBLE": str(trials)} if trials is not None else {}),
            **({"seed": str(seed)} if seed is not None else {}),
        },
        "created": now_iso(),
        "updated": now_iso(),
        "elapsed_s": 0.0,
        "versions": _versions(),
        **_config_identity(cfg),
    }
    made: list[Path] = []  # the folders this call created, topmost first: its own to undo
    lock = RunLock(out)
    try:
        try:
            made = _make_folders(out)
            if mode == "new" and out not in made:
                # Another writer made it since the check: its run and lock decide, and
                # nothing of it is ours to remove (issue 25: two runs started at once).
                mode = _check_out_dir(out, force)
            lock.acquire()  # before anything is removed or written: one writer at a time
            if mode == "replace":
                _clear(out)
            write_text_atomic(out / CONFIG, cfg.dumps_toml())
            write_json_atomic(out / META, meta)
            # A checkpoint at trial 0 (a run killed before it resumes from its config alone).
            stamp = run_stamp(meta, meta["config_sha256"])
            save_checkpoint(out, loop.state_dict(), loop.learner.get_state(), stamp)
        except BaseException as e:
            if lock.held:  # ours to undo
                if made:
                    shutil.rmtree(made[0], ignore_errors=True)
                elif out.is_dir():
                    _clear(out)
                    (out / LOCK).unlink(missing_ok=True)  # still held: no one else has it
            elif made and not isinstance(e, SessionError):
                # made here, but no lock: an OS error before it (a SessionError here is
                # another writer's lock: the folder is in its hands now)
                shutil.rmtree(made[0], ignore_errors=True)
            lock.release()
            if isinstance(e, OSError):
                raise _os_error(
                    out, e, "write the run folder", f"choose another {arg('out_dir', '--out')}"
                ) from None
            raise
        return _run_loop(
            loop,
            out,
            meta,
            callbacks=callbacks,
            progress=progress,
            until=until,
            checkpoint_every=every,
        )
    finally:
        lock.release()


def resume(
    run_dir: str | os.PathLike[str],
    *,
    callbacks: Sequence[Callback] = (),
    progress: bool = True,
    until: int | None = None,
    checkpoint_every: int | None = None,
    from_snapshot: bool = False,
    accept_config: bool = False,
) -> RunSummary:
    """Continue a run from its last checkpoint; the result (log and weights) is identical to
    a run made straight through. A complete run is left as it is. A run killed before its
    first checkpoint starts from trial 0 (its config alone determines it). A config.toml
    edited since the run began is refused, the changes named, unless ``accept_config``
    (recorded in run.json, ``config_accepted``).

    The folder is locked for the call (a second writer gets a SessionError naming this one's
    PID), and the checkpoint and the whole log are checked before a trial is made: a damaged
    file is a SessionError naming it. ``from_snapshot``: restart from the last weight
    snapshot (``weights/trial-N.npz`` and its loop state) that the log covers instead of the
    checkpoint (for a damaged checkpoint or log tail): the log is cut at trial N and the run
    goes on from there, the same run as straight through."""
    out = check_run_folder(run_dir)
    with RunLock(out):
        meta = read_meta(out)
        try:
            cfg = SimulationConfig.from_toml(out / CONFIG)
        except Exception as e:  # ConfigError, UnicodeDecodeError, ...
            raise SessionError(
                f"{out / CONFIG}: cannot read the run's config ({e}); restore it from a copy"
            ) from None
        changes = config_changes(meta, cfg)
        if changes and not accept_config:
            raise _config_changed(out, changes)
        loop = _build_loop(cfg)
        identity = run_identity(meta)
        try:
            remove_temporaries(out)
            if from_snapshot:
                state, weights = _restart_point(out, identity)
            elif (out / CHECKPOINT).is_file():
                state, weights = load_checkpoint(out / CHECKPOINT, identity)
            else:  # killed between run.json and the first checkpoint: trial 0
                state, weights = loop.state_dict(), loop.learner.get_state()
            try:
                loop.load_state_dict(state, weights)
            except (ValueError, KeyError, TypeError) as e:
                raise SessionError(
                    f"{out / CHECKPOINT}: does not fit the run's config ({_clip(e)}); "
                    + arg(
                        f"resume({str(out)!r}, from_snapshot=True)",
                        f"`ilgm resume --from-snapshot {out}`",
                    )
                    + " restarts from a snapshot"
                ) from None
            check_provenance(out, _run_digests(meta))  # before a part is cut or read
            truncate_log(out, loop.trial)
            validate_log(out, loop.trial)  # the whole log, before a single trial is made
            if from_snapshot:
                (out / WEIGHTS).unlink(missing_ok=True)  # written again at the end
                save_checkpoint(out, state, weights, run_stamp(meta, config_digest(cfg)))
        except OSError as e:
            advice = "check its permissions and free space"
            raise _os_error(out, e, "read or repair the run folder", advice) from None
        if changes:  # accepted: said in run.json, and the run's config from here on
            accepted = meta.get("config_accepted")
            meta["config_accepted"] = [
                *(accepted if isinstance(accepted, list) else []),
                {
                    "trial": loop.trial,
                    "at": now_iso(),
                    "changes": changes,
                    "config_sha256_before": meta.get("config_sha256"),
                },
            ]
            meta.update(_config_identity(cfg))
            write_json_atomic(out / META, meta)
        every = int(checkpoint_every or meta.get("checkpoint_every") or cfg.weightSave)
        if loop.done:
            rewritten = None
            if not _weights_ok(out / WEIGHTS, cfg, run_identity(meta)):
                # missing, damaged, or another run's: written again from the checkpoint
                stamp = run_stamp(meta, config_digest(cfg))
                save_npz_atomic(out / WEIGHTS, loop.learner.get_state(), stamp)
                rewritten = out / WEIGHTS
            logged, successes = _success_stats(out)
            return RunSummary(
                out,
                meta.get("experiment", "?"),
                int(cfg.seed),
                "complete",
                loop.trial,
                loop.total,
                0,
                0,
                0.0,
                successes / logged if logged else float("nan"),
                float("nan"),
                out / WEIGHTS,
                rewritten=rewritten,
            )
        resumed = meta.get("resumed")
        earlier = resumed if isinstance(resumed, list) else []
        meta["resumed"] = [*earlier, {"trial": loop.trial, "at": now_iso()}]
        meta.update(status="running", updated=now_iso())
        meta.pop("error", None)
        write_json_atomic(out / META, meta)
        return _run_loop(
            loop,
            out,
            meta,
            callbacks=callbacks,
            progress=progress,
            until=until,
            checkpoint_every=every,
        )


def _jsonable(values: Mapping[str, Any]) -> dict[str, Any]:
    return json.loads(json.dumps(values))  # tuples as lists, as run.json holds them


def _config_identity(cfg: SimulationConfig) -> dict[str, Any]:
    """What run.json records of the config the run began with (issue 25): its resolved
    values (to say what an edit changed) and their digest (the run's config identity)."""
    return {"config_sha256": config_digest(cfg), "config": _jsonable(cfg.to_dict())}


def _run_digests(meta: Mapping[str, Any]) -> list[str]:
    """The config digests this run's files may carry: the one it began with, any it had
    before an accepted edit, and the current one last."""
    return list(run_identity(meta).digests)


def config_changes(meta: Mapping[str, Any], cfg: SimulationConfig) -> list[str]:
    """The tags whose values in the run's config.toml differ from those the run began with
    ("MAXROTATE 7 -> 3"); [] when none, or for a folder from before they were recorded."""
    began = meta.get("config")
    if not isinstance(began, dict):
        return []
    now = _jsonable(cfg.to_dict())
    return [
        f"{k} {_fmt(began.get(k))} -> {_fmt(now.get(k))}" for k in now if began.get(k) != now.get(k)
    ]


def _config_changed(out: Path, changes: Sequence[str]) -> SessionError:
    shown = ", ".join(changes[:6]) + (f" and {len(changes) - 6} more" if len(changes) > 6 else "")
    return SessionError(
        f"{out / CONFIG}: edited since the run began ({shown}); put the values back, or "
        + arg(f"resume({str(out)!r}, accept_config=True)", f"`ilgm resume --accept-config {out}`")
        + " goes on with them (recorded in run.json)"
    )


def _clip(e: BaseException, limit: int = 240) -> str:
    """An error's text for one readable line: a checkpoint of another experiment listed its
    100 conditions (1,981 characters); the start and end say what differs."""
    text = " ".join(str(e).split())
    if len(text) <= limit:
        return text
    half = (limit - 5) // 2
    return f"{text[:half]} ... {text[-half:]}"


def _weights_ok(path: Path, cfg: SimulationConfig, identity) -> bool:
    """Readable and this run's: its stamp this run's, every array read, and of the config's
    layer sizes (a weights.npz of another experiment was called damaged by `test` but kept by
    `resume`)."""
    if path.is_file() and foreign_npz(path, identity) is not None:
        return False
    try:
        with np.load(path, allow_pickle=False) as f:
            weights = {k: f[k] for k in f.files}
        make_learner(cfg).set_state(weights)
        return True
    except Exception:
        return False


def _restart_point(out: Path, identity=None) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """The last snapshot the log covers (its state and weights), for a restart from it."""
    end = log_end(out)
    usable = [(n, p) for n, p in snapshots(out) if n <= end]
    errors = []
    for _, p in reversed(usable):
        try:
            return load_snapshot(p, identity)
        except SessionError as e:
            errors.append(str(e))
    why = f" ({errors[0]})" if errors else ""
    raise SessionError(
        f"{out}: no snapshot to restart from at or before trial {end}, where the log's intact "
        f"part ends{why}; start again with `ilgm run --force --out {out}`"
    )


# -- reading runs ----------------------------------------------------------------------------


def load_run(run_dir: str | os.PathLike[str]) -> Run:
    """A run folder's config, metadata and learner (final weights, or the last checkpoint's
    for an unfinished run). The log is read on first use of ``Run.log``."""
    out = check_run_folder(run_dir)
    meta = read_meta(out)
    try:
        cfg = SimulationConfig.from_toml(out / CONFIG)
    except Exception as e:  # ConfigError, UnicodeDecodeError, ...
        raise SessionError(
            f"{out / CONFIG}: cannot read the run's config ({e}); restore it from a copy"
        ) from None
    changes = config_changes(meta, cfg)
    if changes:  # its log, weights and tests were made with the other values
        raise _config_changed(out, changes)
    learner = make_learner(cfg)
    if not (out / CHECKPOINT).is_file():  # killed before its first checkpoint
        return Run(out, cfg, meta, learner, 0, out / CHECKPOINT)
    identity = run_identity(meta)
    state, weights = load_checkpoint(out / CHECKPOINT, identity)
    trials_done = int(state.get("trial", 0))
    if trials_done >= cfg.MAXBABBLE and (out / WEIGHTS).is_file():
        path = out / WEIGHTS
        again = f"`ilgm resume {out}` writes them again from the checkpoint"
        why = foreign_npz(path, identity)
        if why is not None:
            raise SessionError(f"{path}: not this run's final weights ({why}); {again}")
        try:
            learner.load(path)
        except Exception as e:
            raise SessionError(
                f"{path}: not this run's final weights (damaged, or another run's: "
                f"{type(e).__name__}); `ilgm resume {out}` writes them again from the checkpoint"
            ) from None
    else:
        try:
            learner.set_state(weights)
        except ValueError as e:
            raise SessionError(
                f"{out / CHECKPOINT}: does not fit the run's config ({_clip(e)}); "
                + arg(
                    f"resume({str(out)!r}, from_snapshot=True)",
                    f"`ilgm resume --from-snapshot {out}`",
                )
                + " restarts from a snapshot"
            ) from None
        path = out / CHECKPOINT
    return Run(out, cfg, meta, learner, trials_done, path)


def _fmt(value: Any) -> str:
    if value is None:
        return NA
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, tuple):
        return "x".join(_fmt(v) for v in value)
    return str(value)


def summarize(run_dir: str | os.PathLike[str], blocks: int = 10) -> RunInfo:
    """Trials done, the success rate in ``blocks`` equal blocks of trials, the weights file,
    the config and its key values."""
    run = load_run(run_dir)
    cfg = run.config
    # Part by part, two columns (bounded memory however long the run): the success flags
    # (one byte a trial) and the grasp classes counted as they come.
    flags: list[np.ndarray] = []
    classes: dict[str, int] = {}
    for part in iter_log(run.path, columns=["success", "grasp_class"]):
        col = part.column("success").to_numpy(zero_copy_only=False)
        flags.append(np.asarray(col, dtype=bool))
        for item in pc.value_counts(part.column("grasp_class")).to_pylist():
            c = item["values"]
            if c is not None and c != "none":
                classes[c] = classes.get(c, 0) + int(item["counts"])
    success = np.concatenate(flags) if flags else np.zeros(0, dtype=bool)
    n = len(success)
    k = max(1, min(int(blocks), n)) if n else 0
    edges = [round(i * n / k) for i in range(k + 1)] if k else []
    block_rows = [(a, b, int(success[a:b].sum())) for a, b in pairwise(edges) if b > a]
    key = {
        "MAXBABBLE": cfg.MAXBABBLE,
        "MAXREACH": cfg.MAXREACH,
        "MAXROTATE": cfg.MAXROTATE,
        "weightSave": cfg.weightSave,
        "Randomness": cfg.Randomness,
        "costThreshold": cfg.costThreshold,
        "negReinforcement": cfg.negReinforcement,
        "palmThreshold": cfg.palmThreshold,
        "Reach2Target": cfg.Reach2Target,
        "eta": cfg.eta,
        "sigma2": cfg.sigma2,
        "autoPalm": "on" if cfg.autoPalm else "off",
        "H": cfg.loc_shape,
        "R": cfg.rot_shape,
        "V": cfg.vf_code_len,
        "A": f"{cfg.affordance_size} ({cfg.affordance})",
        "objectType": cfg.objectType,
        "table": cfg.table,
        "conditions": len(run.conditions),
        "profile": cfg.profile,
        **cfg.switches_off_profile(),  # the switches set otherwise than the profile (D17)
    }
    status = run.meta.get("status", "?")
    return RunInfo(
        path=run.path,
        experiment=run.meta.get("experiment", "?"),
        seed=int(cfg.seed),
        status=status,
        trials_done=run.trials_done,
        total=cfg.MAXBABBLE,
        successes=int(success.sum()),
        blocks=block_rows,
        weights_path=run.weights_path,
        config_path=run.path / CONFIG,
        key_values={k: _fmt(v) for k, v in key.items()},
        tests=run.test_names,
        partial_tests=partial_tests(run.path),
        elapsed_s=run.meta.get("elapsed_s"),
        grasp_classes=classes,
    )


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
    write_parquet_atomic(log_path, stamped(buf.buffer.table(), config_digest(run.config)))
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
