"""The run's .npz files: the checkpoint (loop state and weights), the weight snapshots
(``weights/trial-N.npz`` with their state beside them) and the run identity stamped in each
(``RunIdentity``), so that one of another run put in place is refused by name.
"""

from __future__ import annotations

import json
import re
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

try:  # POSIX; elsewhere the folder is not locked (a second writer is not detected)
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]

from ilgm.session.folder import (
    _NPZ_STAMP,
    _STATE_KEY,
    CHECKPOINT,
    CHECKPOINT_FORMAT,
    WEIGHTS_DIR,
    SessionError,
    _short,
    save_npz_atomic,
    write_json_atomic,
)

# -- checkpoints -----------------------------------------------------------------------------


def _state_arrays(state: Mapping[str, Any], weights: Mapping[str, np.ndarray]):
    arrays = {_STATE_KEY: np.array(json.dumps(dict(state), sort_keys=True))}
    for name, w in weights.items():
        arrays[name] = np.ascontiguousarray(w)
    return arrays


def save_checkpoint(
    run_dir: Path,
    state: Mapping[str, Any],
    weights: Mapping[str, np.ndarray],
    stamp: Mapping[str, str] | None = None,
):
    """One file: the loop state as JSON text (exact: Python's float repr round-trips, and the
    RNG states are plain ints) beside the weight arrays; ``stamp``: the run's identity."""
    save_npz_atomic(run_dir / CHECKPOINT, _state_arrays(state, weights), stamp)


def _recovery_hint(run_dir: Path) -> str:
    snaps = snapshots(run_dir)
    if snaps:
        return (
            f"`ilgm resume --from-snapshot {run_dir}` restarts from its last snapshot "
            f"({snaps[-1][1].relative_to(run_dir).as_posix()}, the same run from there on)"
        )
    return f"no snapshot to restart from: start again with `ilgm run --force --out {run_dir}`"


def load_checkpoint(
    path: Path, expect: RunIdentity | None = None
) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """The checkpoint's loop state and weights; a SessionError (one line: which file, what is
    wrong, what to do) for a truncated, empty, corrupt or foreign file. ``expect``: the run
    it must belong to (its stamp checked first: one of another run is refused by name)."""
    if expect is not None:
        check_npz_stamp(path, expect, "checkpoint", _recovery_hint(path.parent))
    try:
        with np.load(path, allow_pickle=False) as f:
            if not hasattr(f, "files"):
                raise ValueError("not an .npz archive")
            state = json.loads(str(f[_STATE_KEY][()]))
            weights = {k: np.array(f[k]) for k in f.files if k != _STATE_KEY}
        if not isinstance(state, dict):
            raise ValueError("its state is not a JSON object")
    except FileNotFoundError:
        raise SessionError(f"{path}: no such checkpoint") from None
    except Exception as e:  # BadZipFile, EOFError, zlib.error, ValueError, KeyError, ...
        raise SessionError(
            f"{path}: checkpoint is damaged ({type(e).__name__}: {_short(e)}); "
            + _recovery_hint(path.parent)
        ) from None
    if state.get("format") != CHECKPOINT_FORMAT:
        raise SessionError(f"{path}: checkpoint format {state.get('format')!r} is not supported")
    return state, weights


# -- weight snapshots --------------------------------------------------------------------------


def snapshot_path(run_dir: Path, trial: int) -> Path:
    return run_dir / WEIGHTS_DIR / f"trial-{trial:08d}.npz"


def save_snapshot(
    run_dir: Path,
    trial: int,
    state: Mapping[str, Any],
    weights: Mapping[str, np.ndarray],
    stamp: Mapping[str, str] | None = None,
) -> Path:
    """``weights/trial-N.npz`` (the weights alone: ``Learner.load`` reads it) and, first, the
    loop's state at that trial beside it (``trial-N.json``), so that the pair is a
    checkpoint (``resume(from_snapshot=True)``)."""
    path = snapshot_path(run_dir, trial)
    write_json_atomic(path.with_suffix(".json"), dict(state))
    save_npz_atomic(path, weights, stamp)
    return path


_SNAP_RE = re.compile(r"^trial-(\d+)\.npz$")


