"""Which code made a committed number (issue 24): a manifest per results folder.

Every results folder (a reproduction, a study's output) holds ``provenance.json``: for each
result file in it (and in its subfolders that hold no manifest of their own), the file's
SHA-256, the source digest of the ``ilgm`` package that made it (``source_digest``, as a
reproduction's run.json has it), the commit, and the command. A manifest rather than a stamp
inside each file because the results are of every kind (JSON, Markdown, CSV, Parquet, PNG,
HTML, the 2002 simulator's gzipped dumps): one place to read and check them all, and the file's
own hash shows when it was edited after it was recorded.

``ilgm provenance`` lists the files that are not current: made by other code (stale), made by
code no one recorded (before these manifests), edited since, or not recorded at all.
``ilgm provenance --record FOLDER --command "..."`` records a folder a study has just written;
``ilgm reproduce`` records its own folder when it completes.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

MANIFEST = "provenance.json"
TOOL = "ilgm provenance"
# What is code, not a result: the scripts that make results carry no manifest entry.
CODE_SUFFIXES = frozenset({".py", ".java", ".sh", ".patch"})
CODE_NAMES = frozenset({"gnuplot", "MANIFEST.tsv"})
# A result made by no version of this package (the 2002 simulator's own dumps): never stale
# by our digest, only checked for edits.
EXTERNAL = "external"
# What a reproduction folder keeps that is working state, not a committed result.
WORKING_DIRS = frozenset({"runs", "extras", "__pycache__"})


def package_root() -> Path:
    return Path(__file__).resolve().parent


def source_digest() -> str:
    """SHA-256 of the installed ilgm package's files (relative path and content, sorted):
    which code made a result, so that a result is reused or called current only by the same
    code."""
    root = package_root()
    h = hashlib.sha256()
    for f in sorted(root.rglob("*")):
        cache = "__pycache__" in f.parts or f.suffix in (".pyc", ".nbi", ".nbc")
        if f.is_file() and not cache:
            h.update(f.relative_to(root).as_posix().encode())
            h.update(b"\0")
            h.update(f.read_bytes())
    return h.hexdigest()


def code_commit() -> str | None:
    """The git commit of the package's checkout, ``+dirty`` when its source differs from it;
    None outside a checkout (an installed wheel): the digest is then the only name."""
    root = package_root()
    try:
        head = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=10,
        )
        if head.returncode != 0:
            return None
        dirty = subprocess.run(
            ["git", "-C", str(root), "status", "--porcelain", "--", "."],
            capture_output=True,
            text=True,
            timeout=10,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return head.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")


def stamp(command: str) -> dict[str, Any]:
    """The code that makes a result now: digest, commit, command, time."""
    return {
        "source_sha256": source_digest(),
        "commit": code_commit(),
        "command": command,
        "recorded": datetime.now(UTC).isoformat(timespec="seconds"),
    }


def file_sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def is_result(path: Path) -> bool:
    """A result: anything but code, the manifest, and a folder's README (prose written by
    hand about the results beside it, whose numbers come from those files)."""
    return not (
        path.name in (MANIFEST, "README.md")
        or path.suffix in CODE_SUFFIXES
        or path.name in CODE_NAMES
        or path.name.startswith(".")
    )


def result_files(folder: Path) -> Iterator[Path]:
    """The result files a manifest in ``folder`` covers: its own and its subfolders', except
    subfolders with a manifest of their own and a reproduction's working state."""
    for entry in sorted(folder.iterdir()):
        if entry.is_dir():
            if entry.name in WORKING_DIRS or entry.name.startswith("."):
                continue
            if (entry / MANIFEST).is_file():
                continue
            yield from result_files(entry)
        elif entry.is_file() and is_result(entry):
            yield entry


def read_manifest(folder: Path) -> dict[str, Any]:
    path = folder / MANIFEST
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return {"tool": TOOL, "files": {}}
    except (OSError, ValueError) as e:
        raise ProvenanceError(f"{path}: not a readable manifest ({e})") from None
    if not isinstance(data, dict) or not isinstance(data.get("files"), dict):
        raise ProvenanceError(f"{path}: not a manifest of `{TOOL}` (no 'files' table)")
    return data


class ProvenanceError(ValueError):
    """A manifest that cannot be read, or a folder that cannot be recorded."""


def _write_json(path: Path, data: Any) -> None:
    tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    os.replace(tmp, path)


