"""The shape of an experiment module: its runs, its claims, its per-seed measurements and its
figures; and the small measures several experiments share (grasp class counts, shares)."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ilgm.reproduce.claims import Claim, Observation, Prop
from ilgm.reproduce.data import RunData, TestData
from ilgm.reproduce.specs import Budget, RunSpec

__all__ = [
    "Experiment",
    "Figure",
    "class_counts",
    "outcome_kind",
    "share",
]

SeedRuns = Mapping[str, RunData]  # run key -> run, for one seed


@dataclass
class Figure:
    """A figure of the report: the PNG (relative to the report), the paper's caption quoted,
    and what this run shows (generated from the data)."""

    id: str  # "fig3"
    experiment: str
    title: str
    path: str  # relative to the output folder: figures/....png
    caption: str  # the paper's caption, quoted
    seen: str  # a sentence on what we see, from the data
    # Which runs it is drawn from, when not the first seed's (the report says so)
    drawn_from: str | None = None


@dataclass(frozen=True)
class Experiment:
    """One selectable experiment (``--only`` key). ``runs(budget, seed)``: its runs;
    ``observe(runs)``: claim id -> observation for one seed (``runs`` holds every selected
    run of that seed, by key: a comparison may read another experiment's runs);
    ``figures(runs, fig_dir)``: its figures from the first seed's runs; ``figures_all``
    (optional): those drawn from every seed."""

    key: str
    title: str
    runs: Callable[[Budget, int], list[RunSpec]]
    claims: tuple[Claim, ...]
    observe: Callable[[SeedRuns], dict[str, Observation]]
    figures: Callable[[SeedRuns, Path], list[Figure]] = field(default=lambda runs, d: [])
    tests_note: Callable[[Budget], str] = field(default=lambda b: "")
    # Figures that read every seed (seed -> its runs), drawn besides ``figures``: a figure
    # beside a claim pooled over seeds shows what the claim measures (SE1a's Fig. 3).
    figures_all: Callable[[Mapping[int, SeedRuns], Path], list[Figure]] | None = None


def share(count: float, total: float) -> float:
    return float(count) / float(total) if total else float("nan")


def class_counts(test: TestData, mask=None) -> dict[str, int]:
    """Successful test grasps by class (power, precision, lateral pinch), with digit counts for
    the precision-type grips (lateral pinch counts as a two-digit precision-type grip)."""
    ok = np.asarray(test["success"], dtype=bool)
    if mask is not None:
        ok = ok & np.asarray(mask, dtype=bool)
    cls = np.asarray(test["grasp_class"], dtype=object)[ok]
    digits = np.asarray(test["n_digits"], dtype=float)[ok]
    prec = (cls == "precision") | (cls == "lateral pinch")
    return {
        "success": int(ok.sum()),
        "trials": int(ok.size if mask is None else np.asarray(mask, dtype=bool).sum()),
        "power": int((cls == "power").sum()),
        "precision": int((cls == "precision").sum()),
        "lateral pinch": int((cls == "lateral pinch").sum()),
        "precision_2": int((prec & (digits == 2)).sum()),
        "precision_3plus": int((prec & (digits >= 3)).sum()),
        "precision_1": int((prec & (digits <= 1)).sum()),
    }


def single_digit(test: TestData) -> dict[str, float]:
    """Successful test grasps whose contacts involve at most one digit (e.g. the palm and the
    thumb tip, or the two phalanges of one finger): their count, the successes, the share."""
    ok = np.asarray(test["success"], dtype=bool)
    one = ok & (np.asarray(test["n_digits"], dtype=float) <= 1)
    return {
        "measured": share(one.sum(), ok.sum()),
        "count": int(one.sum()),
        "success": int(ok.sum()),
    }


def as_share(d: dict[str, float] | None) -> Observation | None:
    """A share observation ({"measured", "count", "success"}, as ``single_digit`` and
    ``pulling`` give it) with its share as a proportion of the successes (``Prop``)."""
    if d is None:
        return None
    return {**d, "measured": Prop(d["count"], d["success"])}


def random_success(test: TestData | None, mask=None) -> Prop | None:
    """The success of a test made with the untrained learner (random plans over its units),
    as a proportion: the random-plan density against which "grasps are learned" is judged."""
    if test is None:
        return None
    ok = np.asarray(test["success"], dtype=bool)
    if mask is not None:
        ok = ok[np.asarray(mask, dtype=bool)]
    return Prop(int(ok.sum()), int(ok.size))


LEARNED_RULE = (
    "Grasps are learned: holds if the test success rate lies above the random-plan density "
    "with the 95% intervals apart (the lower end of the test's Wilson interval above the "
    "upper end of that of the same test made with the untrained learner, in details as "
    "random)."
)


def single_digit_claim(key: str, experiment: str, what: str) -> Claim:
    """The reported share of single-digit grasps (no claim of the paper's: its figures show
    grasps of two to five digits)."""
    return Claim(
        f"{key}.single_digit",
        experiment,
        f"Successful grasps that involve a single digit ({what}; reported).",
        "not given; the paper's figures show grasps of two to five digits",
        "share of successful test grasps",
        "Reported only.",
        None,
        show=lambda m: f"{m['measured']:.2f} ({m['count']:.3g} of {m['success']:.3g})",
    )


def pulling(test: TestData) -> dict[str, float] | None:
    """Successful test grasps with a contact whose push direction points out of the object
    (d . N < 0: a force it could only exert by pulling); None when the extras lack it."""
    if "min_dn" not in test:
        return None
    ok = np.asarray(test["success"], dtype=bool)
    pull = ok & (np.asarray(test["min_dn"], dtype=float) < 0)
    return {
        "measured": share(pull.sum(), ok.sum()),
        "count": int(pull.sum()),
        "success": int(ok.sum()),
    }


def pulling_claim(key: str, experiment: str, what: str) -> Claim:
    """The reported share of successful grasps with a pulling contact (no claim of the paper's:
    a contact pushes)."""
    return Claim(
        f"{key}.pulling_contact",
        experiment,
        f"Successful grasps with a contact that could only pull: its push direction points out "
        f"of the object, d . N < 0 ({what}; reported).",
        "not given; a contact pushes on the object",
        "share of successful test grasps",
        "Reported only.",
        None,
        show=lambda m: f"{m['measured']:.2f} ({m['count']:.3g} of {m['success']:.3g})",
    )


def outcome_kind(test: TestData) -> np.ndarray:
    """ "stable" (our criterion), "lockman" (Lockman et al.'s only) or "failed", per trial."""
    ok = np.asarray(test["success"], dtype=bool)
    lock = np.asarray(test["lockman"], dtype=bool)
    return np.where(ok, "stable", np.where(lock, "lockman", "failed"))


def pick(indices: Sequence[int], k: int) -> list[int]:
    """Up to ``k`` of ``indices``, spread over them (not just the first few)."""
    idx = list(indices)
    if len(idx) <= k:
        return idx
    return [idx[int(round(j * (len(idx) - 1) / max(1, k - 1)))] for j in range(k)]


def describe_trial(ev, test: TestData, i: int) -> str:
    """A rendering's title: the grasp in a grasp researcher's words (what touches, then the
    class), E_min, the approach (h) and the wrist (r)."""
    from ilgm.analysis.grasp_class import grasp_label, touching

    segs = [c.segment for c in ev.contacts]
    if ev.success:
        head = grasp_label(ev.grasp_class, segs)
    elif ev.lockman:
        head = f"Lockman grasp, not stable ({touching(segs)})"
    else:
        head = grasp_label("none", segs)
    e = f"{ev.error.value:.2f}" if ev.error.evaluable else "n/a"
    az, el = float(test["h_azimuth"][i]), float(test["h_elevation"][i])
    judged = f"; E_min {e}"
    p = getattr(ev, "physics", None)
    if p is not None:  # successModel physics: the verdict is MuJoCo's, E_min only beside it
        # (a line of its own: beside the grasp's name the panels' titles would overlap)
        if p.lifted:
            judged = f"\nheld in MuJoCo, slip {1000 * (p.lift_slip_m or 0.0):.1f} mm; E_min {e}"
        else:
            judged = f"\nnot held in MuJoCo; E_min {e}"
    text = f"{head}{judged}\napproach α {az:.0f}°, β {el:.0f}°"
    if "wrist_bank_deg" in test:
        text += f"; wrist bank {float(test['wrist_bank_deg'][i]):.0f}°"
    return text


def trial_source(run: RunData, test: TestData, i: int) -> str:
    """Which trial a rendering shows: seed, test log, trial (``ilgm show`` takes the same)."""
    return f"seed {run.spec.seed}, test '{test.name}' trial {int(test['trial'][i])}"


def grasp_items(run: RunData, test: TestData, indices: Sequence[int], prefix: str = ""):
    """Re-execute test trials (deterministic) and wrap them for ``viz.figures``; also checks
    that each re-execution reproduces the logged outcome."""
    from ilgm.reproduce.data import reexecute
    from ilgm.viz.figures import GraspItem

    items = []
    for i in indices:
        ev, cond = reexecute(run, test, int(i))
        if bool(ev.success) != bool(test["success"][i]):  # should never happen: say so
            prefix_i = "[re-execution differs from the log] "
        else:
            prefix_i = ""
        label = cond.label if cond.label != "object" else ""
        where = trial_source(run, test, int(i))
        title = (
            f"{prefix_i}{prefix}{label + chr(10) if label else ''}{where}\n"
            f"{describe_trial(ev, test, i)}"
        )
        items.append(GraspItem(ev.trial, cond.scene, title, contacts=tuple(ev.contacts)))
    return items