def snapshots(run_dir: Path) -> list[tuple[int, Path]]:
    """(trial, path) of the weight snapshots that have their loop state beside them."""
    d = Path(run_dir) / WEIGHTS_DIR
    out = []
    if d.is_dir():
        for p in d.iterdir():
            m = _SNAP_RE.match(p.name)
            if m and p.with_suffix(".json").is_file():
                out.append((int(m.group(1)), p))
    return sorted(out)


def load_snapshot(
    path: Path, expect: RunIdentity | None = None
) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """A snapshot's loop state and weights, as ``load_checkpoint``'s."""
    if expect is not None:
        check_npz_stamp(path, expect, "snapshot", "remove it")
    try:
        state = json.loads(path.with_suffix(".json").read_text(encoding="utf-8"))
        with np.load(path, allow_pickle=False) as f:
            weights = {k: np.array(f[k]) for k in f.files}
        if not isinstance(state, dict) or int(state.get("trial", -1)) < 0:
            raise ValueError("its state is not a loop state")
    except Exception as e:
        why = f"{type(e).__name__}: {_short(e)}"
        raise SessionError(f"{path}: snapshot is damaged ({why})") from None
    if state.get("format") != CHECKPOINT_FORMAT:
        raise SessionError(f"{path}: snapshot format {state.get('format')!r} is not supported")
    return state, weights


# -- run stamps ------------------------------------------------------------------------------
# Each .npz carries its run's id and config digest in its zip comment (``folder._NPZ_STAMP``,
# written by ``save_npz_atomic``), so that one of another run is refused by name.


@dataclass(frozen=True)
class RunIdentity:
    """Which run a file must belong to: the config digests it may carry (the one it began
    with, any accepted since) and its run id (None: a folder from before run ids)."""

    digests: tuple[str, ...]
    run_id: str | None


def run_identity(meta: Mapping[str, Any]) -> RunIdentity:
    """A run's identity from its run.json."""
    earlier = [
        a.get("config_sha256_before")
        for a in meta.get("config_accepted", [])
        if isinstance(a, dict) and isinstance(a.get("config_sha256_before"), str)
    ]
    now = meta.get("config_sha256")
    run_id = meta.get("run_id")
    return RunIdentity(
        tuple([*earlier, now] if isinstance(now, str) else earlier),
        run_id if isinstance(run_id, str) else None,
    )


def run_stamp(meta: Mapping[str, Any], digest: str) -> dict[str, str]:
    """The stamp a file written now carries: the run id and the config digest in force."""
    stamp = {"config_sha256": digest}
    if isinstance(meta.get("run_id"), str):
        stamp["run_id"] = meta["run_id"]
    return stamp


def npz_stamp(path: Path) -> dict[str, str] | None:
    """The identity an .npz carries (None: none, e.g. written before, or by Learner.save).
    An unreadable file is None too: its reader names the damage."""
    try:
        with zipfile.ZipFile(path) as zf:
            comment = zf.comment
    except (OSError, zipfile.BadZipFile, ValueError):
        return None
    if not comment.startswith(_NPZ_STAMP):
        return None
    try:
        stamp = json.loads(comment[len(_NPZ_STAMP) :].decode("ascii"))
    except ValueError:
        return None
    return stamp if isinstance(stamp, dict) else None


def foreign_npz(path: Path, expect: RunIdentity) -> str | None:
    """Why the .npz at ``path`` is not this run's (a short clause), or None when it is, or
    carries no stamp (taken as it is, as before)."""
    stamp = npz_stamp(path)
    if stamp is None:
        return None
    digest = stamp.get("config_sha256")
    if expect.digests and digest not in expect.digests:
        return (
            f"another run (made with config {str(digest)[:12]}, this run's is "
            f"{expect.digests[-1][:12]})"
        )
    run_id = stamp.get("run_id")
    if expect.run_id is not None and run_id is not None and run_id != expect.run_id:
        return f"another run (run {str(run_id)[:12]}, this one is {expect.run_id[:12]})"
    return None


def check_npz_stamp(path: Path, expect: RunIdentity, what: str, hint: str) -> None:
    """A SessionError (one line, naming the file) when ``path`` is another run's ``what``."""
    why = foreign_npz(path, expect)
    if why is not None:
        raise SessionError(f"{path}: {what} of {why}; {hint}")