def record(
    folder: str | os.PathLike[str],
    command: str,
    files: Iterable[str | os.PathLike[str]] | None = None,
    made_by: dict[str, Any] | None = None,
) -> Path:
    """Record ``files`` of ``folder`` (default: every result file it covers) as made now by
    this code and ``command`` (or by ``made_by``, a stamp of earlier or external code).
    Entries of other files stay; the manifest is replaced whole (atomically)."""
    folder = Path(folder)
    if not folder.is_dir():
        raise ProvenanceError(f"{folder}: no such folder to record")
    chosen = list(result_files(folder)) if files is None else [folder / Path(f) for f in files]
    for f in chosen:
        if not f.is_file():
            raise ProvenanceError(f"{f}: no such file to record")
    base = dict(made_by) if made_by is not None else stamp(command)
    manifest = read_manifest(folder)
    manifest["tool"] = TOOL
    for f in chosen:
        manifest["files"][f.relative_to(folder).as_posix()] = {**base, "sha256": file_sha256(f)}
    _write_json(folder / MANIFEST, manifest)
    return folder / MANIFEST


@dataclass(frozen=True)
class Status:
    path: Path
    state: str  # current | external | stale | unknown-code | edited | unrecorded
    detail: str = ""

    @property
    def ok(self) -> bool:
        return self.state in ("current", "external")


def _manifest_folders(root: Path) -> Iterator[Path]:
    """Every folder that owns files under ``root``: those with a manifest, and ``root``."""
    yield root
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = sorted(d for d in dirnames if d not in WORKING_DIRS and not d.startswith("."))
        if MANIFEST in filenames and Path(dirpath) != root:
            yield Path(dirpath)


def check(roots: Sequence[str | os.PathLike[str]], digest: str | None = None) -> list[Status]:
    """The state of every result file under ``roots`` against the code installed now."""
    digest = digest or source_digest()
    out: list[Status] = []
    for root in map(Path, roots):
        if not root.is_dir():
            raise ProvenanceError(f"{root}: no such folder to check")
        for folder in _manifest_folders(root):
            entries = read_manifest(folder)["files"]
            for f in result_files(folder):
                e = entries.get(f.relative_to(folder).as_posix())
                out.append(_status(f, e, digest))
    return out


def _status(path: Path, entry: dict[str, Any] | None, digest: str) -> Status:
    if entry is None:
        return Status(path, "unrecorded", "no entry in a provenance.json")
    if entry.get("sha256") != file_sha256(path):
        return Status(path, "edited", f"changed since {entry.get('recorded', '?')}")
    made = entry.get("source_sha256")
    commit = entry.get("commit") or entry.get("committed_in") or "?"
    if made == EXTERNAL:
        return Status(path, "external", entry.get("command", ""))
    if made is None:
        return Status(path, "unknown-code", f"code not recorded (committed in {commit[:12]})")
    if made != digest:
        return Status(path, "stale", f"made by {made[:12]} (commit {commit[:12]})")
    return Status(path, "current", f"commit {commit[:12]}")


def default_roots(start: Path | None = None) -> list[Path]:
    """docs/results and studies of the checkout the command runs in."""
    start = (start or Path.cwd()).resolve()
    for base in (start, *start.parents):
        roots = [base / "docs" / "results", base / "studies"]
        if all(r.is_dir() for r in roots):
            return roots
    raise ProvenanceError(
        f"{start}: no docs/results and studies here or above: name the folders to check"
    )


# ---------------------------------------------------------------- the command


def add_subparser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "provenance",
        help="list the committed results not made by the installed code (stale), or record one",
        description=(
            "Without --record: list every result file under FOLDERs (default: docs/results "
            "and studies of this checkout) that the installed code did not make: stale (other "
            "code), code not recorded, edited since recorded, or not recorded. With --record: "
            "record FOLDER's result files as made now by this code and COMMAND."
        ),
    )
    p.add_argument("folders", nargs="*", type=Path, metavar="FOLDER")
    p.add_argument("--record", type=Path, metavar="FOLDER", help="record this folder's results")
    p.add_argument("--command", dest="made_by", help="with --record: the command that made them")
    p.add_argument("--all", action="store_true", help="list the current files too")
    p.add_argument(
        "--check", action="store_true", help="exit 1 when any file is not current (for CI)"
    )
    p.set_defaults(func=_cmd_provenance)


def _shown(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def _cmd_provenance(args: argparse.Namespace) -> int:
    try:
        if args.record is not None:
            if not args.made_by:
                raise ProvenanceError("--record needs --command: the command that made them")
            path = record(args.record, args.made_by)
            n = len(read_manifest(args.record)["files"])
            print(f"{path}: {n} files recorded as made by {source_digest()[:12]}")
            return 0
        roots = args.folders or default_roots()
        statuses = check(roots)
    except ProvenanceError as e:
        print(f"ilgm provenance: error: {e}", file=sys.stderr)
        return 2
    counts: dict[str, int] = {}
    for s in statuses:
        counts[s.state] = counts.get(s.state, 0) + 1
        if args.all or not s.ok:
            print(f"{s.state:13} {_shown(s.path)}  {s.detail}")
    summary = ", ".join(f"{n} {state}" for state, n in sorted(counts.items()))
    shown = ", ".join(_shown(Path(r)) for r in roots)
    print(f"{len(statuses)} result files under {shown}: {summary}")
    return 1 if args.check and any(not s.ok for s in statuses) else 0
