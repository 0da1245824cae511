"""The profiles of the model (DESIGN D17): named sets of switches.

Where the paper's text and Oztop's 2002 simulator (repository ``uscbp/mns``, ``src/*.java``)
differ, or the paper is silent, the package offers both, each as one named *switch*. A
*profile* sets every switch at once: ``paper`` (the equations as written and the decisions in
docs/decisions.md: today's behaviour) or ``original`` (what the simulator did). Each switch
can also be set alone, in a resource file (``hpLearning alone``), in TOML
(``hpLearning = "alone"``) or on the command line (``--set hpLearning=original``); the words
``paper`` and ``original`` are accepted for every switch and mean its value in that profile.

This registry is the one place the switches are defined: the config tags (``schema``), their
documentation (docs/resource-files.md, docs/decisions.md "Profiles (D17)") and the code that
reads them follow it.

A third profile, ``hybrid``, measured in issue 14, is the ``paper`` profile with the
simulator's grasp cost and learner (``HYBRID_FROM_ORIGINAL``): the paper's body, contacts and
enclosure, where SE4's grasps carry between grid nodes (studies/se4_shift), with the
simulator's cost and learning, which raise SE4 from 4.7 to 57 of 100. A diagnostic, not a
reproduction: its successes rest on contacts that could only pull, which the simulator's cost
counts (``pullingContacts``), and almost none holds in physics (docs/results/hybrid/README.md,
docs/decisions.md "Profiles (D17)").

``where`` says which part of the model acts on a switch; a switch whose ``implemented`` is
False is carried through the config to the trial (a field of every resolved
``SimulationConfig``) but nothing acts on it yet.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "DEFAULT_PROFILE",
    "HYBRID_FROM_ORIGINAL",
    "MUJOCO_SWITCHES",
    "NUMBER_DEFAULTS",
    "PROFILE_NUMBERS",
    "PROFILES",
    "SWITCHES",
    "Switch",
    "profile_number",
    "profile_overrides",
    "profile_switches",
    "profile_value",
    "switch_choices",
    "switch_names",
]

PROFILES: tuple[str, ...] = ("paper", "original", "hybrid", "mujoco")
DEFAULT_PROFILE = "paper"
# The hybrid profile's switches at the simulator's value (the rest at the paper's): the grasp
# cost (c) and the simulator's learner (e-h, j).
HYBRID_FROM_ORIGINAL: frozenset[str] = frozenset(
    {"costModel", "viaMiss", "hpLearning", "contactRepeats", "testChoice", "se4Coding"}
)
# The mujoco profile (issue 23): the paper's mechanics, whose final postures suit physics
# (capsule contacts, collision stops: the overlap with the object is 0.2-0.4 mm against
# original's 7-8 mm), with these switches set apart (docs/decisions.md "Profiles (D17)").
# physicsTest both (issue 29): a success is a grip (the load along six directions) that is also
# lifted and shaken; the lift test alone accepts supports (docs/decisions.md "The `mujoco`
# profile's verdict"). The learner (issue 31): chosen on seeds 100-102 and validation
# locations of our own by the rule written before the tuning (docs/decisions.md "The
# `mujoco` profile's learner"): footnote 1's softmax at temperature 0.3 (PROFILE_NUMBERS),
# each weight the mean of its rewards, the most probable plan at test, training's
# Randomness at most 0.05.
MUJOCO_SWITCHES: dict[str, str | int] = {
    "successModel": "physics",
    "physicsTest": "both",
    "layerActivation": "softmax",
    "rewardAggregate": "mean",
    "testChoice": "argmax",
    "exploration": "0.05",
}
# The number tags a profile sets (auto tags: None means the profile's value): the softmax's
# temperature (issue 31) is 1 in every profile but where this says otherwise.
PROFILE_NUMBERS: dict[str, dict[str, float]] = {"mujoco": {"softmaxTemperature": 0.3}}
NUMBER_DEFAULTS: dict[str, float] = {"softmaxTemperature": 1.0}


def profile_number(profile: str, name: str) -> float:
    """The value of the number tag ``name`` in ``profile``."""
    if profile not in PROFILES:
        raise KeyError(f"unknown profile {profile!r} (profiles: {', '.join(PROFILES)})")
    return PROFILE_NUMBERS.get(profile, {}).get(name, NUMBER_DEFAULTS[name])


@dataclass(frozen=True)
class Switch:
    """One switch: its name (a config tag), its letter in issue 14, its value in each profile,
    the values it accepts (``choices``; an ``int`` switch takes a whole number >= 1), a
    one-line description, the part of the model that reads it, and whether that part acts on
    it yet."""

    name: str
    item: str
    paper: str | int
    original: str | int
    doc: str
    where: str
    implemented: bool
    kind: str = "choice"  # "choice" or "int"
    choices: tuple[str, ...] = ()

    def value(self, profile: str) -> str | int:
        """This switch's value in ``profile``."""
        if profile not in PROFILES:
            raise KeyError(f"unknown profile {profile!r} (profiles: {', '.join(PROFILES)})")
        if profile == "hybrid":
            return self.original if self.name in HYBRID_FROM_ORIGINAL else self.paper
        if profile == "mujoco":
            return MUJOCO_SWITCHES.get(self.name, self.paper)
        return self.paper if profile == "paper" else self.original


