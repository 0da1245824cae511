"""The run's Parquet logs: the trial log's parts (``log/train-A-B.parquet``), checked, cut
and read back; the config digest each part and test log carries (its provenance); and the test
logs under ``tests/``.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterator, Sequence
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

try:  # POSIX; elsewhere the folder is not locked (a second writer is not detected)
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]

from ilgm.session.folder import (
    _PART_RE,
    CHECKPOINT,
    LOG_DIR,
    META,
    TESTS_DIR,
    SessionError,
    _short,
    is_run_folder,
    read_meta,
    write_parquet_atomic,
)
from ilgm.session.npz_files import _recovery_hint
from ilgm.session.records import LOG_SCHEMA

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
RUN_ID_KEY = b"ilgm.run_id"


def stamped(table: pa.Table, digest: str | None, run_id: str | None = None) -> pa.Table:
    """``table`` carrying ``digest`` (the config's) and ``run_id`` (the run's, made when its
    folder was) as its provenance (unchanged when both are None)."""
    meta = {}
    if digest is not None:
        meta[PROVENANCE_KEY] = digest.encode("ascii")
    if run_id is not None:
        meta[RUN_ID_KEY] = run_id.encode("ascii")
    return table.replace_schema_metadata(meta) if meta else table


def stamp_of(path: Path) -> str | None:
    """The config digest a part or test log carries (None: written before issue 25)."""
    meta = pq.read_schema(path).metadata or {}
    value = meta.get(PROVENANCE_KEY)
    return None if value is None else value.decode("ascii", "replace")


def run_id_of(path: Path) -> str | None:
    """The run id a part or test log carries (None: written before run ids)."""
    meta = pq.read_schema(path).metadata or {}
    value = meta.get(RUN_ID_KEY)
    return None if value is None else value.decode("ascii", "replace")


def check_provenance(run_dir: Path, digests: Sequence[str], run_id: str | None = None) -> None:
    """Every log part made with one of the run's configs (``digests``: the one it began with
    and any accepted since) and by this run (``run_id``), before anything is cut or read: one
    of another run is a SessionError naming it. Parts without a stamp (older runs) are taken
    as they are."""
    for _, _, p in log_parts(run_dir):
        try:
            stamp, rid = stamp_of(p), run_id_of(p)
        except Exception:  # unreadable: validate_log names the damage
            continue
        if digests and stamp is not None and stamp not in digests:
            raise SessionError(
                f"{p}: a log part of another run (made with config {stamp[:12]}, this run's "
                f"is {digests[-1][:12]}); remove it, or restore this run's part"
            )
        if run_id is not None and rid is not None and rid != run_id:
            raise SessionError(
                f"{p}: a log part of another run (run {rid[:12]}, this one is {run_id[:12]}, "
                "with the same config); remove it, or restore this run's part"
            )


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
    try:
        rid, own = run_id_of(path), read_meta(Path(run_dir)).get("run_id")
    except (OSError, pa.ArrowException):  # unreadable: read_part names the damage
        rid = own = None
    if rid is not None and isinstance(own, str) and rid != own:
        raise SessionError(
            f"{path}: a test log of another run (run {rid[:12]}, this one is {own[:12]}); "
            "remove it (and its .json), or test this run again"
        )
    return read_part(path, hint="remove it (and its .json) or test again with another --name")
