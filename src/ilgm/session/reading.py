"""Reading a run folder back: ``load_run`` (its config, metadata and learner) and
``summarize`` (``RunInfo``, what ``ilgm summary`` prints).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from functools import cached_property
from itertools import pairwise
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc

from ilgm.config import SimulationConfig
from ilgm.experiments.conditions import Condition, make_learner, training_conditions
from ilgm.learn import Learner
from ilgm.naming import arg
from ilgm.session.run_folder import (
    CHECKPOINT,
    CONFIG,
    WEIGHTS,
    SessionError,
    check_run_folder,
    foreign_npz,
    iter_log,
    load_checkpoint,
    partial_tests,
    read_meta,
    read_test_log,
    read_trial_log,
    run_identity,
    test_log_names,
)
from ilgm.session.run_setup import _clip, _config_changed, _fmt, config_changes


@dataclass
class Run:
    """A run folder loaded: its config, metadata, and a learner holding the final weights
    (or, for an unfinished run, those of its last checkpoint)."""

    path: Path
    config: SimulationConfig
    meta: dict[str, Any]
    learner: Learner
    trials_done: int
    weights_path: Path

    @property
    def complete(self) -> bool:
        return self.trials_done >= self.config.MAXBABBLE

    @cached_property
    def log(self) -> pa.Table:
        """The training log (read on first use)."""
        return read_trial_log(self.path)

    @cached_property
    def conditions(self) -> list[Condition]:
        return training_conditions(self.config)

    def test_log(self, name: str | None = None) -> pa.Table:
        return read_test_log(self.path, name)

    @property
    def test_names(self) -> list[str]:
        return test_log_names(self.path)


@dataclass(frozen=True)
class RunInfo:
    """``summarize``'s view of a run; ``str()`` is the text ``ilgm summary`` prints."""

    path: Path
    experiment: str
    seed: int
    status: str
    trials_done: int
    total: int
    successes: int
    blocks: list[tuple[int, int, int]]  # (first trial, last trial + 1, successes)
    weights_path: Path
    config_path: Path
    key_values: dict[str, str]
    tests: list[str]
    elapsed_s: float | None
    grasp_classes: dict[str, int] = field(default_factory=dict)
    partial_tests: dict[str, str] = field(default_factory=dict)  # name -> why not complete
    # successModel physics: MuJoCo's verdicts over the log (held, lifted, median slip of the
    # lifted in mm, the most E_min of a lifted grasp); None under the criterion
    physics: dict[str, float] | None = None

    @property
    def success_rate(self) -> float:
        return self.successes / self.trials_done if self.trials_done else float("nan")

    def __str__(self) -> str:
        lines = [f"run       {self.path}  ({self.experiment}, seed {self.seed})"]
        took = f", {self.elapsed_s:.1f} s" if self.elapsed_s else ""
        lines.append(f"status    {self.status}: {self.trials_done} of {self.total} trials{took}")
        if self.trials_done and self.physics is not None:  # MuJoCo's verdict first (issue 30)
            p = self.physics
            slip = "" if p["slip_mm"] is None else f", median slip {p['slip_mm']:.1f} mm"
            lines.append(
                f"physics   held and lifted in MuJoCo (the success): {int(p['lifted'])} of "
                f"{self.trials_done}; held then dropped {int(p['held'] - p['lifted'])}{slip}"
            )
        if self.trials_done:
            judge = " (MuJoCo's verdict)" if self.physics is not None else ""
            lines.append(
                f"success   {100 * self.success_rate:.1f}% overall "
                f"({self.successes} of {self.trials_done}){judge}"
            )
            lines.append("  trials              success")
            for a, b, s in self.blocks:
                rate = s / (b - a)
                bar = "#" * round(40 * rate)
                lines.append(f"  {f'{a + 1}-{b}':<17} {100 * rate:6.1f}%  {bar}")
            classes = ", ".join(f"{k} {v}" for k, v in self.grasp_classes.items())
            if classes:
                lines.append(f"grasps    {classes}")
        lines.append(f"weights   {self.weights_path}")
        lines.append(f"config    {self.config_path}")
        items = [f"{k} {v}" for k, v in self.key_values.items()]
        for i in range(0, len(items), 4):
            lines.append("  " + "   ".join(items[i : i + 4]))
        if self.tests:
            marked = [
                f"{t} ({self.partial_tests[t]})" if t in self.partial_tests else t
                for t in self.tests
            ]
            lines.append(f"tests     {', '.join(marked)}")
        return "\n".join(lines)


# -- reading runs ----------------------------------------------------------------------------


