"""The run folder itself: its file names, the atomic writes every file goes through, the
writer's lock (``RunLock``) and run.json (what ran, and whether the folder is a run's).

The layout and the folder's guarantees are in ``ilgm.session.run_folder``; the checkpoint and
weight files are in ``ilgm.session.npz_files``, the trial and test logs in
``ilgm.session.log_files``.
"""

from __future__ import annotations

import json
import os
import re
import secrets
import zipfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

try:  # POSIX; elsewhere the folder is not locked (a second writer is not detected)
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]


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

# Checkpoints, snapshots and final weights carry the run's identity (``npz_files``): its run
# id (made when the run folder is, in run.json) and its config's digest, in the .npz's zip
# comment (np.load ignores it; the .npz are not byte-deterministic anyway, their members
# being dated).
_NPZ_STAMP = b"ilgm-run "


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
