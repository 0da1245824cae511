"""Why a trained learner's distributions stay flat (issue 31, item 1): ``ilgm diagnose RUN``.

For a run folder, per layer (V, H, R), per input condition (SE4: per grid node) and per
saved weight snapshot (the initial weights, every ``weights/trial-N.npz``, the final
weights), with the layer's own activation and with the other one (eq. 7 against footnote 1's
softmax at the same net inputs):

- the peak probability against uniform (peak x n: 1 uniform, n a single unit),
- the entropy in bits and against log2 n (1 uniform, 0 one unit),
- the mass on the units of plans that held (the run's own training log: the units of its
  successful trials at that condition, over the whole run) against their share of the layer,
- the units rectified to zero (net input <= 0: eq. 6's [.]^+ leaves them no probability).

And, from the log, the budget per condition (trials, reaches, distinct Hand Position units
tried, successes), and from the weights their scale against the per-trial step (eta_xy, rs_neg):
how many rewards of 1 the largest weight holds above its start, how many failures it takes to
drive a fresh weight to eq. 6's zero. The R layer's distribution is its marginal over V's and
H's distributions (``Learner.wrist_rotation_marginal``). The figure is in
``ilgm.analysis.concentration_figure``.
"""

from __future__ import annotations

import dataclasses
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["LAYERS", "diagnose", "format_report", "layer_measures", "write_report"]

LAYERS: tuple[str, ...] = ("V", "H", "R")
_UNIT = {"V": "v_index", "H": "h_index", "R": "r_index"}
_RATE = {"V": "eta_AV", "H": "eta_AH", "R": "eta"}
_MATRIX_RATE = {"W_AV": "eta_AV", "W_AH": "eta_AH", "W_VR": "eta_VR", "W_HR": "eta_HR"}


def layer_measures(p: np.ndarray, held: np.ndarray | None = None) -> dict[str, float]:
    """Peak x n, entropy (bits, and over log2 n) of distribution ``p``; with ``held`` (unit
    numbers), the mass on them and their share of the layer (the mass a uniform layer gives)."""
    p = np.asarray(p, dtype=float).ravel()
    n = p.size
    nz = p[p > 0.0]
    bits = float(-(nz * np.log2(nz)).sum())
    out = {
        "peak_x_n": float(p.max() * n),
        "entropy_bits": bits,
        "entropy_ratio": bits / math.log2(n) if n > 1 else 0.0,
    }
    if held is not None and len(held):
        out["held_mass"] = float(p[np.asarray(held, dtype=int)].sum())
        out["held_chance"] = len(held) / n
    return out


def _training_randomness(cfg) -> float:
    from ilgm.experiments.conditions import training_randomness

    return training_randomness(cfg)


def _other_activation(cfg) -> str:
    return "softmax" if cfg.layerActivation == "eq7" else "eq7"


def _snapshots(run) -> list[tuple[int, dict[str, np.ndarray]]]:
    """(trial, weights): the initial weights, each snapshot, the final (or last checkpoint's)."""
    from ilgm.experiments.conditions import make_learner
    from ilgm.session.run_folder import load_snapshot, run_identity, snapshots

    out = [(0, make_learner(run.config).get_state())]
    identity = run_identity(run.meta)
    for trial, path in snapshots(run.path):
        if 0 < trial <= run.trials_done:
            out.append((trial, load_snapshot(path, identity)[1]))
    if run.trials_done > out[-1][0]:
        out.append((run.trials_done, run.learner.get_state()))
    return out


def _log_units(run) -> dict[str, Any]:
    """Per condition index: its trials, reaches, distinct units tried and held, successes."""
    cols = ["condition_index", "visit", "reach", "v_index", "h_index", "r_index", "success"]
    log = run.log.select(cols) if run.log.num_rows else None
    n_cond = len(run.conditions)
    per: list[dict[str, Any]] = [
        {"trials": 0, "reaches": 0, "successes": 0, "tried": {}, "held": {}} for _ in range(n_cond)
    ]
    if log is None:
        return {"per": per}
    data = {k: np.asarray(log.column(k).to_numpy(zero_copy_only=False)) for k in cols}
    ok = data["success"].astype(bool)
    for c in range(n_cond):
        at = data["condition_index"] == c
        rec = per[c]
        rec["trials"] = int(at.sum())
        rec["reaches"] = len(
            {(int(v), int(r)) for v, r in zip(data["visit"][at], data["reach"][at], strict=True)}
        )
        rec["successes"] = int((at & ok).sum())
        for layer, col in _UNIT.items():
            vals = data[col]
            if vals.dtype == object:  # R absent (SE1a): all None
                continue
            rec["tried"][layer] = np.unique(vals[at]).astype(int)
            rec["held"][layer] = np.unique(vals[at & ok]).astype(int)
    return {"per": per}


