"""The loop's standard callbacks: the trial log, weight snapshots, checkpoints, progress.

Their order matters at a checkpoint: the log part is written first and the checkpoint last,
so a checkpoint never points past the log (a crash between the two leaves a log part past
the checkpoint, which resume drops and writes again).
"""

from __future__ import annotations

import os
import sys
import time
from collections import deque
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from tqdm import tqdm

from ilgm.session.loop import Callback, TestLoop, TrainingLoop
from ilgm.session.records import LogBuffer, TrialRecord
from ilgm.session.run_folder import (
    LOG_DIR,
    META,
    WEIGHTS,
    WEIGHTS_DIR,
    part_path,
    read_meta,
    run_stamp,
    save_checkpoint,
    save_npz_atomic,
    save_snapshot,
    stamped,
    write_json_atomic,
    write_parquet_atomic,
)

__all__ = [
    "CheckpointWriter",
    "ProgressBar",
    "SuccessCounter",
    "TrialLogWriter",
    "WeightSaver",
    "standard_callbacks",
]

# run.json's status for each stop reason of a checkpoint.
STATUS = {
    "periodic": "running",
    "interrupted": "interrupted",
    "until": "stopped",
    "complete": "complete",
}


def _width() -> int:
    try:
        return os.get_terminal_size(sys.stderr.fileno()).columns
    except (OSError, ValueError):
        return 0


def config_digest(config) -> str:
    """SHA-256 of the resolved config (its TOML form): the run's config identity (issue 25),
    recorded in run.json and stamped on each log part and test log."""
    import hashlib

    return hashlib.sha256(config.dumps_toml().encode("utf-8")).hexdigest()


def now_iso() -> str:
    return datetime.now(UTC).isoformat(timespec="seconds")


class TrialLogWriter(Callback):
    """Buffers the rows and writes them as one Parquet part per checkpoint interval,
    ``log/train-START-END.parquet`` (trials START..END-1)."""

    def __init__(self, run_dir: str | Path) -> None:
        self.run_dir = Path(run_dir)
        self.buffer = LogBuffer()
        self.start = 0

    def on_start(self, loop: TrainingLoop) -> None:
        self.start = loop.trial
        self.buffer.clear()
        self.digest = config_digest(loop.config)  # each part says which config made it
        meta = read_meta(self.run_dir) if (self.run_dir / META).is_file() else {}
        self.run_id = meta.get("run_id")  # ... and which run
        (self.run_dir / LOG_DIR).mkdir(exist_ok=True)

    def on_trial(self, record: TrialRecord) -> None:
        self.buffer.append(record.row())

    def on_checkpoint(self, loop: TrainingLoop, reason: str) -> None:
        if len(self.buffer) == 0:
            return
        end = self.start + len(self.buffer)
        if end != loop.trial:  # one row per trial, none lost: never commit a checkpoint past it
            raise RuntimeError(f"the trial log holds {end} trials, the loop {loop.trial}")
        table = stamped(
            self.buffer.table(), getattr(self, "digest", None), getattr(self, "run_id", None)
        )
        write_parquet_atomic(part_path(self.run_dir, self.start, end), table)
        self.buffer.clear()
        self.start = end


class WeightSaver(Callback):
    """Weights every ``every`` trials (weightSave) as ``weights/trial-N.npz`` with the loop's
    state at that trial beside them (``trial-N.json``: the pair is a checkpoint, for
    ``resume(from_snapshot=True)``), and the final weights as ``weights.npz`` when the run
    completes (``Learner.load`` reads both .npz)."""

    def __init__(self, run_dir: str | Path, every: int) -> None:
        self.run_dir = Path(run_dir)
        self.every = int(every)
        self.loop: TrainingLoop | None = None
        self.stamp: dict[str, str] | None = None

    def on_start(self, loop: TrainingLoop) -> None:
        self.loop = loop
        # the run's identity, carried by each weights file (issue 25)
        self.stamp = run_stamp(read_meta(self.run_dir), config_digest(loop.config))
        (self.run_dir / WEIGHTS_DIR).mkdir(exist_ok=True)

    def on_trial(self, record: TrialRecord) -> None:
        n = record.trial + 1
        if n % self.every == 0 and self.loop is not None:
            # on_trial comes after the loop's advance: its state is the one at trial n.
            state, weights = self.loop.state_dict(), self.loop.learner.get_state()
            save_snapshot(self.run_dir, n, state, weights, self.stamp)

    def on_checkpoint(self, loop: TrainingLoop, reason: str) -> None:
        if reason == "complete":  # before the checkpoint says "complete"
            save_npz_atomic(self.run_dir / WEIGHTS, loop.learner.get_state(), self.stamp)


