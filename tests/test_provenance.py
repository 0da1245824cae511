"""ilgm.provenance (issue 24): which code made each committed result, and the stale list."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ilgm import provenance
from ilgm.cli import main

ROOT = Path(__file__).resolve().parents[1]


def _folder(tmp_path: Path) -> Path:
    d = tmp_path / "results"
    (d / "figures").mkdir(parents=True)
    (d / "measurements.json").write_text("[1, 2]\n")
    (d / "figures" / "fig.png").write_bytes(b"\x89PNG")
    (d / "make.py").write_text("print(1)\n")  # code: no entry
    (d / "README.md").write_text("prose\n")  # prose about the results: no entry
    return d


def _states(d: Path, digest: str | None = None) -> dict[str, str]:
    return {s.path.relative_to(d).as_posix(): s.state for s in provenance.check([d], digest)}


def test_a_recorded_folder_is_current_and_code_is_not_a_result(tmp_path: Path):
    d = _folder(tmp_path)
    provenance.record(d, "a study")
    assert _states(d) == {"measurements.json": "current", "figures/fig.png": "current"}
    entry = json.loads((d / "provenance.json").read_text())["files"]["measurements.json"]
    assert entry["source_sha256"] == provenance.source_digest()
    assert entry["command"] == "a study" and "commit" in entry


def test_other_code_an_edit_and_an_unrecorded_file_are_each_listed(tmp_path: Path):
    d = _folder(tmp_path)
    provenance.record(d, "a study")
    assert set(_states(d, digest="other code").values()) == {"stale"}
    (d / "measurements.json").write_text("[1, 3]\n")
    (d / "new.csv").write_text("a\n")
    states = _states(d)
    assert states["measurements.json"] == "edited"
    assert states["new.csv"] == "unrecorded"
    assert states["figures/fig.png"] == "current"


def test_unknown_and_external_code(tmp_path: Path):
    d = _folder(tmp_path)
    provenance.record(d, "", files=["measurements.json"], made_by={"source_sha256": None})
    provenance.record(
        d, "", files=["figures/fig.png"], made_by={"source_sha256": provenance.EXTERNAL}
    )
    assert _states(d) == {"measurements.json": "unknown-code", "figures/fig.png": "external"}


def test_a_subfolder_with_its_own_manifest_is_its_own(tmp_path: Path):
    d = _folder(tmp_path)
    provenance.record(d / "figures", "the figure")
    provenance.record(d, "the table")
    top = json.loads((d / "provenance.json").read_text())["files"]
    assert set(top) == {"measurements.json"}
    assert _states(d) == {"measurements.json": "current", "figures/fig.png": "current"}


def test_the_command_lists_and_checks(tmp_path: Path, capsys):
    d = _folder(tmp_path)
    assert main(["provenance", "--record", str(d), "--command", "a study"]) == 0
    assert main(["provenance", "--check", str(d)]) == 0
    (d / "measurements.json").write_text("[9]\n")
    capsys.readouterr()
    assert main(["provenance", "--check", str(d)]) == 1
    out = capsys.readouterr().out
    assert "edited" in out and "measurements.json" in out
    assert "2 result files" in out


def test_the_command_refuses_in_one_line(tmp_path: Path, capsys):
    assert main(["provenance", str(tmp_path / "missing")]) == 2
    assert main(["provenance", "--record", str(tmp_path)]) == 2  # no --command
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(line.startswith("ilgm provenance: error:") for line in err)


def test_every_committed_result_names_the_code_that_made_it(capsys, monkeypatch):
    """The repository's own results: each one recorded and unedited since (stale is allowed:
    the command lists it); the command runs on the checkout as a user runs it."""
    monkeypatch.chdir(ROOT)
    statuses = provenance.check(provenance.default_roots())
    bad = [
        f"{s.state} {s.path.relative_to(ROOT)}"
        for s in statuses
        if s.state in ("unrecorded", "edited")
    ]
    assert not bad, "record them (ilgm provenance --record FOLDER --command ...):\n" + "\n".join(
        bad
    )
    assert main(["provenance"]) == 0
    assert f"{len(statuses)} result files under docs/results, studies" in capsys.readouterr().out


@pytest.mark.parametrize("manifest", ["{", '{"files": 3}'])
def test_a_damaged_manifest_is_named(tmp_path: Path, manifest: str):
    d = _folder(tmp_path)
    (d / "provenance.json").write_text(manifest)
    with pytest.raises(provenance.ProvenanceError, match="provenance.json"):
        provenance.check([d])