def _distributions(learner, a: np.ndarray) -> dict[str, np.ndarray]:
    out = {
        "V": learner.virtual_finger_distribution(a).flat,
        "H": learner.hand_position_distribution(a).flat,
    }
    if learner.has_wrist_rotation:
        out["R"] = learner.wrist_rotation_marginal(a).flat
    return out


def _net_inputs(learner, a: np.ndarray) -> dict[str, np.ndarray]:
    """V's and H's net inputs (eq. 6), and R's from A (eq. 10's W_AR A)."""
    out = {"V": learner.W_AV @ a, "H": learner.W_AH @ a}
    if learner.has_wrist_rotation:
        out["R"] = learner.W_AR @ a
    return out


def _weight_scale(learner, initial: dict[str, np.ndarray], rs_neg: float) -> list[dict]:
    """Each matrix against its step: entries, start, rate, quantiles, the share pushed below
    the start and to <= 0, the rewards of 1 its top weight holds, failures to zero a start."""
    rows = []
    for name, w in learner.get_state().items():
        if not name.startswith("W_"):
            continue
        rate = float(getattr(learner, _MATRIX_RATE.get(name, "eta_AR")))
        w0 = float(np.median(initial[name]))
        rows.append(
            {
                "matrix": name,
                "entries": int(w.size),
                "start": w0,
                "rate": rate,
                "min": float(w.min()),
                "median": float(np.median(w)),
                "max": float(w.max()),
                "below_start": float((w < initial[name] - 1e-15).mean()),
                "at_or_below_zero": float((w <= 0.0).mean()),
                "top_rewards": float((w.max() - w0) / rate),
                "failures_to_zero": float(w0 / (rate * abs(rs_neg))) if rs_neg else math.inf,
            }
        )
    return rows


def diagnose(run_dir: str | os.PathLike[str], temperature: float | None = None) -> dict[str, Any]:
    """The diagnostic of run folder ``run_dir`` as a JSON-ready dict (``format_report`` prints
    it). ``temperature``: the softmax's (softmaxTemperature units) for the comparison; default
    the run's own softmaxTemperature."""
    from ilgm.experiments.conditions import make_learner
    from ilgm.session.api import load_run

    run = load_run(run_dir)
    cfg = run.config
    temp = float(cfg.softmaxTemperature if temperature is None else temperature)
    own = make_learner(cfg)
    other_cfg = cfg.with_overrides(
        {"layerActivation": _other_activation(cfg), "softmaxTemperature": temp}, "diagnose"
    )
    other = make_learner(other_cfg)
    snaps = _snapshots(run)
    units = _log_units(run)["per"]
    layers = [x for x in LAYERS if x != "R" or own.has_wrist_rotation]
    sizes = {"V": own.virtual_finger.size, "H": own.hand_position.size}
    if own.has_wrist_rotation:
        sizes["R"] = own.wrist_rotation.size
    conditions = []
    for c, cond in enumerate(run.conditions):
        rec = units[c]
        conditions.append(
            {
                "index": c,
                "label": cond.label,
                "location": None if cond.location is None else list(cond.location),
                "tilt": cond.tilt,
                "trials": rec["trials"],
                "reaches": rec["reaches"],
                "successes": rec["successes"],
                "distinct_tried": {k: int(len(v)) for k, v in rec["tried"].items()},
                "distinct_held": {k: int(len(v)) for k, v in rec["held"].items()},
                "snapshots": [],
            }
        )
    snapshots_out = []
    for trial, weights in snaps:
        own.set_state(weights)
        other.set_state(weights)
        for c, cond in enumerate(run.conditions):
            a = np.asarray(cond.affordance, dtype=float)
            p_own, p_other = _distributions(own, a), _distributions(other, a)
            nets = _net_inputs(own, a)
            entry: dict[str, Any] = {"trial": trial}
            for layer in layers:
                held = units[c]["held"].get(layer)
                m = layer_measures(p_own[layer], held)
                m["rectified"] = float((nets[layer] <= 0.0).mean())
                rate = float(getattr(own, _RATE[layer]))
                # eq. 7's sensitivity at a net input x is d log p / dx = 1 / x, a softmax's at
                # T = x: eq. 7 acts as a softmax at the mean net input (in rate units).
                m["eq7_temperature"] = float(np.mean(np.maximum(nets[layer], 0.0)) / rate)
                m["other"] = layer_measures(p_other[layer], held)
                entry[layer] = m
            conditions[c]["snapshots"].append(entry)
        snapshots_out.append(
            {"trial": trial, "weights": _weight_scale(own, snaps[0][1], cfg.negReinforcement)}
        )
    return {
        "run": str(run.path),
        "experiment": run.meta.get("experiment", "?"),
        "seed": int(cfg.seed),
        "profile": cfg.profile,
        "trials_done": int(run.trials_done),
        "layers": layers,
        "sizes": sizes,
        "learner": {
            "layerActivation": cfg.layerActivation,
            "compared_with": _other_activation(cfg),
            "softmaxTemperature": temp,
            "rewardAggregate": cfg.rewardAggregate,
            "testChoice": cfg.testChoice,
            "Randomness": _training_randomness(cfg),  # as training drew (exploration)
            "eta": cfg.eta,
            "MAXROTATE": cfg.MAXROTATE,
            "negReinforcement": cfg.negReinforcement,
            "rates": {k: float(getattr(own, _RATE[k])) for k in layers},
        },
        "grid": _grid(cfg) if cfg.affordance == "location" else None,
        "snapshots": snapshots_out,
        "conditions": conditions,
    }