def load_run(run_dir: str | os.PathLike[str]) -> Run:
    """A run folder's config, metadata and learner (final weights, or the last checkpoint's
    for an unfinished run). The log is read on first use of ``Run.log``."""
    out = check_run_folder(run_dir)
    meta = read_meta(out)
    try:
        cfg = SimulationConfig.from_toml(out / CONFIG)
    except Exception as e:  # ConfigError, UnicodeDecodeError, ...
        raise SessionError(
            f"{out / CONFIG}: cannot read the run's config ({e}); restore it from a copy"
        ) from None
    changes = config_changes(meta, cfg)
    if changes:  # its log, weights and tests were made with the other values
        raise _config_changed(out, changes)
    learner = make_learner(cfg)
    if not (out / CHECKPOINT).is_file():  # killed before its first checkpoint
        return Run(out, cfg, meta, learner, 0, out / CHECKPOINT)
    identity = run_identity(meta)
    state, weights = load_checkpoint(out / CHECKPOINT, identity)
    trials_done = int(state.get("trial", 0))
    if trials_done >= cfg.MAXBABBLE and (out / WEIGHTS).is_file():
        path = out / WEIGHTS
        again = f"`ilgm resume {out}` writes them again from the checkpoint"
        why = foreign_npz(path, identity)
        if why is not None:
            raise SessionError(f"{path}: not this run's final weights ({why}); {again}")
        try:
            learner.load(path)
        except Exception as e:
            raise SessionError(
                f"{path}: not this run's final weights (damaged, or another run's: "
                f"{type(e).__name__}); `ilgm resume {out}` writes them again from the checkpoint"
            ) from None
    else:
        try:
            learner.set_state(weights)
        except ValueError as e:
            raise SessionError(
                f"{out / CHECKPOINT}: does not fit the run's config ({_clip(e)}); "
                + arg(
                    f"resume({str(out)!r}, from_snapshot=True)",
                    f"`ilgm resume --from-snapshot {out}`",
                )
                + " restarts from a snapshot"
            ) from None
        path = out / CHECKPOINT
    return Run(out, cfg, meta, learner, trials_done, path)


def _physics_counts(path: Path) -> dict[str, float | None]:
    """MuJoCo's verdicts over a run's log: trials held, held and lifted, the lifted's median
    slip in mm."""
    held = lifted = 0
    slips: list[np.ndarray] = []
    for part in iter_log(path, columns=["held", "lifted", "slip_mm"]):
        h = np.asarray(part.column("held").fill_null(False).to_numpy(zero_copy_only=False))
        lf = np.asarray(part.column("lifted").fill_null(False).to_numpy(zero_copy_only=False))
        held += int(h.sum())
        lifted += int(lf.sum())
        sl = part.column("slip_mm").to_numpy(zero_copy_only=False).astype(float)
        slips.append(sl[lf.astype(bool) & np.isfinite(sl)])
    s = np.concatenate(slips) if slips else np.zeros(0)
    return {"held": held, "lifted": lifted, "slip_mm": float(np.median(s)) if s.size else None}


def summarize(run_dir: str | os.PathLike[str], blocks: int = 10) -> RunInfo:
    """Trials done, the success rate in ``blocks`` equal blocks of trials, the weights file,
    the config and its key values."""
    run = load_run(run_dir)
    cfg = run.config
    # Part by part, two columns (bounded memory however long the run): the success flags
    # (one byte a trial) and the grasp classes counted as they come.
    flags: list[np.ndarray] = []
    classes: dict[str, int] = {}
    for part in iter_log(run.path, columns=["success", "grasp_class"]):
        col = part.column("success").to_numpy(zero_copy_only=False)
        flags.append(np.asarray(col, dtype=bool))
        for item in pc.value_counts(part.column("grasp_class")).to_pylist():
            c = item["values"]
            if c is not None and c != "none":
                classes[c] = classes.get(c, 0) + int(item["counts"])
    success = np.concatenate(flags) if flags else np.zeros(0, dtype=bool)
    physics = _physics_counts(run.path) if cfg.successModel == "physics" else None
    n = len(success)
    k = max(1, min(int(blocks), n)) if n else 0
    edges = [round(i * n / k) for i in range(k + 1)] if k else []
    block_rows = [(a, b, int(success[a:b].sum())) for a, b in pairwise(edges) if b > a]
    key = {
        "MAXBABBLE": cfg.MAXBABBLE,
        "MAXREACH": cfg.MAXREACH,
        "MAXROTATE": cfg.MAXROTATE,
        "weightSave": cfg.weightSave,
        "Randomness": cfg.Randomness,
        "costThreshold": cfg.costThreshold,
        "negReinforcement": cfg.negReinforcement,
        "palmThreshold": cfg.palmThreshold,
        "Reach2Target": cfg.Reach2Target,
        "eta": cfg.eta,
        "sigma2": cfg.sigma2,
        "autoPalm": "on" if cfg.autoPalm else "off",
        "H": cfg.loc_shape,
        "R": cfg.rot_shape,
        "V": cfg.vf_code_len,
        "A": f"{cfg.affordance_size} ({cfg.affordance})",
        "objectType": cfg.objectType,
        "table": cfg.table,
        "conditions": len(run.conditions),
        "profile": cfg.profile,
        **cfg.switches_off_profile(),  # the switches set otherwise than the profile (D17)
    }
    status = run.meta.get("status", "?")
    return RunInfo(
        path=run.path,
        experiment=run.meta.get("experiment", "?"),
        seed=int(cfg.seed),
        status=status,
        trials_done=run.trials_done,
        total=cfg.MAXBABBLE,
        successes=int(success.sum()),
        blocks=block_rows,
        weights_path=run.weights_path,
        config_path=run.path / CONFIG,
        key_values={k: _fmt(v) for k, v in key.items()},
        tests=run.test_names,
        partial_tests=partial_tests(run.path),
        elapsed_s=run.meta.get("elapsed_s"),
        physics=physics,
        grasp_classes=classes,
    )
