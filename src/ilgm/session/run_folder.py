"""The run folder (DESIGN, "Beyond one machine": a run is a folder) and its files.

    RUN/
      run.json            what ran: experiment, seed, status, trials done, versions
      config.toml         the resolved config (SimulationConfig.to_toml); reads back equal
      checkpoint.npz      the latest checkpoint: loop state (JSON) + the learner's weights
      weights.npz         the final weights (Learner.load reads it), once the run is complete
      weights/trial-00004500.npz   snapshots every weightSave trials
      log/train-00000000-00004500.parquet   the trial log, one part per checkpoint interval
      tests/test-001.parquet (+ .json)      test sessions (phase "test")

      .lock               held (flock) by the one process writing the folder

The folder is a small transactional store (docs/decisions.md, "The run folder's
guarantees"):

- Every file is written under a temporary name unique to the writer (``NAME.PID-RANDOM.tmp``),
  flushed to disk (fsync) and renamed into place, and the rename itself made durable (fsync of
  the folder), so a reader (or a run killed mid-write) sees either the old file or the new
  one, never half of one.
- One writer at a time: ``RunLock`` takes an exclusive ``flock`` on ``.lock``; a second
  ``run --force``, ``resume`` or ``test`` of the folder is refused with the holder's PID.
- The checkpoint is committed after the log rows it covers are durable, so it never points
  past the log; ``validate_log`` checks the whole log before a resume trains a trial.
- Each weight snapshot ``weights/trial-N.npz`` has the loop's state beside it
  (``trial-N.json``), so a folder whose checkpoint or log tail is damaged restarts exactly
  from it (``ilgm resume --from-snapshot``).
"""

from __future__ import annotations

import json
import os
import re
import secrets
import zipfile
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

try:  # POSIX; elsewhere the folder is not locked (a second writer is not detected)
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]

from ilgm.session.records import LOG_SCHEMA

