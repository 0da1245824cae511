"""`ilgm summary RUN --plot out.png`: what a run learned, in one figure.

Top row, over the training trials (a moving window): the success rate, the mean reward rs,
the share of trials whose plan was explored (a unit picked at random, probability
Randomness) rather than drawn from the learned distribution, and the grasp-class mix of the
successes. Bottom row, the trained layers (final weights, the first training condition):
Hand Position as an azimuth-elevation map summed over radius, Wrist Rotation (bank x pitch,
summed over heading, for the most probable v and h), Virtual Finger (the enclosure rate v).
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ilgm.viz.figures import plot_hand_position_map, save_figure  # noqa: E402

__all__ = ["moving_mean", "write_learning_figure"]

CLASS_COLOUR = {"power": "#1b7837", "precision": "#2166ac", "lateral pinch": "#e08214"}


def moving_mean(x: np.ndarray, window: int) -> np.ndarray:
    """The mean of each trial's last ``window`` values (fewer at the start)."""
    x = np.asarray(x, dtype=float)
    c = np.concatenate([[0.0], np.cumsum(x)])
    i = np.arange(1, len(x) + 1)
    lo = np.maximum(0, i - window)
    return (c[i] - c[lo]) / (i - lo)


def _window(n: int) -> int:
    return int(min(max(20, n // 20), 500))


def _curve(ax, y: np.ndarray, window: int, colour: str, ylabel: str, title: str) -> None:
    t = np.arange(1, len(y) + 1)
    ax.plot(t, moving_mean(y, window), color=colour, lw=1.3)
    ax.set_xlabel("training trial")
    ax.set_ylabel(ylabel)
    ax.set_title(f"{title} (moving window of {window} trials)", fontsize=9)
    ax.grid(alpha=0.3)


def write_learning_figure(run_dir: str | os.PathLike[str], path: str | Path) -> Path:
    """Draw a run's learning curves and trained layers to ``path`` (PNG)."""
    from ilgm.experiments.conditions import training_conditions
    from ilgm.session import load_run

    run = load_run(run_dir)
    cols = ["success", "rs", "v_explored", "h_explored", "r_explored", "grasp_class"]
    log = run.log.select(cols).to_pydict()
    n = len(log["success"])
    window = _window(n)
    fig, axes = plt.subplots(2, 4, figsize=(19, 8.4))
    title = (
        f"{Path(run_dir).name}: {run.meta.get('experiment', '?')}, seed {run.config.seed}, "
        f"{n} training trials ({run.trials_done} of {run.config.MAXBABBLE} done)"
    )
    fig.suptitle(title, fontsize=11)
    if n == 0:
        for ax in axes.flat:
            ax.set_axis_off()
        axes[0, 0].text(0.0, 0.5, "no training trials logged yet", fontsize=12)
        return save_figure(fig, path)

    success = np.asarray(log["success"], dtype=float)
    _curve(axes[0, 0], success, window, "#1b7837", "success rate", "success")
    axes[0, 0].set_ylim(0, max(0.05, float(moving_mean(success, window).max()) * 1.1))
    _curve(axes[0, 1], np.asarray(log["rs"], dtype=float), window, "#762a83", "mean rs",
           "reward rs (eq. 5)")  # fmt: skip
    # Each layer explores on its own (probability Randomness each), so one share per layer.
    ax = axes[0, 2]
    t = np.arange(1, n + 1)
    explored = {}
    for k, name, colour in (("v_explored", "Virtual Finger", "#d9825f"),
                            ("h_explored", "Hand Position", "#2166ac"),
                            ("r_explored", "Wrist Rotation", "#1b7837")):  # fmt: skip
        vals = [v for v in log[k] if v is not None]
        if not vals:  # the layer is absent (SE1a: no Wrist Rotation)
            continue
        explored[name] = np.asarray([bool(v) for v in log[k]], dtype=float)
        ax.plot(t, moving_mean(explored[name], window), color=colour, lw=1.3, label=name)
    ax.set_ylim(0, 1.05)
    ax.set_xlabel("training trial")
    ax.set_ylabel("share explored (the rest exploited)")
    ax.set_title(f"explored (a unit at random) vs exploited, window {window}", fontsize=9)
    ax.legend(fontsize=7, loc="lower left")
    ax.grid(alpha=0.3)

    ax = axes[0, 3]
    classes = np.asarray(log["grasp_class"], dtype=object)
    blocks = np.array_split(np.arange(n), min(20, n))
    mids = [b[len(b) // 2] + 1 for b in blocks]
    bottom = np.zeros(len(blocks))
    width = n / len(blocks) * 0.9
    for cls, colour in CLASS_COLOUR.items():
        share = np.array([np.mean(classes[b] == cls) for b in blocks])
        ax.bar(mids, share, width=width, bottom=bottom, color=colour, label=cls)
        bottom += share
    ax.set_xlabel("training trial (blocks)")
    ax.set_ylabel("share of the block's trials")
    ax.set_title("grasp classes of the successes, over time", fontsize=9)
    ax.set_ylim(0, max(0.05, float(bottom.max()) * 1.15))
    ax.legend(fontsize=7, loc="upper left")

    cond = training_conditions(run.config)[0]
    learner = run.learner
    hp = learner.hand_position_distribution(cond.affordance)
    ax = axes[1, 0]
    mesh = plot_hand_position_map(
        ax, hp.probability.sum(axis=2), np.asarray(hp.axes[0]), np.asarray(hp.axes[1])
    )
    ax.xaxis.label.set_fontsize(7)
    ax.yaxis.label.set_fontsize(7)
    fig.colorbar(mesh, ax=ax, label="probability (summed over radius)")
    ax.set_title(f"Hand Position, condition {cond.label}", fontsize=9)

    vf = learner.virtual_finger_distribution(cond.affordance)
    ax = axes[1, 2]
    v_values = np.asarray(vf.axes[0], dtype=float)
    ax.bar(v_values, vf.probability, width=0.8 * (np.ptp(v_values) / max(1, len(v_values) - 1)
           if len(v_values) > 1 else 0.5), color="#d9825f")  # fmt: skip
    ax.set_xlabel("enclosure rate v")
    ax.set_ylabel("probability")
    ax.set_title("Virtual Finger", fontsize=9)

    ax = axes[1, 1]
    if learner.has_wrist_rotation:
        v_i = int(np.argmax(vf.probability))
        h_i = int(np.argmax(hp.flat))
        wr = learner.wrist_rotation_distribution(cond.affordance, v_i, h_i)
        bank, pitch = np.asarray(wr.axes[0], float), np.asarray(wr.axes[1], float)
        p2 = wr.probability.sum(axis=2)
        im = ax.pcolormesh(_edges(bank), _edges(pitch), p2.T, cmap="viridis", shading="flat")
        fig.colorbar(im, ax=ax, label="probability (summed over heading)")
        ax.set_xlabel("bank (deg)")
        ax.set_ylabel("pitch (deg)")
        ax.set_title("Wrist Rotation, for the most probable v and h", fontsize=9)
    else:
        ax.set_axis_off()
        ax.text(0.5, 0.5, "no Wrist Rotation layer:\nthe palm orients itself (autoPalm, "
                "eqs. 21-23)", ha="center", va="center", fontsize=10)  # fmt: skip
    ax = axes[1, 3]
    ax.set_axis_off()
    ok = int(success.sum())
    ax.text(0.0, 0.95, "\n".join([
        f"successes: {ok} of {n} ({100 * ok / n:.1f}%)",
        f"last {window}: {100 * float(success[-window:].mean()):.1f}%",
        *(f"explored by {k}: {100 * float(v.mean()):.0f}%" for k, v in explored.items()),
        f"conditions: {len(training_conditions(run.config))}"
        + ("" if len(training_conditions(run.config)) == 1 else " (layers: the first)"),
    ]), va="top", fontsize=10)  # fmt: skip
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    return save_figure(fig, path)


def _edges(values: np.ndarray) -> np.ndarray:
    v = np.asarray(values, dtype=float)
    if len(v) == 1:
        return np.array([v[0] - 0.5, v[0] + 0.5])
    mid = (v[1:] + v[:-1]) / 2
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])