def _grid(cfg) -> dict[str, Any]:
    return {"PAR": cfg.obj_locPAR_code_len, "MER": cfg.obj_locMER_code_len}


# -- summaries and the text table -------------------------------------------------------------


def summary_rows(report: dict[str, Any], visited: bool | None = None) -> list[dict[str, Any]]:
    """Per snapshot and layer, the mean (and range) over conditions of each measure; only the
    visited (or unvisited) conditions when ``visited`` is given."""
    conds = [c for c in report["conditions"] if visited is None or (c["trials"] > 0) == visited]
    rows = []
    for s, snap in enumerate(report["snapshots"]):
        for layer in report["layers"]:
            ms = [c["snapshots"][s][layer] for c in conds]
            if not ms:
                continue
            row: dict[str, Any] = {"trial": snap["trial"], "layer": layer, "conditions": len(ms)}
            for key in (
                "peak_x_n",
                "entropy_bits",
                "entropy_ratio",
                "rectified",
                "eq7_temperature",
            ):
                vals = np.array([m[key] for m in ms])
                row[key] = [float(vals.mean()), float(vals.min()), float(vals.max())]
            for key in ("peak_x_n", "entropy_ratio"):
                row["other_" + key] = float(np.mean([m["other"][key] for m in ms]))
            held = [m for m in ms if "held_mass" in m]
            row["held_conditions"] = len(held)
            if held:
                row["held_mass"] = float(np.mean([m["held_mass"] for m in held]))
                row["held_chance"] = float(np.mean([m["held_chance"] for m in held]))
                row["other_held_mass"] = float(np.mean([m["other"]["held_mass"] for m in held]))
            rows.append(row)
    return rows


def _budget(report: dict[str, Any]) -> list[str]:
    conds = report["conditions"]
    trials = np.array([c["trials"] for c in conds])
    visited = trials > 0
    n_h = report["sizes"]["H"]
    lines = [
        f"Budget: {len(conds)} conditions, {int(visited.sum())} visited; per visited condition "
        "median [min-max]:"
    ]

    def stat(vals: list[float]) -> str:
        if not vals:
            return "-"
        v = np.array(vals, dtype=float)
        return f"{np.median(v):g} [{v.min():g}-{v.max():g}]"

    vis = [c for c in conds if c["trials"] > 0]
    lines.append(
        f"  trials {stat([c['trials'] for c in vis])}   reaches {stat([c['reaches'] for c in vis])}"
    )
    lines.append(
        f"  distinct H units tried {stat([c['distinct_tried'].get('H', 0) for c in vis])} of {n_h}"
        f"   successes {stat([c['successes'] for c in vis])}"
        f"   distinct H units held {stat([c['distinct_held'].get('H', 0) for c in vis])}"
    )
    return lines


def _fmt_range(v: list[float], digits: int = 2) -> str:
    return f"{v[0]:.{digits}f} [{v[1]:.{digits}f}-{v[2]:.{digits}f}]"