# fmt: off
# (a table: one switch per entry)
SWITCHES: tuple[Switch, ...] = (
    Switch(
        "contactModel", "a", "capsule", "centreline",
        "contacts: capsule touch (ours) or where a segment's centre line crosses a face, face "
        "normal, metacarpals never (simulator)",
        "mechanics", True, choices=("capsule", "centreline"),
    ),
    Switch(
        "palmModel", "b", "capsule", "virtual",
        "palm: its capsules touch, virtual finger by D10 (ours) or only a virtual finger along "
        "the palm normal, object centre behind the palm rejected (simulator)",
        "mechanics", True, choices=("capsule", "virtual"),
    ),
    Switch(
        "costModel", "c", "eq4", "simulator",
        "grasp cost: eq. 4 (ours, D1) or ((2 - TORW)|F| + TORW|T|)/M + slipCost x slip "
        "(ContactList.costNewton)",
        "mechanics", True, choices=("eq4", "simulator"),
    ),
    Switch(
        "forceSearch", "c", "exact", "exact",
        "contact forces by the exact solve (both profiles) or the simulator's random "
        "hill-climb stopping at cost 0.5",
        "mechanics", False, choices=("exact", "hillclimb"),
    ),
    Switch(
        "enclosureModel", "d", "independent", "synergy",
        "enclosure: each digit joint flexes alone (ours) or all together at the simulator's "
        "fixed ratios, no flexion during the approach",
        "mechanics", True, choices=("independent", "synergy"),
    ),
    Switch(
        "viaMiss", "e", "continue", "abort",
        "a via point not reached: the attempt goes on and is evaluated (ours), or it is "
        "aborted, H alone punished with 10 x rs_neg, not counted in MAXBABBLE (simulator)",
        "session", True, choices=("continue", "abort"),
    ),
    Switch(
        "hpLearning", "f", "spread", "alone",
        "Hand Position learning: eta / MAXROTATE on the chosen unit's population code (D4, "
        "eq. 9) or 5 x eta / MAXROTATE on the chosen unit alone (simulator)",
        "learner", True, choices=("spread", "alone"),
    ),
    Switch(
        "contactRepeats", "g", 1, 30,
        "times each attempt that touches the object is reinforced (simulator: 30, the first "
        "such attempt of a session once)",
        "session", True, kind="int",
    ),
    Switch(
        "testChoice", "h", "sample", "fires",
        "test-time choice: sample the layer's distribution (D7) or 'fires first': each unit "
        "fires with probability p / p_max - 0.2, the winner drawn among those that fired; or "
        "argmax, the most probable unit (ties drawn by the seed): the plan the learner rates "
        "best, the greedy policy a learned distribution is judged by (issue 31)",
        "learner", True, choices=("sample", "fires", "argmax"),
    ),
    Switch(
        "hpRanges", "i", "full", "simulator",
        "preferred values: H azimuth -180..180, elevation -90..90, radius hand_locRAD_min.."
        "max; R bank -180..80 (ours, D12) or azimuth -30..90, elevation -60..60, radius 400 "
        "(to the wrist), bank +10..-180 (simulator)",
        "learner", True, choices=("full", "simulator"),
    ),
    Switch(
        "se4Coding", "j", "fractional", "nearest",
        "SE4 location code: centred on the exact location (ours) or exp(-d^2) around the "
        "nearest grid node, clipped at the edges (simulator); gridRAD auto follows: 1100 / 1300",
        "affordance", True, choices=("fractional", "nearest"),
    ),
    Switch(
        "rewardForm", "k", "exp", "linear",
        "reward of a stable grasp: 0.5 + exp(-E) (eq. 5) or 1.5 - E (Object3d.reinforceGrasp)",
        "mechanics", True, choices=("exp", "linear"),
    ),
    Switch(
        "transportContact", "l", "stop", "ignore",
        "the transport to the via point: stops where the hand touches the object (ours) or "
        "passes through it, the object met only in the approach (simulator's REACH1)",
        "mechanics", True, choices=("stop", "ignore"),
    ),
    Switch(
        "collisionModel", "m", "touch", "points",
        "the reflex: a digit step that enters the object is backed off to the first touch "
        "(ours) or kept, and a segment wholly inside is no contact (simulator's GRASP1); "
        "points: as inside, and a segment collides in the approach and the reflex only when "
        "its distal end or middle is inside (the simulator's segmentCollision)",
        "mechanics", True, choices=("touch", "inside", "points"),
    ),
    Switch(
        "wristTiming", "n", "gradual", "at_approach",
        "the wrist turns to r over the transport and approach (ours) or at once when the "
        "approach starts, a colliding first step backed off toward the unrotated via posture",
        "mechanics", True, choices=("gradual", "at_approach"),
    ),
    Switch(
        "handModel", "o", "ours", "simulator",
        "the hand's geometry: ours (parallel fingers, centred knuckles, docs/body.md) or the "
        "simulator's as it babbles (erharm.seg after Hand.adjustHand: fanned fingers, each "
        "flexing about its own axis; its knuckles and thumb base)",
        "mechanics", True, choices=("ours", "simulator"),
    ),
    Switch(
        "palmDistance", "p", "alongNormal", "throughCentre",
        "with palmModel virtual, the palm's distance to the object: along the palm normal from "
        "the palm centre (ours) or to the nearer crossing of the line through the object's "
        "centre along the palm normal (Hand.contact)",
        "mechanics", True, choices=("alongNormal", "throughCentre"),
    ),
    Switch(
        "reachModel", "q", "straight", "simulator",
        "MG steps 2-3: steps of eq. 20 to the via point, then straight to the object (ours), "
        "or the simulator's REACH1 and REACH2 (fixed-gain Jacobian-transpose ticks, a "
        "colliding posture blended back toward the last free one)",
        "mechanics", True, choices=("straight", "simulator"),
    ),
    Switch(
        "contactFace", "r", "nearest", "crossed",
        "a contact's point and normal: the object's surface point nearest the segment (ours) "
        "or, on a polytope, where the centre line crosses the first crossed face in the "
        "simulator's face order (Hand.addseg_and_child)",
        "mechanics", True, choices=("nearest", "crossed"),
    ),
    Switch(
        "successModel", "s", "criterion", "criterion",
        "what makes a trial a success: eq. 5's stability criterion, or the grasp held in "
        "MuJoCo through the squeeze, gravity, a lift and a shake, the reward eq. 5's shape "
        "on its slip (issue 23; the mujoco profile)",
        "stability", True, choices=("criterion", "physics"),
    ),
    Switch(
        "hpUpdate", "t", "attempt", "attempt",
        "when the Hand Position weights learn: after every grasp attempt with its reward "
        "(eq. 16), or once per reach with the largest reward of its wrist attempts (the 2002 "
        "author's proposal, temp/readme Kol3.16)",
        "learner", True, choices=("attempt", "reach"),
    ),
    Switch(
        "layerActivation", "u", "eq7", "eq7",
        "a layer's probabilities from its net input: eq. 7's rectified net input over its sum "
        "(the paper; the simulator's avgsoftmax), or footnote 1's softmax at softmaxTemperature "
        "x the layer's rate, whose peak grows with the reward differences, not their ratio to "
        "the initial net input (issue 31)",
        "learner", True, choices=("eq7", "softmax"),
    ),
    Switch(
        "rewardAggregate", "v", "sum", "sum",
        "what a weight holds: eq. 16's sum of eta rs over the trials it was credited in, which "
        "grows with how often a unit was tried, or the credit-weighted mean of eta rs (the "
        "initial weight counting as one trial of reward 0), which tends to the unit's expected "
        "reward (issue 31)",
        "learner", True, choices=("sum", "mean"),
    ),
    Switch(
        "physicsTest", "w", "lift", "lift",
        "successModel physics: what a success is: the lift test (held under gravity, lifted "
        "and shaken), the six-direction test (held with the object's weight along each of "
        "+-x, +-y, +-z: a grip, not a support; issue 29) or both; the logs keep both verdicts",
        "stability", True, choices=("lift", "six", "both"),
    ),
    Switch(
        "exploration", "x", "table", "table",
        "training's Randomness (eqs. 8, 13): the experiment's table value, or at most this "
        "number (the table's when lower), so that training practises what it has found (SE4's "
        "table has 1: every training plan uniform; issue 31)",
        "learner", True, choices=("table", "0.5", "0.2", "0.1", "0.05", "0"),
    ),
)
# fmt: on

_BY_NAME = {s.name: s for s in SWITCHES}


def switch_names() -> tuple[str, ...]:
    """The switches' names, in registry order."""
    return tuple(_BY_NAME)


def profile_value(profile: str, name: str) -> str | int:
    """The value of switch ``name`` in ``profile``."""
    return _BY_NAME[name].value(profile)


def profile_switches(profile: str) -> dict[str, str | int]:
    """Every switch's value in ``profile``."""
    return {s.name: s.value(profile) for s in SWITCHES}


def switch_choices(name: str) -> tuple[str, ...]:
    """The values switch ``name`` accepts (a choice switch's; the one list of them that the
    code reading the switch checks against)."""
    return _BY_NAME[name].choices


def profile_overrides(profile: str | None, overrides: dict[str, str]) -> dict[str, str]:
    """``--profile`` joined to the ``--set`` overrides (the profile first: a switch set by
    ``--set`` wins over its profile's value, whichever order they were typed in)."""
    from ilgm.config.errors import ConfigError

    if profile is None:
        return overrides
    if any(k.strip().lower() == "profile" for k in overrides):
        raise ConfigError(
            "the profile is given twice (--profile and --set profile=...)",
            source="--profile",
            tag="profile",
        )
    return {"profile": profile, **overrides}
