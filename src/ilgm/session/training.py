"""Training and resuming a run (``train``, ``resume``): the run folder made, the loop run
under the folder's lock, and what the call did (``RunSummary``).

Setup validates everything (the config, the scenes, the learner, the folder) before it writes
anything, and removes what it created if writing fails, so a bad config leaves no folder.
"""

from __future__ import annotations

import os
import secrets
import shutil
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ilgm.config import SimulationConfig
from ilgm.naming import arg
from ilgm.session.callbacks import (
    ProgressBar,
    SuccessCounter,
    config_digest,
    now_iso,
    standard_callbacks,
)
from ilgm.session.loop import STREAMS, Callback, TrainingLoop
from ilgm.session.run_folder import (
    CHECKPOINT,
    CONFIG,
    LOCK,
    META,
    WEIGHTS,
    RunLock,
    SessionError,
    check_provenance,
    check_run_folder,
    load_checkpoint,
    read_meta,
    remove_temporaries,
    run_identity,
    run_stamp,
    save_checkpoint,
    save_npz_atomic,
    truncate_log,
    validate_log,
    write_json_atomic,
    write_text_atomic,
)
from ilgm.session.run_setup import (
    _build_loop,
    _check_out_dir,
    _clear,
    _clip,
    _config_changed,
    _config_identity,
    _make_folders,
    _mark_failed,
    _os_error,
    _restart_point,
    _run_digests,
    _success_stats,
    _versions,
    _weights_ok,
    config_changes,
    resolve_config,
)

RUN_FORMAT = 1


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
            # before a part is cut or read
            check_provenance(out, _run_digests(meta), meta.get("run_id"))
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