def format_report(report: dict[str, Any]) -> str:
    """The text table ``ilgm diagnose`` prints."""
    lr = report["learner"]
    other = lr["compared_with"]
    lines = [
        f"ilgm diagnose {report['run']}",
        f"  {report['experiment']}, seed {report['seed']}, profile {report['profile']}, "
        f"{report['trials_done']} trials; layerActivation {lr['layerActivation']}, "
        f"rewardAggregate {lr['rewardAggregate']}, testChoice {lr['testChoice']}, "
        f"Randomness {lr['Randomness']:g}, eta {lr['eta']:g}, MAXROTATE {lr['MAXROTATE']}, "
        f"rs_neg {lr['negReinforcement']:g}",
        f"  compared with {other}"
        + (
            f" at T = {lr['softmaxTemperature']:g} x the layer's rate" if other == "softmax" else ""
        ),
        "",
        "Concentration, mean [min-max] over conditions (peak x n: 1 uniform; entropy / log2 n: "
        "1 uniform; held: mass on the units of plans that held at the condition / their share; "
        "rect: units at eq. 6's zero; T_eq7: eq. 7 acts as a softmax at this temperature, in "
        "rate units)",
        f"{'trial':>7} {'layer':<5} {'n':>4}  {'peak x n':<20} {'entropy/log2n':<20} "
        f"{'held mass / share':<18} {'rect':>5} {'T_eq7':>8}  | {other}: {'peak x n':>8} "
        f"{'H/log2n':>7} {'held':>6}",
    ]
    for r in summary_rows(report):
        held = f"{r['held_mass']:.3f} / {r['held_chance']:.3f}" if r.get("held_conditions") else "-"
        o_held = f"{r['other_held_mass']:.3f}" if r.get("held_conditions") else "-"
        lines.append(
            f"{r['trial']:>7} {r['layer']:<5} {report['sizes'][r['layer']]:>4}  "
            f"{_fmt_range(r['peak_x_n']):<20} {_fmt_range(r['entropy_ratio'], 3):<20} "
            f"{held:<18} {r['rectified'][0]:>5.2f} {r['eq7_temperature'][0]:>8.2f}  | "
            f"{'':>{len(other) + 1}} {r['other_peak_x_n']:>8.2f} {r['other_entropy_ratio']:>7.3f} "
            f"{o_held:>6}"
        )
    grid = report.get("grid")
    if grid and len(report["conditions"]) > 1:
        for visited in (True, False):
            rows = [r for r in summary_rows(report, visited) if r["trial"] == report["trials_done"]]
            name = "visited" if visited else "never visited"
            cells = ", ".join(f"{r['layer']} {r['peak_x_n'][0]:.2f}" for r in rows)
            if rows:
                lines.append(
                    f"  final peak x n at the {rows[0]['conditions']} {name} nodes: {cells}"
                )
        lines += ["", "Final H peak x n per grid node (rows PAR low to high, columns MER):"]
        final = [c["snapshots"][-1]["H"]["peak_x_n"] for c in report["conditions"]]
        arr = np.array(final).reshape(grid["PAR"], grid["MER"])
        trials = np.array([c["trials"] for c in report["conditions"]]).reshape(arr.shape)
        for i in range(arr.shape[0]):
            cells = " ".join(
                f"{arr[i, j]:5.2f}{'*' if trials[i, j] else ' '}" for j in range(arr.shape[1])
            )
            lines.append(f"  {cells}")
        lines.append("  (* a node trained on)")
    lines += [""] + _budget(report) + ["", "Weights against the step of one trial (final):"]
    lines.append(
        f"  {'matrix':<6} {'entries':>7} {'start':>8} {'rate':>7} {'min':>8} {'median':>8} "
        f"{'max':>8} {'<start':>7} {'<=0':>6} {'top/rate':>8} {'fails to 0':>10}"
    )
    for w in report["snapshots"][-1]["weights"]:
        lines.append(
            f"  {w['matrix']:<6} {w['entries']:>7} {w['start']:>8.4f} {w['rate']:>7.4f} "
            f"{w['min']:>8.4f} {w['median']:>8.4f} {w['max']:>8.4f} {w['below_start']:>7.2f} "
            f"{w['at_or_below_zero']:>6.2f} {w['top_rewards']:>8.2f} {w['failures_to_zero']:>10.1f}"
        )
    lines.append(
        "  (top/rate: rewards of 1 the largest weight holds above its start; fails to 0: "
        "failures at rs_neg that drive a start weight to eq. 6's zero, code and input 1)"
    )
    return "\n".join(lines)


def write_report(
    run_dir: str | os.PathLike[str],
    out: str | os.PathLike[str] | None = None,
    temperature: float | None = None,
    figure: bool = True,
) -> tuple[dict[str, Any], dict[str, Path]]:
    """Diagnose ``run_dir``; write ``diagnose.json`` and ``diagnose.png`` into ``out``
    (default RUN/diagnose). Returns the report and the paths written."""
    import json

    from ilgm.session.folder import write_json_atomic

    report = diagnose(run_dir, temperature)
    folder = Path(out) if out is not None else Path(run_dir) / "diagnose"
    folder.mkdir(parents=True, exist_ok=True)
    paths = {"json": folder / "diagnose.json"}
    write_json_atomic(paths["json"], json.loads(json.dumps(report, default=_jsonable)))
    if figure:
        from ilgm.analysis.concentration_figure import plot_report

        paths["png"] = plot_report(report, folder / "diagnose.png")
    return report, paths


def _jsonable(x: Any) -> Any:
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    if dataclasses.is_dataclass(x):
        return dataclasses.asdict(x)
    raise TypeError(type(x).__name__)
