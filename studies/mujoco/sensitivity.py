"""How much do the `mujoco` profile's headline numbers depend on the physical constants?
(issue 23, item 5)

SE4 (untrained locations generalised to), SE3a (stable grasps in 10 test trials at each dowel
tilt) and SE1b (the classes of the sphere, cube and cylinder grasps, pooled), at friction 0.5,
0.8 and 1.0 and the object's density halved and doubled, 3 seeds each, the paper's budgets.
Each setting is a reproduction of its own (`ilgm.reproduce.pipeline.reproduce`, the ceiling
diagnostic left out) in OUT/<setting>; the table goes to OUT/sensitivity.json and stdout.

    python studies/mujoco/sensitivity.py [--out /tmp/sens] [--seeds 3] [--only SETTING,...]
        [--experiments se1b,se3a,se4]
    python studies/mujoco/sensitivity.py --table FILE.json   # its Markdown table
    python studies/mujoco/sensitivity.py --figure FILE.json OUT.png   # SE4 and SE1b, drawn
    python studies/mujoco/sensitivity.py --out OUT --profile-row REPRODUCTION --seeds 3 \
        --experiments se1b,se4   # the profile's own row from a reproduction's runs

`--profile-row`: the profile's row is not run again; its runs of seeds 0..seeds-1 of the
experiments named are taken from a finished `ilgm reproduce --profile mujoco` folder made by
the same source (checked) and measured again (`ilgm reproduce --report-only` on a folder of
just those runs), so that every row pools the same seeds.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import re
import shutil
import subprocess
import time
from pathlib import Path

from ilgm.reproduce.pipeline import parse_only, reproduce, source_digest
from ilgm.reproduce.results import rebuild

SETTINGS = {
    "friction 0.5": {"physicsFriction": "0.5"},
    "friction 0.8": {"physicsFriction": "0.8"},
    "friction 1.0 (the profile's)": {},
    "density x0.5 (250 kg/m^3)": {"objectDensity": "250"},
    "density x2 (1000 kg/m^3)": {"objectDensity": "1000"},
    # the friction model (issue 29, item 2: the tag physicsFrictionModel; SE1b and SE4)
    "friction model: MuJoCo's defaults (pyramidal, impratio 1)": {"physicsFrictionModel": "mujoco"},
    "friction model: elliptic, impratio 1": {"physicsFrictionModel": "elliptic1"},
    "friction model: noslip (10 iterations)": {"physicsFrictionModel": "noslip"},
    "friction model: soft contacts (solref 0.05 s)": {"physicsFrictionModel": "soft"},
    "friction model: elliptic, impratio 10 (the profile's)": {},
}
RECORDS = (
    "se4.generalization",
    "se1b.sphere.success",
    "se1b.cube.success",
    "se1b.cylinder.success",
    "se3a.ten.stable.0",
    "se3a.ten.stable.45",
    "se3a.ten.stable.90",
    "se1b.pooled.success",
    "se1b.pooled.power_most",
    "se1b.pooled.two_digit_rare",
)


COLUMNS = (
    ("SE4, of 100", ("se4.generalization",)),
    ("SE3a, stable of 10 at 0 / 45 / 90", ("se3a.ten.stable.0", "se3a.ten.stable.45",
                                            "se3a.ten.stable.90")),
    ("SE1b pooled: success", ("se1b.pooled.success",)),
    ("SE1b: classes", ("se1b.pooled.power_most",)),
    ("SE1b: 2 against 3+ digit precision", ("se1b.pooled.two_digit_rare",)),
)  # fmt: skip


def markdown_table(path: pathlib.Path) -> str:
    """The Markdown table of a sensitivity.json: a row a setting, the records' texts."""
    d = json.loads(path.read_text())
    out = ["| setting | " + " | ".join(c for c, _ in COLUMNS) + " |"]
    out.append("|---" * (len(COLUMNS) + 1) + "|")
    for name, s in d["settings"].items():
        cells = []
        for _, ids in COLUMNS:
            texts = []
            for i in ids:
                r = s["records"].get(i)
                texts.append("-" if r is None else r["measured_text"].split(" (inside")[0])
            cells.append(" / ".join(texts))
        out.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(out)


PROFILE_ROW = "the profile's (elliptic, impratio 10, friction 1.0, density 500)"


def profile_row(reproduction: pathlib.Path, out: pathlib.Path, seeds: int, only: str) -> Path:
    """A folder of `reproduction`'s runs of seeds 0..seeds-1 of the experiments `only`,
    measured again (no training): the profile's row at the other rows' seeds."""
    meta = json.loads((reproduction / "run.json").read_text())
    if meta.get("source_sha256") != source_digest():
        raise SystemExit(f"{reproduction}: made by other code ({meta.get('source_sha256')})")
    if meta.get("overrides") != {"profile": "mujoco"}:
        raise SystemExit(f"{reproduction}: not the plain mujoco profile: {meta.get('overrides')}")
    keys = set(parse_only(only))
    runs = {r["folder"]: r for r in meta["runs"]}

    def keep(folder: str) -> bool:
        r = runs[folder]
        return r["experiment"] in keys and r["seed"] < seeds

    folder = out / "profile"
    shutil.rmtree(folder, ignore_errors=True)
    (folder / "runs").mkdir(parents=True)
    (folder / "extras").mkdir()
    for o in meta["outcomes"]:
        if keep(o["folder"]):
            for part in ("runs", "extras"):
                src = reproduction / part / o["folder"]
                if src.is_dir():
                    shutil.copytree(src, folder / part / o["folder"])
    sub = dict(meta, experiments=[k for k in meta["experiments"] if k in keys])
    sub.update(seeds=list(range(seeds)), ceilings=False)
    sub["runs"] = [r for r in meta["runs"] if keep(r["folder"])]
    sub["outcomes"] = [o for o in meta["outcomes"] if keep(o["folder"])]
    (folder / "run.json").write_text(json.dumps(sub, indent=1) + "\n")
    rebuild(folder, log=lambda s: None)
    return folder


