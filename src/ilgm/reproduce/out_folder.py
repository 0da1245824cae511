"""A reproduction's output folder: ours or refused, locked for one writer, and its results
staged and swapped in whole (``STAGED_FILES`` and figures/, a rerun's runs with them), so that
a failing or interrupted rebuild leaves the previous complete result.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

TOOL = "ilgm reproduce"


class ReproduceError(Exception):
    """A bad request (unknown experiment, an output folder that is not ours)."""


def _write_json(path: Path, data: Any) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=2, allow_nan=False) + "\n", encoding="utf-8")
    tmp.replace(path)


def _check_ours(out: Path) -> None:
    """An output folder that does not exist, is empty, or was written by ``ilgm reproduce``
    (its run.json says so): anything else is refused, never emptied (nor written to)."""
    from ilgm.session.run_folder import LOCK

    if out.exists() and not out.is_dir():
        raise ReproduceError(f"{out}: exists and is not a folder")
    if out.is_dir() and any(p.name != LOCK for p in out.iterdir()):
        meta = out / "run.json"
        try:
            ours = json.loads(meta.read_text(encoding="utf-8")).get("tool") == TOOL
        except (OSError, ValueError, AttributeError):
            ours = False
        if not ours:
            raise ReproduceError(
                f"{out}: exists, is not empty and was not written by `{TOOL}`; choose another --out"
            )


@contextlib.contextmanager
def _one_writer(out: Path) -> Iterator[None]:
    """``out`` checked ours, made, and locked for the whole of a reproduction or rebuild (the
    run folders' lock, ``RUN/.lock``): a second ``reproduce --out X`` at once is refused with
    the first one's PID instead of writing half a report beside it (issue 25)."""
    from ilgm.session.run_folder import LOCK, RunLock

    try:
        _check_ours(out)
    except ReproduceError:
        if (out / LOCK).is_file():  # another reproduction starting here: say that instead
            with RunLock(out):  # "in use by PID N" while it holds it
                pass
        raise
    out.mkdir(parents=True, exist_ok=True)
    with RunLock(out):
        _check_ours(out)  # again under the lock: what another writer left meanwhile
        yield


def _prepare(out: Path) -> None:
    _tidy(out)
    # figures/ stays as it is: the earlier report points at it until the new one replaces both
    (out / "runs").mkdir(exist_ok=True)
    (out / "extras").mkdir(exist_ok=True)


# The results written together and replaced together (issue 25): a rebuild writes them into
# OUT/.staging-PID and swaps them in when all are written, so that a failing or interrupted
# rebuild leaves the previous complete result (report, its figures, its measurements).
STAGED_FILES = ("measurements.json", "ceiling.json", "report.html")
FIGURES = "figures"
_STAGING, _REPLACED = ".staging-", ".replaced-"
# A rerun into a finished reproduction trains its runs here (runs/, extras/), not over the
# finished ones: they are swapped in with the report, so that until the new result is
# complete the previous one stays whole (its runs too: --report-only still works).
_RERUN = ".rerun"


def _pid_alive(name: str, prefix: str) -> bool:
    try:
        os.kill(int(name.removeprefix(prefix)), 0)
    except (ValueError, ProcessLookupError):
        return False
    except PermissionError:  # another user's: alive
        return True
    return int(name.removeprefix(prefix)) != os.getpid()


def _tidy(out: Path) -> None:
    """What a killed (SIGKILL) rebuild left: its staging folder is removed; old figures moved
    aside mid-swap go back if the new ones never arrived."""
    for p in out.glob(_STAGING + "*"):
        if not _pid_alive(p.name, _STAGING):
            shutil.rmtree(p, ignore_errors=True)
    shutil.rmtree(out / _RERUN, ignore_errors=True)  # under the lock: no one else's
    for p in out.glob(_REPLACED + "*"):
        if _pid_alive(p.name, _REPLACED):
            continue
        if not (out / FIGURES).exists():
            os.replace(p, out / FIGURES)
        else:
            shutil.rmtree(p, ignore_errors=True)


def _swap_runs(out: Path, work: Path) -> None:
    """A rerun's run folders and extras (``work``) in place of the earlier ones, folder by
    folder (an earlier experiment that --only kept stays); the earlier ones removed after."""
    aside = work / "earlier"
    for sub in ("runs", "extras"):
        (out / sub).mkdir(exist_ok=True)
        (aside / sub).mkdir(parents=True, exist_ok=True)
        if not (work / sub).is_dir():
            continue
        for new in sorted((work / sub).iterdir()):
            if (out / sub / new.name).exists():
                os.replace(out / sub / new.name, aside / sub / new.name)
            os.replace(new, out / sub / new.name)
    if (work / "physics.json").is_file():
        os.replace(work / "physics.json", out / "physics.json")


def _swap_in(out: Path, stage: Path, meta: Mapping[str, Any], work: Path | None = None) -> None:
    """The staged figures and files into ``out`` (and a rerun's runs, ``work``), run.json
    last; signals held back meanwhile (a few renames), and the old figures put back if a
    rename fails. ``held``, not a signal mask: joblib's threads would take the signal."""
    from ilgm.signals import held

    aside = out / f"{_REPLACED}{os.getpid()}"
    with held():
        if work is not None:
            _swap_runs(out, work)
        moved = False
        try:
            if (out / FIGURES).exists():
                os.replace(out / FIGURES, aside)
                moved = True
            os.replace(stage / FIGURES, out / FIGURES)
        except OSError:
            if moved and not (out / FIGURES).exists():
                os.replace(aside, out / FIGURES)
            raise
        for name in STAGED_FILES:
            os.replace(stage / name, out / name)
        _write_json(out / "run.json", meta)
    shutil.rmtree(aside, ignore_errors=True)