__all__ = [
    "CHECKPOINT",
    "CONFIG",
    "LOCK",
    "LOG_DIR",
    "META",
    "RunIdentity",
    "RunLock",
    "SessionError",
    "PHYSICS_SUFFIX",
    "TESTS_DIR",
    "WEIGHTS",
    "WEIGHTS_DIR",
    "is_run_folder",
    "is_unstarted",
    "latest_test",
    "partial_tests",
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
LOCK = ".lock"
TMP_SUFFIX = ".tmp"
CHECKPOINT_FORMAT = 1
_STATE_KEY = "state_json"
_PART_RE = re.compile(r"^train-(\d+)-(\d+)\.parquet$")


class SessionError(Exception):
    """A run folder problem (missing, not a run, not empty, damaged); the message says what
    to do."""


# -- atomic writes ---------------------------------------------------------------------------


def _tmp(path: Path) -> Path:
    """A temporary name beside ``path``, unique to this writer (two processes writing the same
    file never share one)."""
    return path.with_name(f"{path.name}.{os.getpid()}-{secrets.token_hex(4)}{TMP_SUFFIX}")


def _fsync_dir(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:  # pragma: no cover - a platform without folder handles
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover - some file systems refuse fsync on folders
        pass
    finally:
        os.close(fd)


def _commit(tmp: Path, path: Path) -> None:
    try:
        os.replace(tmp, path)  # atomic on POSIX and Windows when on one filesystem
    except OSError as e:
        # Named by the file meant, not the temporary name (removed by the caller); a folder
        # where the file belongs (weights.npz made a folder) said as such.
        why = "is a folder where a file belongs; move it away" if path.is_dir() else e.strerror
        raise type(e)(e.errno, why, str(path)) from None
    _fsync_dir(path.parent)  # the rename itself durable before anything that depends on it


def _write_durably(path: Path, write) -> None:
    """``write(f)`` into a temporary file, fsync, rename into place; the temporary file is
    removed if anything fails (a full disk, a signal's exception)."""
    tmp = _tmp(path)
    try:
        with open(tmp, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        _commit(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_text_atomic(path: Path, text: str) -> None:
    _write_durably(path, lambda f: f.write(text.encode("utf-8")))


def write_json_atomic(path: Path, data: Mapping[str, Any]) -> None:
    write_text_atomic(path, json.dumps(data, indent=2, sort_keys=False) + "\n")


def _write_npz(f, arrays: Mapping[str, np.ndarray], comment: bytes) -> None:
    # np.savez's layout (one NAME.npy member each, stored), with the run's stamp as the
    # archive's comment: np.load and Learner.load ignore it, so the arrays read as before.
    with zipfile.ZipFile(f, "w", compression=zipfile.ZIP_STORED, allowZip64=True) as zf:
        for name, a in arrays.items():
            with zf.open(f"{name}.npy", "w", force_zip64=True) as member:
                np.lib.format.write_array(member, np.asanyarray(a), allow_pickle=False)
        zf.comment = comment


def save_npz_atomic(
    path: Path, arrays: Mapping[str, np.ndarray], stamp: Mapping[str, str] | None = None
) -> None:
    """``arrays`` as an .npz, written atomically; ``stamp``: the run's identity (``run_stamp``)
    carried in the archive's comment, checked on reading (``check_npz_stamp``)."""
    if stamp is None:  # a file object: np.savez would append ".npz" to a name
        _write_durably(path, lambda f: np.savez(f, **arrays))
        return
    comment = _NPZ_STAMP + json.dumps(dict(stamp), sort_keys=True).encode("ascii")
    _write_durably(path, lambda f: _write_npz(f, arrays, comment))


def write_parquet_atomic(path: Path, table: pa.Table) -> None:
    # Page checksums (CRC): a bit flipped on disk is an error on reading, not a wrong row.
    _write_durably(
        path, lambda f: pq.write_table(table, f, compression="zstd", write_page_checksum=True)
    )


def remove_temporaries(run_dir: Path) -> None:
    """Temporary files a killed run left behind (call with the folder's lock held)."""
    for sub in (run_dir, run_dir / LOG_DIR, run_dir / WEIGHTS_DIR, run_dir / TESTS_DIR):
        if sub.is_dir():
            for p in sub.glob("*" + TMP_SUFFIX):
                p.unlink(missing_ok=True)


# -- the lock --------------------------------------------------------------------------------


class RunLock:
    """The one-writer lock of a run folder: an exclusive, non-blocking ``flock`` on
    ``RUN/.lock``, held from ``acquire`` (or ``with``) to ``release``; the holder's PID is
    written in the file for the message the next one gets. The OS drops the lock when the
    holder dies, however it dies, so a killed run never leaves the folder locked."""

    def __init__(self, run_dir: str | os.PathLike[str]) -> None:
        self.path = Path(run_dir) / LOCK
        self._fd: int | None = None

    @property
    def held(self) -> bool:
        return self._fd is not None

    def acquire(self) -> RunLock:
        if self._fd is not None or fcntl is None:
            return self
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            try:
                pid = os.pread(fd, 32, 0).decode("ascii", "replace").strip()
            finally:
                os.close(fd)
            # the holder writes its PID just after it locks: one that has just started has none
            who = pid or "(not written yet: a process that has just started)"
            raise SessionError(
                f"{self.path.parent}: in use by PID {who} (another ilgm command writes there); "
                "wait for it to end or stop it, then try again"
            ) from None
        except BaseException:
            os.close(fd)
            raise
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode("ascii"), 0)
        self._fd = fd
        return self

    def release(self) -> None:
        # The file stays: removing it would let a third process lock a new file while a
        # second still waits on the old one.
        if self._fd is not None:
            fd, self._fd = self._fd, None
            os.close(fd)  # closing the descriptor drops the flock

    def __enter__(self) -> RunLock:
        return self.acquire()

    def __exit__(self, *exc: object) -> None:
        self.release()


# -- metadata --------------------------------------------------------------------------------


def is_run_folder(path: str | os.PathLike[str]) -> bool:
    return (Path(path) / META).is_file()


def read_meta(run_dir: Path) -> dict[str, Any]:
    path = run_dir / META
    try:
        meta = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise SessionError(f"{run_dir}: not a run folder (no {META})") from None
    except (OSError, ValueError) as e:  # UnicodeDecodeError and JSONDecodeError are ValueErrors
        raise SessionError(
            f"{path}: is damaged ({_short(e)}); the run's config.toml and checkpoint.npz are "
            f"what matter: restore {META} from a copy, or start again with `ilgm run --force`"
        ) from None
    if not isinstance(meta, dict):
        raise SessionError(
            f"{path}: holds a JSON {type(meta).__name__}, not the run's record (an object); "
            f"restore {META} from a copy, or start again with `ilgm run --force`"
        )
    return meta


def _short(e: BaseException) -> str:
    """An exception as a short clause on one line."""
    text = " ".join(str(e).split()) or type(e).__name__
    return text if len(text) <= 160 else text[:157] + "..."


def is_unstarted(path: str | os.PathLike[str]) -> bool:
    """A folder a run was killed in before its first checkpoint: nothing in it but run.json,
    config.toml, the lock, temporary files and empty log/ and weights/ folders (its config
    alone determined the run, so nothing is lost in starting it again)."""
    p = Path(path)
    if not p.is_dir() or (p / CHECKPOINT).exists():
        return False
    ours = False
    for e in p.iterdir():
        if e.name in (META, CONFIG, LOCK):
            ours = True
        elif e.name.endswith(TMP_SUFFIX) and e.is_file():
            pass
        elif e.name in (LOG_DIR, WEIGHTS_DIR) and e.is_dir() and not any(e.iterdir()):
            pass
        else:
            return False
    return ours


def check_run_folder(run_dir: str | os.PathLike[str]) -> Path:
    """The folder as a Path, or a SessionError saying what is wrong with it. A run folder has
    run.json and config.toml; checkpoint.npz is missing only in a run killed before its
    first checkpoint, which its config alone determines (it resumes from trial 0)."""
    p = Path(run_dir)
    if not p.exists():
        raise SessionError(f"{p}: no such run folder")
    if not p.is_dir():
        raise SessionError(f"{p}: not a folder")
    for name in (META, CONFIG):
        if not (p / name).is_file():
            if is_unstarted(p):
                raise SessionError(
                    f"{p}: a run stopped before it began (no {name}); `ilgm run` with "
                    f"--out {p} starts it again (no --force needed)"
                )
            raise SessionError(f"{p}: not a complete run folder (no {name})")
    return p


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


def _damaged_part(path: Path, what: str, hint: str | None = None) -> SessionError:
    if hint is None:
        hint = _recovery_hint(path.parent.parent)
    return SessionError(f"{path}: log part is {what}; {hint}")


def read_part(path: Path, columns: list[str] | None = None, hint: str | None = None) -> pa.Table:
    """One log part, checked: a Parquet file of exactly ``LOG_SCHEMA`` (a foreign or damaged
    file is a SessionError naming it, never read as rows of nulls); ``hint``: what to do
    (default: how the run restarts from a snapshot)."""
    try:
        f = pq.ParquetFile(path, page_checksum_verification=True)
        schema = f.schema_arrow
        if not schema.equals(LOG_SCHEMA):
            missing = [n for n in LOG_SCHEMA.names if n not in schema.names]
            why = f"missing {', '.join(missing[:4])}" if missing else "other column types"
            raise _damaged_part(path, f"not a trial log of this format ({why})", hint)
        return f.read(columns=columns)
    except SessionError:
        raise
    except Exception as e:  # ArrowInvalid, OSError (truncated, empty), ...
        raise _damaged_part(path, f"damaged ({type(e).__name__}: {_short(e)})", hint) from None


def validate_log(run_dir: Path, trial: int) -> None:
    """The whole training log checked against a checkpoint at ``trial``: parts contiguous
    from 0 to ``trial``, each readable, of the log's schema, with one row per trial in order.
    A SessionError (one line) names the first problem; nothing is changed."""
    expected = 0
    for start, end, p in log_parts(run_dir):
        if start != expected:
            raise _damaged_part(p, f"not where the log goes on (trials {expected}.. missing)")
        t = read_part(p).column("trial")  # every column: each page's checksum verified
        if len(t) != end - start:
            raise _damaged_part(p, f"damaged ({len(t)} rows for trials {start}..{end - 1})")
        if len(t) and (t[0].as_py() != start or t[len(t) - 1].as_py() != end - 1):
            raise _damaged_part(p, f"damaged (its trials are not {start}..{end - 1})")
        expected = end
    if expected != trial:
        raise SessionError(
            f"{Path(run_dir) / LOG_DIR}: the trial log ends at trial {expected} but "
            f"{CHECKPOINT} is at trial {trial}; " + _recovery_hint(Path(run_dir))
        )


def log_end(run_dir: Path) -> int:
    """Trials covered by the log's valid contiguous prefix (parts from trial 0 on)."""
    expected = 0
    for start, end, p in log_parts(run_dir):
        if start != expected:
            break
        try:
            if read_part(p, ["trial"]).num_rows != end - start:
                break
        except SessionError:
            break
        expected = end
    return expected


# Each log part and test log carries the digest of the config it was made with (Parquet
# schema metadata): a deterministic identity (a seed's straight and resumed runs stay byte
# for byte alike), and a part of another run or seed, put in place, is refused by name.
PROVENANCE_KEY = b"ilgm.config_sha256"


def stamped(table: pa.Table, digest: str | None) -> pa.Table:
    """``table`` carrying ``digest`` as its provenance (unchanged when None)."""
    if digest is None:
        return table
    return table.replace_schema_metadata({PROVENANCE_KEY: digest.encode("ascii")})


def stamp_of(path: Path) -> str | None:
    """The provenance a part or test log carries (None: written before issue 25)."""
    meta = pq.read_schema(path).metadata or {}
    value = meta.get(PROVENANCE_KEY)
    return None if value is None else value.decode("ascii", "replace")


def check_provenance(run_dir: Path, digests: Sequence[str]) -> None:
    """Every log part made with one of the run's configs (``digests``: the one it began with
    and any accepted since), before anything is cut or read: one of another run is a
    SessionError naming it. Parts without a stamp (older runs) are taken as they are."""
    if not digests:
        return
    for _, _, p in log_parts(run_dir):
        try:
            stamp = stamp_of(p)
        except Exception:  # unreadable: validate_log names the damage
            continue
        if stamp is not None and stamp not in digests:
            raise SessionError(
                f"{p}: a log part of another run (made with config {stamp[:12]}, this run's "
                f"is {digests[-1][:12]}); remove it, or restore this run's part"
            )


# Checkpoints, snapshots and final weights carry the run's identity too: its run id (made
# when the run folder is, in run.json) and its config's digest, in the .npz's zip comment
# (np.load ignores it; the .npz are not byte-deterministic anyway, their members being dated).
_NPZ_STAMP = b"ilgm-run "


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


def truncate_log(run_dir: Path, trial: int) -> None:
    """Drop the log past ``trial`` (written after a checkpoint, before a crash; or past the
    snapshot a run restarts from), so that a resumed run logs those trials once. A part that
    spans ``trial`` is cut there (written as a new part, then the old one removed)."""
    for start, end, p in log_parts(run_dir):
        if start >= trial:
            p.unlink()
        elif end > trial:
            kept = read_part(p).slice(0, trial - start)
            write_parquet_atomic(part_path(run_dir, start, trial), kept)
            p.unlink()


def iter_log(
    run_dir: str | os.PathLike[str], columns: list[str] | None = None
) -> Iterator[pa.Table]:
    """The training log part by part (bounded memory for a long run), checked for gaps."""
    expected = 0
    for start, end, p in log_parts(Path(run_dir)):
        if start != expected:
            raise SessionError(f"{p}: the trial log has a gap (trials {expected}..{start - 1})")
        expected = end
        yield read_part(p, columns)


def read_trial_log(run_dir: str | os.PathLike[str], columns: list[str] | None = None) -> pa.Table:
    """The training log of a run, its parts concatenated in trial order, as a pyarrow Table
    (``.to_pylist()`` for rows, ``.column(name)`` for a column; polars and pandas read the
    part files directly). ``columns``: only these (only they are read). A folder that is no
    run, or a column the log does not have, is an error naming it (not an empty table)."""
    if not is_run_folder(run_dir):
        raise SessionError(f"{run_dir}: not a run folder (no {META})")
    if columns is not None:
        unknown = [c for c in columns if c not in LOG_SCHEMA.names]
        if unknown:
            raise SessionError(
                f"columns {unknown}: not in the trial log (its columns: "
                f"{', '.join(LOG_SCHEMA.names[:6])}, ...: ilgm.session.LOG_SCHEMA)"
            )
    tables = list(iter_log(run_dir, columns))
    if not tables:
        empty = LOG_SCHEMA.empty_table()
        return empty.select(columns) if columns is not None else empty
    return pa.concat_tables(tables)


# `ilgm physics` writes tests/NAME.physics.parquet beside a test log: not a test log itself
PHYSICS_SUFFIX = ".physics"


def _test_logs(d: Path) -> list[Path]:
    if not d.is_dir():
        return []
    return [p for p in d.glob("*.parquet") if not p.stem.endswith(PHYSICS_SUFFIX)]


def test_log_names(run_dir: str | os.PathLike[str]) -> list[str]:
    return sorted(p.stem for p in _test_logs(Path(run_dir) / TESTS_DIR))


def partial_tests(run_dir: str | os.PathLike[str]) -> dict[str, str]:
    """The test logs not known to be complete, each with why: its record (NAME.json, written
    after the log) says it stopped early (an interrupted `ilgm test`), or there is no
    readable record (killed between the two writes). A complete test is absent."""
    d = Path(run_dir) / TESTS_DIR
    out: dict[str, str] = {}
    for p in _test_logs(d):
        try:
            meta = json.loads(p.with_suffix(".json").read_text(encoding="utf-8"))
        except (OSError, ValueError):
            out[p.stem] = "partial: no record of its end"
            continue
        if not isinstance(meta, dict) or meta.get("complete") is not True:
            done = meta.get("trials", "?") if isinstance(meta, dict) else "?"
            of = meta.get("requested", "?") if isinstance(meta, dict) else "?"
            out[p.stem] = f"partial: {done} of {of} trials"
    return out


def latest_test(run_dir: str | os.PathLike[str]) -> str:
    """The name of the latest complete test log. A partial one is never taken silently: with
    only partial logs the error names them and how to take one anyway (by its name)."""
    d = Path(run_dir) / TESTS_DIR
    files = sorted(_test_logs(d), key=lambda p: p.stat().st_mtime_ns)
    if not files:
        raise SessionError(f"{run_dir}: no test logs (run `ilgm test {run_dir}`)")
    partial = partial_tests(run_dir)
    complete = [p for p in files if p.stem not in partial]
    if not complete:
        names = ", ".join(f"{n} ({why})" for n, why in sorted(partial.items()))
        raise SessionError(
            f"{run_dir}: no complete test log, only {names}; run `ilgm test {run_dir}` for "
            "a complete one, or name a partial one (--test NAME)"
        )
    return complete[-1].stem


def read_test_log(run_dir: str | os.PathLike[str], name: str | None = None) -> pa.Table:
    """A test session's log (phase "test"); ``name`` None: the latest complete one."""
    d = Path(run_dir) / TESTS_DIR
    if name is None:
        path = d / f"{latest_test(run_dir)}.parquet"
    else:
        path = d / f"{name}.parquet"
        if not path.is_file():
            known = ", ".join(test_log_names(run_dir)) or "none"
            raise SessionError(f"{path}: no such test log (known: {known})")
    return read_part(path, hint="remove it (and its .json) or test again with another --name")