class CheckpointWriter(Callback):
    """``checkpoint.npz`` (loop state + weights) at every checkpoint event, and run.json's
    status, trials done and elapsed time."""

    def __init__(self, run_dir: str | Path) -> None:
        self.run_dir = Path(run_dir)
        self._t0 = time.perf_counter()
        self._elapsed0 = 0.0

    def on_start(self, loop: TrainingLoop) -> None:
        self._t0 = time.perf_counter()
        meta = read_meta(self.run_dir)
        self._elapsed0 = float(meta.get("elapsed_s", 0.0))
        self.stamp = run_stamp(meta, config_digest(loop.config))

    def on_checkpoint(self, loop: TrainingLoop, reason: str) -> None:
        stamp = getattr(self, "stamp", None)
        save_checkpoint(self.run_dir, loop.state_dict(), loop.learner.get_state(), stamp)
        meta = read_meta(self.run_dir)
        meta.update(
            status=STATUS[reason],
            trials_done=loop.trial,
            updated=now_iso(),
            elapsed_s=round(self._elapsed0 + time.perf_counter() - self._t0, 3),
        )
        write_json_atomic(self.run_dir / META, meta)


class SuccessCounter(Callback):
    """Counts this session's trials and successes, and keeps the last ``window`` outcomes."""

    def __init__(self, window: int = 200) -> None:
        self.trials = 0
        self.successes = 0
        self.recent: deque[bool] = deque(maxlen=window)
        self.t0 = time.perf_counter()
        self.elapsed = 0.0

    def on_start(self, loop: Any) -> None:
        self.t0 = time.perf_counter()

    def on_trial(self, record: TrialRecord) -> None:
        self.trials += 1
        self.successes += bool(record.success)
        self.recent.append(bool(record.success))

    def on_end(self, loop: Any) -> None:
        self.elapsed = time.perf_counter() - self.t0

    @property
    def recent_rate(self) -> float:
        return sum(self.recent) / len(self.recent) if self.recent else float("nan")


class ProgressBar(Callback):
    """A tqdm bar on stderr: trials done, trials/s, the success rate over the last ``window``
    trials. Where stderr is not a terminal (a log file, CI, a pipe), a plain line every
    ``every_s`` seconds instead (issue 30: no silence outside a terminal) and one at the end
    if any was written. Off when ``disable`` is True; ``lines`` forces (True) or refuses
    (False) the lines in place of the bar (None: by whether stderr is a terminal)."""

    def __init__(
        self,
        window: int = 200,
        disable: bool | None = None,
        desc: str | None = None,
        *,
        lines: bool | None = None,
        every_s: float = 5.0,
    ):
        self.window = window
        self.disable = bool(disable)
        self.lines = (not sys.stderr.isatty()) if lines is None else lines
        self.every_s = float(every_s)
        self.desc = desc
        self.bar: tqdm | None = None
        self.recent: deque[bool] = deque(maxlen=window)
        self._loop: TrainingLoop | TestLoop | None = None
        self._t0 = self._last = 0.0
        self._first = 0
        self._said = False

    def on_start(self, loop: TrainingLoop | TestLoop) -> None:
        if self.disable:
            return
        if self.lines:
            self._loop = loop
            self._t0 = self._last = time.monotonic()
            self._first = loop.trial
            self._said = False
            return
        known = _width() > 0
        self.bar = tqdm(
            total=loop.total,
            initial=loop.trial,
            desc=self.desc or loop.phase,
            unit="trial",
            file=sys.stderr,
            # A terminal that reports its size as 0 x 0 would get no bar: assume 100 x 24.
            dynamic_ncols=known,
            ncols=None if known else 100,
            nrows=None if known else 24,
        )

    def _line(self, done: int) -> None:
        loop = self._loop
        now = time.monotonic()
        rate = (done - self._first) / max(now - self._t0, 1e-9)
        total = loop.total if loop is not None else done
        share = f" ({100 * done / total:.0f}%)" if total else ""
        success = ""
        if self.recent:
            pct = 100.0 * sum(self.recent) / len(self.recent)
            success = f", success(last {len(self.recent)}) {pct:.1f}%"
        desc = self.desc or (loop.phase if loop is not None else "trials")
        print(
            f"{desc}: {done}/{total} trials{share}, {rate:.0f} trials/s{success}",
            file=sys.stderr,
            flush=True,
        )
        self._last = now
        self._said = True

    def on_trial(self, record: TrialRecord) -> None:
        self.recent.append(bool(record.success))
        if self._loop is not None:
            if time.monotonic() - self._last >= self.every_s:
                self._line(record.trial + 1)
            return
        if self.bar is None:
            return
        self.bar.update(1)
        if record.trial % 20 == 0:  # formatting every trial would cost more than tqdm itself
            rate = 100.0 * sum(self.recent) / len(self.recent)
            self.bar.set_postfix_str(f"success(last {len(self.recent)}) {rate:.1f}%", refresh=False)

    def on_end(self, loop: TrainingLoop | TestLoop) -> None:
        if self._loop is not None:
            if self._said:
                self._line(loop.trial)
            self._loop = None
        if self.bar is not None:
            self.bar.close()
            self.bar = None


def standard_callbacks(run_dir: Path, weight_save: int) -> list[Callback]:
    """The run folder's writers, in the order a checkpoint needs (see the module doc)."""
    return [TrialLogWriter(run_dir), WeightSaver(run_dir, weight_save), CheckpointWriter(run_dir)]
