"""The report's generated prose: what the code knows of its own departures from the paper
(``CAUSES``, written once in the report, and which bear on each claim), where this run differs
from the paper and why (``differences``), and the observations on values without a claim.
Plain text; report.html escapes and places it (``reproduce.report``)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from ilgm.reproduce.specs import Budget

# What the code knows of its own departures from the paper (docs/decisions.md), by topic.
CAUSES: dict[str, str] = {
    "budget": "This reproduction trained with {budget}; the paper's claims are about models "
    "trained with its full budgets (Appendix 3), and fewer trials leave the distributions "
    "closer to uniform.",
    "noise": "Counts out of 10 test trials carry binomial noise of about ±1.5 (one standard "
    "deviation at a rate of 0.5): the Wilson interval of 6 of 10 runs from 3.1 to 8.3, and a "
    "claim holds only if the paper's count lies inside ours (--seeds K pools more trials and "
    "counts the spread between seeds).",
    "table": "The SE2 table is ours (the paper does not describe it): a board 600 x 600 x 40 "
    "centred on the object; with the table below the object the arm starts from a rest posture "
    "with the hand above the board's near edge, and any arm or hand segment in the board is a "
    "collision (rs_neg) (docs/decisions.md, 'The SE2 table').",
    "beta": "The cost's weights are ours (the paper gives the form of E, not its weights): the "
    "slip term beta = 0.1 per radian summed over contacts, alpha = 0.5; a larger beta rejects "
    "more grasps, a smaller one accepts contact sets that push tangentially "
    "(docs/decisions.md, 'beta').",
    "push": "Contact forces push along the direction the contact point moves when its whole "
    'digit flexes (D1, PUSH_MODEL "digit"); the original simulator used the segment\'s own '
    "joint only. This decides which contact sets are stable, hence which classes are learned "
    "(docs/decisions.md, 'D1, push directions').",
    "solve": "E_min is the exact minimum of eq. 4 over the force magnitudes (a convex program), "
    "where the original hill-climbed to a good-enough cost: marginal grasps fare differently.",
    "weights": "Initial weights are uniform with each source unit's outgoing weights of unit "
    "length (columns), where the original normalised rows and used a softmax; with the paper's "
    "linear normalisation this lets successes shape the distribution within the budget "
    "(docs/decisions.md, 'Initial weights').",
    "classes": "Grasp classes follow D14: power whenever the palm (real or virtual, D10) is a "
    "contact; a lateral pinch needs the thumb and the index only, the index touching with its "
    "side (normal within 45° of the hand's transverse axis).",
    "dowel": "The dowel is the original's (radius 100, length 700); the hand starts horizontal, "
    "palm down; the orientation difference is that of the across-knuckles axis and the dowel in "
    "the frontal plane, over transport and approach; 'constant' means within 15°.",
    "lockman": "Lockman et al.'s criterion is modelled as a stable grasp or a finger with both "
    "phalanges on the dowel (D14); the paper does not say how it applied it to the model.",
    "location": "SE4's grid (PAR and MER -45..45, radius 1100) and the half-step shift of the "
    "test locations are ours; the paper shows the grid only in Fig. 13a.",
}

_TOPICS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("se1a.", ("weights",)),
    ("se1b.", ("beta", "push", "solve", "classes", "weights")),
    ("se2", ("table", "beta", "push", "classes")),
    ("se3a.ten.", ("noise", "beta", "push", "lockman", "dowel")),
    ("se3a.", ("beta", "push", "dowel")),
    ("se3b.", ("beta", "push", "dowel")),
    ("se3.", ("dowel", "weights")),
    ("se4.", ("location", "beta", "push")),
)


def cause_topics(record_id: str, budget: Budget) -> list[str]:
    """The keys of ``CAUSES`` that bear on a claim, most likely first."""
    topics: list[str] = []
    if budget.scale < 1.0:
        topics.append("budget")
    for prefix, ts in _TOPICS:
        if record_id.startswith(prefix):
            topics += [t for t in ts if t not in topics]
            break
    return topics


def causes_for(record_id: str, budget: Budget) -> list[str]:
    """The known departures that bear on a claim, most likely first."""
    return [CAUSES[t].format(budget=budget.describe()) for t in cause_topics(record_id, budget)]


def _value(records: Sequence[Mapping[str, Any]], rid: str) -> float | None:
    for r in records:
        if r["id"] == rid:
            return r["measured"]
    return None


def _rates(records, crit: str) -> str:
    vals = [_value(records, f"se3a.hundred.{crit}.{t}") for t in ("0", "45", "90")]
    return ", ".join("—" if v is None else f"{v:.2f}" for v in vals)


def _group_hint(exp: str, rs: Sequence[Mapping[str, Any]], records) -> str | None:
    """One sentence from the data on what the failing claims' numbers say together."""
    ids = {r["id"] for r in rs}
    if exp == "SE1b" and any(i.endswith(".two_digit_rare") for i in ids):
        d = next((r for r in records if r["id"] == "se1b.pooled.two_digit_rare"), rs[0])
        det = d.get("details") or {}
        m, three = det.get("n_two", 0) or 0, det.get("n_three_plus", 0) or 0
        return (
            f"Precision-type grips are few and mostly two-digit (pooled: {m:.3g} with two "
            f"digits, {three:.3g} with three or more): two contacts (thumb and index, or two "
            "fingertips) pass our stability criterion more often than three or more."
        )
    if exp == "SE3a" and any(i.startswith(("se3a.ten.", "se3a.hundred.")) for i in ids):
        return (
            f"Over 100 trials per orientation (0°, 45°, 90°) the stable rates are "
            f"{_rates(records, 'stable')} (paper 0.6, 0, 0.4) and the Lockman rates "
            f"{_rates(records, 'lockman')} (paper 0.8, 0.7, 0.5)."
        )
    if exp == "SE3a/SE3b":
        end = next((r for r in records if r["id"] == "se3.fig9b.end"), None)
        rob = next((r for r in records if r["id"] == "se3.robust"), None)
        bits = []
        if end and end["measured"] is not None:
            d = end["details"]
            bits.append(f"mismatch at contact off {d.get('off', 0):.2f}, on {d.get('on', 0):.2f}")
        if rob and rob["measured"] is not None:
            d = rob["details"]
            bits.append(f"stable success off {d.get('off', 0):.2f}, on {d.get('on', 0):.2f}")
        v90 = _value(records, "se3b.success.90")
        if v90 is not None:
            bits.append(f"SE3b's stable success on the vertical dowel {v90:.2f}")
        if bits:
            return "The affordance-on model does not do better here: " + "; ".join(bits) + "."
    if exp == "SE3b" and "se3b.supination_both" in ids:
        r = next(r for r in rs if r["id"] == "se3b.supination_both")
        d = r["details"] or {}
        return (
            f"On the horizontal dowel {d.get('n_supinated') or 0:.3g} successful grasps end "
            f"supinated and {d.get('n_pronated') or 0:.3g} pronated: one of the two postures "
            "of Fig. 10 A1/A2 is not shown to be learned."
        )
    if exp == "SE4" and "se4.generalization" in ids:
        r = next(r for r in rs if r["id"] == "se4.generalization")
        d = r["details"] or {}
        return (
            f"{r['measured']:.3g} of 100 untrained locations grasped (inside the training "
            f"patch {d.get('inside', 0):.3g} of {d.get('n_inside', 0):.3g})."
        )
    return None


