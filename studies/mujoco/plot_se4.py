"""The figure of docs/results/mujoco/README.md: SE4 under `mujoco` and `original`, what the
learner reaches against what its own training data and the body allow.

    python studies/mujoco/plot_se4.py   # reads docs/results/mujoco/{se4_learner,ceiling}.json
"""

from __future__ import annotations

import json
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
HERE = ROOT / "docs" / "results" / "mujoco"


def mean(runs, key):
    xs = [r[key] for r in runs if key in r]
    return sum(xs) / len(xs) if xs else None


def main() -> None:
    v = json.loads((HERE / "se4_learner.json").read_text())["variants"]
    ceiling = json.loads((HERE / "ceiling.json").read_text())
    se4 = next(c for c in ceiling if c["experiment"] == "se4")["summary"]
    bars = [
        ("random plans\n(the density)", se4["random_density"]["value"], "#999999"),
        ("ILGM's learner", mean(v["mujoco"]["runs"], "untrained"), "#1f77b4"),
    ]
    for name, label in (
        ("mujoco + hpUpdate=reach", "learner, H once\nper reach (Kol3.16)"),
        ("mujoco + eta=5, testChoice=fires", "learner, eta x10,\n'fires first'"),
        ("mujoco + eta=20, testChoice=fires, Randomness=0.5", "learner, eta x40,\n'fires', R 0.5"),
        ("mujoco + eta=20, testChoice=fires, Randomness=0.2", "learner, eta x40,\n'fires', R 0.2"),
    ):
        if name in v:
            bars.append((label, mean(v[name]["runs"], "untrained"), "#6baed6"))
    bars += [
        ("memoriser of the\ntraining log", mean(v["mujoco"]["runs"], "memoriser"), "#2ca02c"),
        ("oracle of the\ntraining log", mean(v["mujoco"]["runs"], "oracle"), "#98df8a"),
        ("a plan that holds at\nevery neighbour node", se4["some_robust_plan"]["value"], "#ff7f0e"),
        ("the paper", 0.85, "#d62728"),
    ]
    fig, ax = plt.subplots(figsize=(13, 4.8), dpi=120)
    xs = range(len(bars))
    ax.bar(xs, [100 * b[1] for b in bars], color=[b[2] for b in bars])
    for x, b in zip(xs, bars, strict=True):
        ax.text(x, 100 * b[1] + 1.5, f"{100 * b[1]:.0f}", ha="center", fontsize=10)
    ax.set_xticks(list(xs), [b[0] for b in bars], fontsize=9)
    ax.set_ylabel("untrained locations held (of 100)")
    ax.set_ylim(0, 100)
    ax.axhline(70, color="#d62728", lw=0.8, ls="--")
    ax.text(-0.4, 71.5, "issue 23's target, 70", ha="left", fontsize=8, color="#d62728")
    ax.set_title(
        "SE4 under the mujoco profile (a success: the grasp held in MuJoCo): the learner "
        "against its own data", fontsize=11,
    )  # fmt: skip
    fig.tight_layout()
    out = HERE / "se4_learner.png"
    fig.savefig(out)
    print(out)


if __name__ == "__main__":
    main()
