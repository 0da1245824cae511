"""The run folder (DESIGN, "Beyond one machine": a run is a folder) and its files.

    RUN/
      run.json            what ran: experiment, seed, status, trials done, versions
      config.toml         the resolved config (SimulationConfig.to_toml); reads back equal
      checkpoint.npz      the latest checkpoint: loop state (JSON) + the learner's weights
      weights.npz         the final weights (Learner.load reads it), once the run is complete
      weights/trial-00004500.npz   snapshots every weightSave trials
      log/train-00000000-00004500.parquet   the trial log, one part per checkpoint interval
      tests/test-001.parquet (+ .json)      test sessions (phase "test")

Every file is written under a temporary name and renamed into place, so a reader (or a run
killed mid-write) sees either the old file or the new one, never half of one.
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from ilgm.session.records import LOG_SCHEMA

__all__ = [
    "CHECKPOINT",
    "CONFIG",
    "LOG_DIR",
    "META",
    "SessionError",
    "TESTS_DIR",
    "WEIGHTS",
    "WEIGHTS_DIR",
    "is_run_folder",
    "read_test_log",
    "read_trial_log",
]

META = "run.json"
CONFIG = "config.toml"
CHECKPOINT = "checkpoint.npz"
WEIGHTS = "weights.npz"
WEIGHTS_DIR = "weights"
LOG_DIR = "log"
TESTS_DIR = "tests"
TMP_SUFFIX = ".tmp"
CHECKPOINT_FORMAT = 1
_STATE_KEY = "state_json"
_PART_RE = re.compile(r"^train-(\d+)-(\d+)\.parquet$")


class SessionError(Exception):
    """A run folder problem (missing, not a run, not empty, damaged); the message says what
    to do."""


# -- atomic writes ---------------------------------------------------------------------------


def _tmp(path: Path) -> Path:
    return path.with_name(path.name + TMP_SUFFIX)


def _commit(tmp: Path, path: Path) -> None:
    os.replace(tmp, path)  # atomic on POSIX and Windows when on one filesystem


def write_text_atomic(path: Path, text: str) -> None:
    tmp = _tmp(path)
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    _commit(tmp, path)


def write_json_atomic(path: Path, data: Mapping[str, Any]) -> None:
    write_text_atomic(path, json.dumps(data, indent=2, sort_keys=False) + "\n")


def save_npz_atomic(path: Path, arrays: Mapping[str, np.ndarray]) -> None:
    tmp = _tmp(path)
    with open(tmp, "wb") as f:  # a file object: np.savez would append ".npz" to a name
        np.savez(f, **arrays)
        f.flush()
        os.fsync(f.fileno())
    _commit(tmp, path)


def write_parquet_atomic(path: Path, table: pa.Table) -> None:
    tmp = _tmp(path)
    pq.write_table(table, tmp, compression="zstd")
    _commit(tmp, path)


def remove_temporaries(run_dir: Path) -> None:
    """Temporary files a killed run left behind."""
    for sub in (run_dir, run_dir / LOG_DIR, run_dir / WEIGHTS_DIR, run_dir / TESTS_DIR):
        if sub.is_dir():
            for p in sub.glob("*" + TMP_SUFFIX):
                p.unlink()


# -- metadata --------------------------------------------------------------------------------


def is_run_folder(path: str | os.PathLike[str]) -> bool:
    return (Path(path) / META).is_file()


def read_meta(run_dir: Path) -> dict[str, Any]:
    try:
        return json.loads((run_dir / META).read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise SessionError(f"{run_dir}: not a run folder (no {META})") from None
    except (OSError, ValueError) as e:
        raise SessionError(f"{run_dir / META}: cannot read: {e}") from None


def check_run_folder(run_dir: str | os.PathLike[str]) -> Path:
    """The folder as a Path, or a SessionError saying what is wrong with it."""
    p = Path(run_dir)
    if not p.exists():
        raise SessionError(f"{p}: no such run folder")
    if not p.is_dir():
        raise SessionError(f"{p}: not a folder")
    for name in (META, CONFIG, CHECKPOINT):
        if not (p / name).is_file():
            raise SessionError(f"{p}: not a complete run folder (no {name})")
    return p


# -- checkpoints -----------------------------------------------------------------------------


def save_checkpoint(run_dir: Path, state: Mapping[str, Any], weights: Mapping[str, np.ndarray]):
    """One file: the loop state as JSON text (exact: Python's float repr round-trips, and the
    RNG states are plain ints) beside the weight arrays."""
    arrays = {_STATE_KEY: np.array(json.dumps(dict(state), sort_keys=True))}
    for name, w in weights.items():
        arrays[name] = np.ascontiguousarray(w)
    save_npz_atomic(run_dir / CHECKPOINT, arrays)


def load_checkpoint(path: Path) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    try:
        with np.load(path, allow_pickle=False) as f:
            state = json.loads(str(f[_STATE_KEY][()]))
            weights = {k: f[k] for k in f.files if k != _STATE_KEY}
    except (OSError, ValueError, KeyError) as e:
        raise SessionError(f"{path}: not a readable checkpoint ({e})") from None
    if state.get("format") != CHECKPOINT_FORMAT:
        raise SessionError(f"{path}: checkpoint format {state.get('format')!r} is not supported")
    return state, weights


# -- the trial log ---------------------------------------------------------------------------


def part_path(run_dir: Path, start: int, end: int) -> Path:
    return run_dir / LOG_DIR / f"train-{start:08d}-{end:08d}.parquet"


def log_parts(run_dir: Path) -> list[tuple[int, int, Path]]:
    """(start, end, path) of the training log's parts, in trial order."""
    d = Path(run_dir) / LOG_DIR
    out = []
    if d.is_dir():
        for p in d.iterdir():
            m = _PART_RE.match(p.name)
            if m:
                out.append((int(m.group(1)), int(m.group(2)), p))
    return sorted(out)


