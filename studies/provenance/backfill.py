"""The manifests (provenance.json) of the results committed before ``ilgm provenance`` existed
(issue 24): which code made each file, as far as the record shows it, never more.

- A reproduction's own outputs (run.json, report.html, measurements.json, ceiling.json,
  physics.json, figures/) take the source digest its run.json recorded, and the oldest commit
  whose src/ilgm tree has that digest (computed here from git's objects, as
  ``ilgm.provenance.source_digest`` computes it from the files); no commit when none matches
  (the source then had uncommitted changes).
- A JSON result that names its own ``source_sha256`` (and ``commit``) takes those.
- The 2002 simulator's own dumps and set-up: ``external`` (no version of this package made them).
- Everything else: code not recorded, with the last commit that changed the file.

Run once from the repository root (seconds); it rewrites the manifests it makes:

    python studies/provenance/backfill.py
"""

from __future__ import annotations

import hashlib
import json
import subprocess
from pathlib import Path, PurePosixPath

from ilgm import provenance

ROOT = Path(__file__).resolve().parents[2]
# The moves of issue 24 (results and studies out of docs/): a file's history is under its old path.
MOVED = {
    "studies/simulator/": "docs/results/simulator/",
    "studies/se4_learner/": "docs/results/se4_learner/",
    "studies/se4_shift/": "docs/results/se4_shift/",
}
REPRODUCTION_OUTPUTS = ("run.json", "report.html", "measurements.json", "ceiling.json")
REPRODUCTION_OUTPUTS_ALSO = ("physics.json",)
# Folders that get a manifest of their own (the rest are covered by their parent's).
MANIFEST_FOLDERS = [
    "docs/results",
    "docs/results/paper",
    "docs/results/original",
    "docs/results/original/pulling-apart",
    "docs/results/hybrid",
    "docs/results/hybrid/pulling-apart",
    "docs/results/mujoco",
    "docs/results/physics/paper",
    "docs/results/physics/original",
    "studies/simulator",
    "studies/se4_learner",
    "studies/se4_shift",
]
# What a file itself says of the code that made it, where it is not a field (read off the file).
STATED = {
    "docs/results/mujoco/se4_learner.json": "ad01f26",
}


def git(*args: str) -> str:
    return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True).stdout


def tree_digest(commit: str) -> str:
    """``source_digest`` of src/ilgm as it was at ``commit``."""
    items = []
    for line in git("ls-tree", "-r", "--full-tree", commit, "src/ilgm").splitlines():
        meta, path = line.split("\t", 1)
        rel = path[len("src/ilgm/") :]
        if "__pycache__" in rel.split("/") or rel.endswith((".pyc", ".nbi", ".nbc")):
            continue
        items.append((rel, meta.split()[2]))
    items.sort(key=lambda t: PurePosixPath(t[0]).parts)
    h = hashlib.sha256()
    for rel, sha in items:
        data = subprocess.run(
            ["git", "cat-file", "blob", sha], cwd=ROOT, capture_output=True
        ).stdout
        h.update(rel.encode())
        h.update(b"\0")
        h.update(data)
    return h.hexdigest()


def last_commit(path: Path) -> str | None:
    rel = path.relative_to(ROOT).as_posix()
    for new, old in MOVED.items():
        if rel.startswith(new):
            rel = old + rel[len(new) :]
    return git("log", "-1", "--format=%H", "--", rel).strip() or None


def main() -> None:
    commits = git("rev-list", "HEAD").split()  # newest first
    oldest_with: dict[str, str] = {}
    for c in commits:
        oldest_with[tree_digest(c)] = c  # the last assignment is the oldest commit
    for rel in MANIFEST_FOLDERS:
        folder = ROOT / rel
        run = folder / "run.json"
        run_meta = json.loads(run.read_text()) if run.is_file() else {}
        files: dict[str, dict] = {}
        for f in provenance.result_files(folder):
            name = f.relative_to(folder).as_posix()
            entry: dict = {"sha256": provenance.file_sha256(f), "recorded": "backfill"}
            own = json.loads(f.read_text()) if f.suffix == ".json" else None
            made_by_run = name in REPRODUCTION_OUTPUTS + REPRODUCTION_OUTPUTS_ALSO or (
                name.startswith("figures/")
            )
            stated = STATED.get(f.relative_to(ROOT).as_posix())
            if (
                isinstance(own, dict)
                and isinstance(own.get("source_sha256"), str)
                and name != "run.json"
            ):
                digest = own["source_sha256"]
                entry.update(
                    source_sha256=digest,
                    commit=own.get("commit") or oldest_with.get(digest),
                    command=own.get("command", ""),
                )
            elif made_by_run and run_meta:
                digest = run_meta.get("source_sha256")
                entry.update(
                    source_sha256=digest,
                    commit=oldest_with.get(digest) if digest else None,
                    command=run_meta.get("command", ""),
                )
            elif stated:
                full = git("rev-parse", stated).strip()
                entry.update(
                    source_sha256=tree_digest(full),
                    commit=full,
                    command="as the file states: made at " + stated,
                )
            elif "/driver/" in f.as_posix() and "_dump" in f.name or f.name == "setup.res":
                entry.update(
                    source_sha256=provenance.EXTERNAL,
                    commit=None,
                    command="the 2002 simulator (uscbp/mns), studies/simulator/driver/run.sh",
                )
            else:
                entry.update(source_sha256=None, commit=None, command="")
            entry["committed_in"] = last_commit(f)
            files[name] = entry
        data = {"tool": provenance.TOOL, "files": files}
        (folder / provenance.MANIFEST).write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
        known = sum(1 for e in files.values() if e["source_sha256"])
        print(f"{rel}: {len(files)} files, {known} with their code named")


if __name__ == "__main__":
    main()
