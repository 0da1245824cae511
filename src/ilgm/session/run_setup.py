"""What the session sets up and checks before a loop runs: the run folder's default name and
the config a call resolves, making (or refusing) the output folder, and a run's config
identity (what run.json records of it, what an edit changed) and restart points (weights and
snapshots that are this run's).
"""

from __future__ import annotations

import json
import os
import platform
import re
import shutil
from collections.abc import Mapping, Sequence
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc

from ilgm.config import ConfigError, SimulationConfig, load_config
from ilgm.config.schema import NA
from ilgm.experiments.conditions import make_learner
from ilgm.naming import arg
from ilgm.session.callbacks import (
    config_digest,
    now_iso,
)
from ilgm.session.loop import TrainingLoop
from ilgm.session.run_folder import (
    CONFIG,
    LOCK,
    META,
    SessionError,
    foreign_npz,
    is_run_folder,
    is_unstarted,
    iter_log,
    load_snapshot,
    log_end,
    read_meta,
    remove_temporaries,
    run_identity,
    snapshots,
    write_json_atomic,
)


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
        if isinstance(trials, int) and trials < 1:  # named as the caller wrote it (issue 30)
            raise ConfigError(
                f"must be at least 1, got {trials}", source=src["trials"], tag="MAXBABBLE"
            )
        cfg = cfg.with_overrides({"MAXBABBLE": trials}, src["trials"])
    if seed is not None:
        cfg = cfg.with_overrides({"seed": seed}, src["seed"])
    return cfg


def _build_loop(config: SimulationConfig) -> TrainingLoop:
    try:
        return TrainingLoop(config)
    except ConfigError:  # a missing extra (MuJoCo): its own one line
        raise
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
    # A tag the run's record lacks came after the run began (issue 31's levers): at its
    # profile's default it is what the run did then (each default reproduces the old code).
    default = _jsonable(SimulationConfig(profile=cfg.profile).to_dict())
    return [
        f"{k} {_fmt(began.get(k))} -> {_fmt(now.get(k))}"
        for k in now
        if began.get(k) != now.get(k) and (k in began or now.get(k) != default.get(k))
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


def _fmt(value: Any) -> str:
    if value is None:
        return NA
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, tuple):
        return "x".join(_fmt(v) for v in value)
    return str(value)