def differences(records: Sequence[Mapping[str, Any]], budget: Budget) -> list[dict[str, Any]]:
    """ "Where we differ and why", one entry per experiment with claims that do not hold:
    ``items`` (each claim, paper versus this run), ``hint`` (what the numbers say together,
    generated) and ``causes`` (the departures of ours that bear on them, docs/decisions.md)."""
    groups: dict[str, list[Mapping[str, Any]]] = {}
    for r in records:
        if r["holds"] is False:
            groups.setdefault(r["experiment"], []).append(r)
    out = []
    for exp, rs in groups.items():
        items = []
        for r in rs:
            ci = f", 95% CI {r['ci95'][0]:.3g} to {r['ci95'][1]:.3g}" if r.get("ci95") else ""
            items.append(
                f"{r['claim']} Paper: {r['paper']}; this run: "
                f"{r.get('measured_text') or r['measured']}{ci}."
            )
        out.append(
            {
                "experiment": exp,
                "items": items,
                "hint": _group_hint(exp, rs, records),
                "causes": causes_for(rs[0]["id"], budget)[:4],
                "cause_keys": cause_topics(rs[0]["id"], budget)[:4],
                "ids": [r["id"] for r in rs],
            }
        )
    return out


def differences_text(records: Sequence[Mapping[str, Any]], budget: Budget) -> list[str]:
    """``differences`` as one plain-text paragraph per experiment."""
    return [
        f"{g['experiment']}: "
        + " ".join(g["items"])
        + (f" {g['hint']}" if g["hint"] else "")
        + (" What we think causes it: " + " ".join(g["causes"]) if g["causes"] else "")
        for g in differences(records, budget)
    ]


