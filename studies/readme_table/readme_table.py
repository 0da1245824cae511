"""The README's results table from the committed records: paper | `paper` profile |
`original` profile | `hybrid` profile | `mujoco` profile, one row per claim. Run from the
repository root:

    python studies/readme_table/readme_table.py   # prints the Markdown table
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parents[2] / "docs" / "results"


def cell(r: dict | None) -> str:
    if r is None:
        return "not run"
    ci = r.get("ci95")
    interval = f" [{ci[0]:.3g}, {ci[1]:.3g}]" if ci and ci[0] is not None else ""
    verdict = {True: "**reproduced**", False: "not reproduced"}.get(
        r.get("holds"), "reported / not judged"
    )
    return f"{r.get('measured_text')}{interval}: {verdict}"


PROFILES = ("paper", "original", "hybrid", "mujoco")
# The README's headline: the profiles it cites (hybrid, a diagnostic, is in the full table).
HEADLINE_PROFILES = ("paper", "original", "mujoco")


def made_by(name: str) -> str:
    """Which code made a profile's records, as its provenance.json names it (whether that is
    the installed code, `ilgm provenance` says)."""
    from ilgm import provenance

    entry = provenance.read_manifest(HERE / name)["files"].get("measurements.json", {})
    commit = (entry.get("commit") or "")[:7] or "not recorded"
    source = (entry.get("source_sha256") or "")[:12] or "not recorded"
    return f"`{name}` commit {commit}, source {source}"


def _records(name: str) -> dict[str, dict]:
    return {r["id"]: r for r in json.loads((HERE / name / "measurements.json").read_text())}


def _mark(holds: list[bool | None]) -> str:
    """Reproduced only if every claim of the row is; one that is not decides it. ("holds"
    is kept for a grasp held in MuJoCo: one word, one meaning; issue 30.)"""
    if any(h is False for h in holds):
        return "not reproduced"
    return "not judged" if any(h is None for h in holds) else "**reproduced**"


def _before(text: str, sep: str) -> str:
    return text.split(sep)[0]


def _underarm(r: dict) -> str:
    # "1.00 of 7.3 successes" read as a count of one: the share, then what it is a share of
    m = re.match(r"([0-9.]+) of ([0-9.]+) successes", r.get("measured_text") or "")
    if not m:
        return "no success to judge underarm"
    return f"{float(m.group(1)):.0%} of its successes ({m.group(2)} a seed) underarm"


def _digits(r: dict) -> str:
    d = re.findall(r"([0-9.]+) \(", r["measured_text"])
    if len(d) < 2:
        return r["measured_text"]
    return f"2 digits {float(d[0]):.2f}, 3+ {float(d[1]):.2f}"


# The headline claims: (what, the paper's words or number, the claims' ids, the cell's text).
HEADLINE = [
    ("SE1a, object in front: approaches from below favoured", "favoured", ["se1a.front.below"],
     lambda rs: _before(rs[0]["measured_text"], ": difference")),
    ("SE1a, object at the lower left: approaches from its right", "favoured", ["se1a.left.right"],
     lambda rs: _before(rs[0]["measured_text"], ": difference")),
    ("SE1b: power grasps the most frequent (three objects)", "the most frequent",
     ["se1b.pooled.power_most"], lambda rs: _before(rs[0]["measured_text"], ", precision")),
    ("SE1b: two-digit precision rarer than three- or four-digit", "rarer",
     ["se1b.pooled.two_digit_rare"], lambda rs: _digits(rs[0])),
    ("SE2a, cube on a table: grasps learned", "a menu of precision grips", ["se2a.success"],
     lambda rs: f"success {rs[0]['measured']:.2g}"),
    ("SE2a: no power grasps", "none", ["se2a.no_power"],
     lambda rs: "nothing learned" if rs[0]["measured"] is None else f"{rs[0]['measured']:.2g}"),
    ("SE2b, cube under a table: underarm grasps", "learned", ["se2b.success", "se2b.wrist_below"],
     lambda rs: f"success {rs[0]['measured']:.2g}; {_underarm(rs[1])}"),
    ("SE3a, affordance off: stable grasps in 10 test trials (mean over seeds), dowel at 0 / 45 "
     "/ 90 degrees", "6 / 0 / 4",
     ["se3a.ten.stable.0", "se3a.ten.stable.45", "se3a.ten.stable.90"],
     lambda rs: " / ".join(f"{r['measured']:.2g}" for r in rs)),
    ("SE3b: affordance on grasps more robustly than off", "more robustly", ["se3.robust"],
     lambda rs: _before(rs[0]["measured_text"], " (on")),
    ("SE4: grasps generalise to untrained locations (of 100)", "85", ["se4.generalization"],
     lambda rs: f"{rs[0]['measured']:.3g}"),
]  # fmt: skip


def headline() -> None:
    """The README's headline table: ten claims, the paper and each profile with its verdict."""
    recs = {name: _records(name) for name in HEADLINE_PROFILES}
    print("| claim | paper | " + " | ".join(f"`{p}`" for p in HEADLINE_PROFILES) + " |")
    print("|---|---|" + "---|" * len(HEADLINE_PROFILES))
    for what, said, ids, text in HEADLINE:
        cells = []
        for p in HEADLINE_PROFILES:
            rs = [recs[p].get(i) for i in ids]
            if any(r is None for r in rs):
                cells.append("not run")
                continue
            cells.append(f"{text(rs)}: {_mark([r.get('holds') for r in rs])}")
        print(f"| {what} | {said} | " + " | ".join(cells) + " |")
    counts = []
    for p in HEADLINE_PROFILES:
        hs = [r.get("holds") for r in recs[p].values()]
        counts.append(
            f"`{p}` {hs.count(True)} reproduced, {hs.count(False)} not, {hs.count(None)} "
            "measured with no rule to judge them"
        )
    print(f"\nAll {len(hs)} claims: " + "; ".join(counts) + ".")
    print("Made by: " + "; ".join(made_by(p) for p in HEADLINE_PROFILES) + ".")


def main() -> None:
    if sys.argv[1:] == ["--headline"]:
        headline()
        return
    paper = json.loads((HERE / "paper" / "measurements.json").read_text())
    others = {
        name: {r["id"]: r for r in json.loads((HERE / name / "measurements.json").read_text())}
        for name in ("original", "hybrid", "mujoco")
    }
    print("| experiment | claim | paper | `paper` profile, 10 seeds [95% interval] | "
          "`original` profile, 10 seeds [95% interval] | "
          "`hybrid` profile, 10 seeds [95% interval] | "
          "`mujoco` profile (held in MuJoCo), 10 seeds [95% interval] |")  # fmt: skip
    print("|---|---|---|---|---|---|---|")
    for r in paper:
        said = str(r.get("paper") or "").replace("|", "/").replace("\n", " ")
        said = said if len(said) <= 60 else said[:60]
        print(f"| {r['experiment']} | {r['claim']} | {said} | {cell(r)} | "
              f"{cell(others['original'].get(r['id']))} | "
              f"{cell(others['hybrid'].get(r['id']))} | "
              f"{cell(others['mujoco'].get(r['id']))} |")  # fmt: skip
    print("\nMade by: " + "; ".join(made_by(p) for p in PROFILES) + ".")


if __name__ == "__main__":
    main()