def truncate_log(run_dir: Path, trial: int) -> None:
    """Drop the parts past a checkpoint at ``trial`` (written after it, before a crash), so
    that a resumed run logs those trials once."""
    for start, end, p in log_parts(run_dir):
        if start >= trial:
            p.unlink()
        elif end > trial:
            raise SessionError(
                f"{p}: log part spans the checkpoint at trial {trial}; the run folder is damaged"
            )


def _concat(paths: list[Path]) -> pa.Table:
    if not paths:
        return LOG_SCHEMA.empty_table()
    return pa.concat_tables([pq.read_table(p, schema=LOG_SCHEMA) for p in paths])


def read_trial_log(run_dir: str | os.PathLike[str], columns: list[str] | None = None) -> pa.Table:
    """The training log of a run, its parts concatenated in trial order, as a pyarrow Table
    (``.to_pylist()`` for rows, ``.column(name)`` for a column; polars and pandas read the
    part files directly). ``columns``: only these."""
    parts = log_parts(Path(run_dir))
    expected = 0
    for start, end, p in parts:
        if start != expected:
            raise SessionError(f"{p}: the trial log has a gap (trials {expected}..{start - 1})")
        expected = end
    table = _concat([p for _, _, p in parts])
    return table.select(columns) if columns is not None else table


def test_log_names(run_dir: str | os.PathLike[str]) -> list[str]:
    d = Path(run_dir) / TESTS_DIR
    return sorted(p.stem for p in d.glob("*.parquet")) if d.is_dir() else []


def read_test_log(run_dir: str | os.PathLike[str], name: str | None = None) -> pa.Table:
    """A test session's log (phase "test"); ``name`` None: the latest written."""
    d = Path(run_dir) / TESTS_DIR
    if name is None:
        files = (
            sorted(d.glob("*.parquet"), key=lambda p: p.stat().st_mtime_ns) if d.is_dir() else []
        )
        if not files:
            raise SessionError(f"{run_dir}: no test logs (run `ilgm test {run_dir}`)")
        path = files[-1]
    else:
        path = d / f"{name}.parquet"
        if not path.is_file():
            known = ", ".join(test_log_names(run_dir)) or "none"
            raise SessionError(f"{path}: no such test log (known: {known})")
    return pq.read_table(path, schema=LOG_SCHEMA)