def observations(records: Sequence[Mapping[str, Any]]) -> list[str]:
    """Sentences on values without a claim that bear on the differences (generated)."""
    out = []
    single = [r for r in records if r["id"].endswith(".single_digit") and r["measured"] is not None]
    many = [r for r in single if r["measured"] > 0.2]
    if many:
        out.append(
            "Single-digit grasps: "
            + "; ".join(
                f"{r['experiment']} {r.get('measured_text') or r['measured']}" for r in many
            )
            + " of the successful test grasps involve one digit only (the palm and the thumb "
            "tip, or the two phalanges of one finger on an edge). Our stability criterion (eq. "
            "4 with the forces' directions fixed by the hand, D1) accepts them; the paper's "
            "figures show grasps of two to five digits. A palm plus one digit counts as a power "
            "grasp (D14), so they weigh on every class count above."
        )
    pulls = [
        r
        for r in records
        if r["id"].endswith(".pulling_contact")
        and r["measured"] is not None
        and r["measured"] > 0.1
    ]
    if pulls:
        out.append(
            "Pulling contacts: "
            + "; ".join(
                f"{r['experiment']} {r.get('measured_text') or r['measured']}" for r in pulls
            )
            + " of the successful test grasps have a contact whose push direction points out "
            "of the object (d . N < 0: a force it could only apply by pulling), e.g. the back "
            "of the hand against the object opposed by a thumb tip. In eq. 1 as implemented, "
            "F_net = sum f (d . N) N with f >= f_min, such a contact balances a pushing one; the "
            "paper's slip condition (eq. 3) would reject any force outside the friction cone, "
            "but here it is the soft term beta acos(d . N) with beta = 0.1, which costs a "
            "pulling contact at most 0.31. We read this as a defect of our stability model (a "
            "contact should be required to push, d . N > 0), not as the paper's; it inflates "
            "the power class and the success rates."
        )
    rates = [
        r
        for r in records
        if r["id"].endswith(".success") and r["measured"] is not None and r["id"].count(".") <= 2
    ]
    if rates:
        out.append(
            "Test success rates after training: "
            + "; ".join(f"{r['id'].rsplit('.', 1)[0]} {r['measured']:.2f}" for r in rates)
            + ". The paper "
            "gives none (but SE4's 85/100); the classes and positions above are measured on "
            "these successful test grasps, so a low rate leaves them on few grasps."
        )
    return out


# Where each cause's paragraph stands (written once) and its short name in the links.
CAUSE_NAMES: dict[str, str] = {
    "budget": "reduced budget",
    "noise": "ten-trial noise",
    "table": "the SE2 table",
    "beta": "the cost's weights (beta)",
    "push": "push directions (D1)",
    "solve": "the exact E_min",
    "weights": "initial weights",
    "classes": "grasp classes (D14)",
    "dowel": "the dowel and its measures",
    "lockman": "Lockman's criterion",
    "location": "SE4's grid",
}