def figure(path: pathlib.Path, png: pathlib.Path) -> None:
    """SE4's untrained locations and SE1b's test success by object, a bar a setting with its
    95% interval."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    d = json.loads(path.read_text())
    names = list(d["settings"])
    labels = [n.replace("friction model: ", "").replace(" (", "\n(") for n in names]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)

    def bars(ax, ids, offsets, colors, legend):
        for i, off, col, lab in zip(ids, offsets, colors, legend, strict=True):
            vals, lo, hi = [], [], []
            for n in names:
                r = d["settings"][n]["records"].get(i)
                v = float(r["measured_text"].split()[0]) if r else float("nan")
                ci = r["ci95"] if r and r["ci95"] else (v, v)
                vals.append(v), lo.append(v - ci[0]), hi.append(ci[1] - v)
            x = [k + off for k in range(len(names))]
            ax.bar(x, vals, width=0.8 / len(ids), color=col, label=lab)
            ax.errorbar(x, vals, yerr=[lo, hi], fmt="none", ecolor="black", capsize=3, lw=1)
        ax.set_xticks(range(len(names)), labels, fontsize=7.5, rotation=20, ha="right")

    bars(axes[0], ["se4.generalization"], [0.0], ["#3a6ea5"], ["SE4"])
    axes[0].set_ylabel("untrained locations grasped, of 100")
    axes[0].set_title("SE4: generalisation (seeds 0-2, 95% interval)", fontsize=10)
    axes[0].axhline(85, color="grey", ls="--", lw=1)
    axes[0].text(len(names) - 0.5, 86, "the paper: 85", ha="right", fontsize=8, color="grey")
    w = 0.8 / 3
    objects = ["sphere", "cube", "cylinder"]
    ids = [f"se1b.{o}.success" for o in objects]
    bars(axes[1], ids, [-w, 0.0, w], ["#c9703c", "#6a9f58", "#8a6bb0"], objects)
    axes[1].set_ylabel("test success")
    axes[1].set_ylim(0, 1.22)
    axes[1].set_title("SE1b: test success by object", fontsize=10)
    axes[1].legend(fontsize=8, loc="upper center", ncol=3)
    fig.suptitle(
        f"The mujoco profile's headline numbers under each friction model "
        f"(physicsFrictionModel; source {d.get('source_sha256', '')[:12]})",
        fontsize=10,
    )
    fig.savefig(png, dpi=130)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--table", metavar="JSON", help="print the table of a sensitivity.json")
    ap.add_argument("--figure", nargs=2, metavar=("JSON", "PNG"), help="draw it")
    ap.add_argument("--out", default="/tmp/sens")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--only", default=None, help="settings by their index, e.g. 0,1")
    ap.add_argument("--experiments", default="se1b,se3a,se4", help="reproduce's --only")
    ap.add_argument("--profile-row", metavar="REPRODUCTION", type=pathlib.Path, default=None)
    a = ap.parse_args()
    if a.table:
        print(markdown_table(pathlib.Path(a.table)))
        return
    if a.figure:
        figure(pathlib.Path(a.figure[0]), pathlib.Path(a.figure[1]))
        return
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    target = out / "sensitivity.json"
    table = json.loads(target.read_text()) if target.is_file() else {"settings": {}}
    names = list(SETTINGS)
    if a.only:
        names = [names[int(i)] for i in a.only.split(",")]
    if a.profile_row is not None:
        names = [PROFILE_ROW]
    for name in names:
        t0 = time.time()
        if name == PROFILE_ROW:
            folder = profile_row(a.profile_row, out, a.seeds, a.experiments)
        else:
            folder = out / re.sub(r"[^A-Za-z0-9.]+", "-", name.split(" (")[0]).strip("-")
            reproduce(
                folder,
                seeds=a.seeds,
                only=a.experiments,
                overrides={"profile": "mujoco", **SETTINGS[name]},
                ceilings=False,
                log=lambda s: None,
            )
        recs = json.loads((folder / "measurements.json").read_text())
        by_id = {r["id"]: r for r in recs}
        table["settings"][name] = {
            "overrides": SETTINGS.get(name, {}),
            "experiments": a.experiments,
            "wall_s": round(time.time() - t0, 1),
            **({"from": str(a.profile_row)} if name == PROFILE_ROW else {}),
            "records": {
                i: {
                    "measured_text": by_id[i]["measured_text"],
                    "ci95": by_id[i]["ci95"],
                    "holds": by_id[i]["holds"],
                }
                for i in RECORDS
                if i in by_id
            },
        }
        table.update(
            seeds=a.seeds,
            source_sha256=source_digest(),
            commit=subprocess.run(
                ["git", "rev-parse", "HEAD"], capture_output=True, text=True
            ).stdout.strip(),
        )
        target.write_text(json.dumps(table, indent=1) + "\n")
        print(name, json.dumps(table["settings"][name]["records"]), flush=True)


if __name__ == "__main__":
    main()
