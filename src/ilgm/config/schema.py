"""Every tag a simulation config knows: its kind, default, range and provenance.

The table ``TAGS`` is the single source of truth: the dataclass fields, the parsers, the
writers and ``docs/resource-files.md`` all follow it (a test checks the dataclass and the doc
against it). Tag names are the paper's (Appendix 3) where it gives one; the others are ours, in
its style, and marked ``origin="ours"``.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ilgm import bounds
from ilgm.config.errors import Problem
from ilgm.config.profiles import DEFAULT_PROFILE, PROFILES, SWITCHES, profile_value

NA = "N/A"  # the paper's marker for an absent layer or loop level

REACH_TARGETS = tuple(f"{f}{j}" for f in ("INDEX", "MIDDLE", "THUMB") for j in range(3))
OBJECT_TYPES = ("sphere", "cube", "cylinder")
# A cylinder's cross-section and its side count (ilgm.world.objects.Cylinder; 0 round).
CYLINDER_SECTIONS = ("round", "hexagonal")
CYLINDER_SIDES = {"round": 0, "hexagonal": 6}
TABLE_MODES = ("none", "below", "above")
PULLING_CONTACTS = ("apart", "counted")


def pulling_contacts_for(cost_model: str) -> str:
    """pullingContacts' automatic value: counted with the simulator's cost (its
    ContactList.newton took every contact), apart with eq. 4 (D1)."""
    return "counted" if cost_model == "simulator" else "apart"


AFFORDANCES = ("existence", "tilt", "tilt_off", "location")

# The original simulator's object sizes (DESIGN, "Facts from the original simulator"):
# dodecahedron circumradius, cube side, dowel radius.
DEFAULT_OBJECT_SIZE = {"sphere": 132.0, "cube": 66.0, "cylinder": 100.0}

_TRUE = ("on", "true", "yes", "1")
_FALSE = ("off", "false", "no", "0")
_AUTO = "auto"


@dataclass(frozen=True)
class Tag:
    """One tag. ``kind`` is int | float | choice | bool | floats (a list of floats).
    ``na``: N/A allowed (stored as None). ``auto``: the default is computed from other tags
    (stored as None until resolved; "auto" in a file asks for it explicitly)."""

    name: str
    kind: str
    default: Any
    group: str
    doc: str
    # "paper": Appendix 3 names it and gives the default; "ours": the paper leaves it open;
    # "paper tag, our default": named by the paper, but no default example given.
    origin: str = "paper"
    na: bool = False
    auto: bool = False
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False  # lo excluded (> lo rather than >= lo)
    choices: tuple[str, ...] = ()
    # Accepted spellings -> the canonical value (as text): objectType's "dowel" -> cylinder, a
    # switch's "paper" / "original" -> its value in that profile.
    aliases: tuple[tuple[str, str], ...] = ()
    note: str = ""  # appended to a bad value's message (e.g. the aliases a switch accepts)

    # -- reading -------------------------------------------------------------------------

    def parse_tokens(self, tokens: list[str]) -> Any:
        """The value of this tag from the whitespace-separated words of a resource line."""
        if not tokens:
            raise Problem(self.name, f"{self.name} has no value")
        if self.kind == "floats":
            words = [w for t in tokens for w in t.strip("[]").split(",") if w]
            if len(words) == 1 and _is_na(words[0]):
                return self._none(words[0])
            if not words:
                raise Problem(self.name, f"{self.name} has no value")
            return tuple(self._float(w) for w in words)
        if len(tokens) > 1:
            raise Problem(
                self.name, f"{self.name} takes one value, got {len(tokens)}: {' '.join(tokens)}"
            )
        return self._parse_word(tokens[0])

    def coerce(self, value: Any) -> Any:
        """A Python value (from TOML, an override dict or the dataclass constructor) made into
        this tag's type; strings go through the resource-file reading."""
        if isinstance(value, str):
            return self.parse_tokens(value.split())
        if value is None:
            return self._none(NA)
        if self.kind == "bool":
            if isinstance(value, bool):
                return value
            raise Problem(self.name, f"{self.name} must be on or off, got {value!r}")
        if self.kind == "floats":
            if isinstance(value, int | float) and not isinstance(value, bool):
                value = (value,)
            if not isinstance(value, list | tuple) or not value:
                raise Problem(self.name, f"{self.name} must be a list of numbers, got {value!r}")
            return tuple(self._number(v, float) for v in value)
        if self.kind == "choice":
            raise Problem(self.name, f"{self.name} must be one of {self._choice_list()}")
        return self._number(value, int if self.kind == "int" else float)

    def check(self, value: Any) -> Any:
        """The value if it is inside this tag's range, else a Problem that names the range."""
        if value is None or self.kind in ("choice", "bool"):
            return value
        for v in value if self.kind == "floats" else (value,):
            low_bad = self.lo is not None and (v <= self.lo if self.lo_open else v < self.lo)
            high_bad = self.hi is not None and v > self.hi
            bounded = self.hi in _BOUNDS  # an upper bound for safety, not the tag's range
            if low_bad and bounded:
                op = ">" if self.lo_open else ">="
                raise Problem(self.name, f"{self.name} = {_fmt(v)} must be {op} {_fmt(self.lo)}")
            if high_bad and bounded:
                raise Problem(
                    self.name,
                    f"{self.name} = {_fmt(v)} is above its bound {_fmt(self.hi)} "
                    '(docs/resource-files.md, "Bounds")',
                )
            if low_bad or high_bad:
                raise Problem(self.name, f"{self.name} = {_fmt(v)} {self.range_text()}")
        return value

    def range_text(self) -> str:
        """'is outside [0, 1]', 'must be > 0', ... as the message after 'TAG = value'."""
        op = ">" if self.lo_open else ">="
        if self.lo is not None and self.hi is not None:
            left = "(" if self.lo_open else "["
            return f"is outside {left}{_fmt(self.lo)}, {_fmt(self.hi)}]"
        if self.lo is not None:
            return f"must be {op} {_fmt(self.lo)}"
        if self.hi is not None:
            return f"must be <= {_fmt(self.hi)}"
        return ""

    # -- writing -------------------------------------------------------------------------

    def format_res(self, value: Any) -> str:
        if value is None:
            return NA
        if self.kind == "bool":
            return "on" if value else "off"
        if self.kind == "floats":
            return " ".join(_fmt(v) for v in value)
        if self.kind == "float":
            return _fmt(value)
        return str(value)

    def format_toml(self, value: Any) -> str:
        if value is None:
            return f'"{NA}"'
        if self.kind == "bool":
            return "true" if value else "false"
        if self.kind == "choice":
            return f'"{value}"'  # choices are plain words: no escaping needed
        if self.kind == "floats":
            return "[" + ", ".join(repr(float(v)) for v in value) + "]"
        if self.kind == "float":
            return repr(float(value))  # repr round-trips a float exactly
        return str(int(value))

    # -- helpers -------------------------------------------------------------------------

    def _parse_word(self, word: str) -> Any:
        if _is_na(word):
            return self._none(word)
        if self.auto and word.lower() == _AUTO:
            return None
        low = word.lower()
        for alias, canonical in self.aliases:
            if low == alias:
                return canonical if self.kind == "choice" else self._parse_word(canonical)
        if self.kind == "choice":
            for c in self.choices:
                if low == c.lower():
                    return c
            raise Problem(
                self.name, f"{self.name} = {word} is not one of {self._choice_list()}{self.note}"
            )
        if self.kind == "bool":
            if word.lower() in _TRUE:
                return True
            if word.lower() in _FALSE:
                return False
            raise Problem(self.name, f"{self.name} = {word} must be on or off")
        if self.kind == "int":
            try:
                return int(word)
            except ValueError:
                return self._number(self._float(word), int)
        return self._float(word)

    def _float(self, word: str) -> float:
        try:
            v = float(word)
        except ValueError:
            raise Problem(self.name, f"{self.name} = {word} is not a number{self.note}") from None
        if not math.isfinite(v):
            raise Problem(self.name, f"{self.name} = {word} is not a finite number")
        return v

    def _number(self, value: Any, typ: type) -> Any:
        if isinstance(value, np.integer | np.floating):  # a numpy scalar: its Python value
            value = value.item()
        # bool is an int in Python; a true/false here is a mistake, not 1/0.
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise Problem(self.name, f"{self.name} must be a number, got {value!r}")
        if not math.isfinite(value):
            raise Problem(self.name, f"{self.name} = {value} is not a finite number")
        if typ is int:
            if isinstance(value, int):  # exact: float() of a large int rounds it
                return value
            if float(value) != int(value):
                raise Problem(self.name, f"{self.name} = {_fmt(value)} must be a whole number")
            return int(value)
        return float(value)

    def _none(self, word: str) -> None:
        if self.na or self.auto:
            return None
        raise Problem(self.name, f"{self.name} cannot be {word}")

    def _choice_list(self) -> str:
        return ", ".join(self.choices)


def _is_na(word: str) -> bool:
    return word.upper() == NA


def _fmt(v: float) -> str:
    """A number as short as it reads exactly: 150.0 -> '150', 0.85 -> '0.85'."""
    if isinstance(v, int):
        return str(v)
    if float(v).is_integer() and abs(v) < 1e15:
        return str(int(v))
    return repr(float(v))


# Bounds with reasons (issue 10), checked before anything runs:
# - a layer's own memory is linear in its units (learn/layer.py tabulates codes only up to
#   1024 units), but the weights between two layers grow as the product of their units
#   (W_HR): at most MAX_LAYER_UNITS units a layer (2048 x 2048 weights: 32 MB; the paper's
#   largest layer has 1000);
# - lengths at most MAX_LENGTH units, about six times the arm's reach (upper arm 800 +
#   forearm 700 + hand, docs/body.md): farther is out of any grasp, and keeps the compiled
#   trial's arithmetic far from overflow;
# - trials at most MAX_TRIALS (a billion: days at thousands of trials a second), learning
#   rates and weights of the cost at most MAX_RATE (the paper's are below 1).
MAX_LAYER_UNITS = 2048
MAX_LENGTH = bounds.MAX_LENGTH  # one figure for the config and the API (ilgm.bounds)
MAX_TRIALS = 1_000_000_000
MAX_RATE = 1000.0
MAX_CONDITIONS = 1000  # objectTILT values (one input condition each)
_BOUNDS = {MAX_LAYER_UNITS, MAX_LENGTH, MAX_TRIALS, MAX_RATE, 1e6, bounds.SEED_MAX}


def _layer(name: str, default: int | None, doc: str, na: bool) -> Tag:
    return Tag(name, "int", default, "layers", doc, na=na, lo=1, hi=MAX_LAYER_UNITS)


_ROT_DOC = "Wrist Rotation (R) layer units along {} (N/A: no R layer; all three together)"
_LOC_DOC = "Hand Position (H) layer units along {}"

# fmt: off
# (a table: one tag per entry reads better than one argument per line)
TAGS_LIST: tuple[Tag, ...] = (
    # Layer sizes: Appendix 3 eqs. 26-27 (defaults 9x9x1 and 7x7x1).
    _layer("hand_rotBANK_code_len", 9, _ROT_DOC.format("BANK (supination-pronation)"), True),
    _layer("hand_rotPITCH_code_len", 9, _ROT_DOC.format("PITCH (extension-flexion)"), True),
    _layer("hand_rotHEADING_code_len", 1, _ROT_DOC.format("HEADING (radial/ulnar dev.)"), True),
    _layer("hand_locMER_code_len", 7, _LOC_DOC.format("MER (azimuth)"), False),
    _layer("hand_locPAR_code_len", 7, _LOC_DOC.format("PAR (elevation)"), False),
    _layer("hand_locRAD_code_len", 1, _LOC_DOC.format("RAD (radius)"), False),
    Tag(
        "vf_code_len", "int", 10, "layers",
        "Virtual Finger (V) layer units (the paper: ten units)", origin="ours", lo=1,
        hi=MAX_LAYER_UNITS,
    ),
    # Learning session: eq. 28.
    Tag(
        "MAXREACH", "int", 5, "session",
        "reaches per input condition before the next condition (N/A: no such level)",
        na=True, lo=1, hi=MAX_TRIALS,
    ),
    Tag(
        "MAXROTATE", "int", 7, "session",
        "grasp attempts (wrist rotations) per reach (N/A: no such level)", na=True, lo=1,
        hi=MAX_TRIALS,
    ),
    Tag(
        "MAXBABBLE", "int", 10000, "session", "reach/grasp attempts in all", lo=1,
        hi=MAX_TRIALS,
    ),
    Tag(
        "weightSave", "int", 4500, "session", "save the weights every this many attempts", lo=1,
        hi=MAX_TRIALS,
    ),
    Tag(
        "Reach2Target", "choice", "INDEX1", "session",
        "end effector of the reach: [INDEX, MIDDLE, THUMB] x [0 knuckle, 1, 2 tip]",
        choices=REACH_TARGETS,
    ),
    # Grasp stability: eq. 29.
    Tag(
        "costThreshold", "float", 0.8, "stability",
        "E_threshold: a grasp with E_min above it is punished", lo=0, lo_open=True,
        hi=MAX_RATE,
    ),
    Tag(
        "palmThreshold", "float", 150.0, "stability",
        "object-to-palm distance (length units) under which the palm is a virtual finger",
        lo=0, lo_open=True, hi=MAX_LENGTH,
    ),
    Tag(
        "costAlpha", "float", 0.5, "stability",
        "alpha of eq. 4: the weight of the force term (the torque term has 1 - alpha)",
        origin="ours", lo=0, hi=1,
    ),
    Tag(
        "costBeta", "float", 0.1, "stability",
        "beta of eq. 4: the weight of the slip term, per radian of tilt, summed over contacts",
        origin="ours", lo=0, hi=MAX_RATE,
    ),
    Tag(
        "negReinforcement", "float", -0.05, "stability",
        "rs_neg, the reward of a failed attempt (the paper: -0.1 < value < 0 works best)",
        lo=-MAX_RATE, hi=0,
    ),
    # Exploration and learning: eq. 25, and what the paper leaves open.
    Tag(
        "Randomness", "float", 0.95, "learning",
        "alpha: probability that a plan parameter is drawn uniformly (1 = always random)",
        origin="paper tag, our default", lo=0, hi=1,
    ),
    Tag(
        "eta", "float", 0.5, "learning", "base learning rate (eq. 25)", lo=0, lo_open=True,
        hi=MAX_RATE,
    ),
    Tag(
        "sigma2", "float", 0.25, "learning",
        "sigma^2 of the population codes (eqs. 9, 14); delta is the (unsquared) distance "
        "between unit indices (D5)",
        origin="ours", lo=0, lo_open=True, hi=1e6,
    ),
    Tag(
        "seed", "int", 0, "learning", "seed of the run's random generator", origin="ours", lo=0,
        hi=bounds.SEED_MAX,
    ),
    # The object (ours, except minTILT/maxTILT, eq. 24).
    Tag(
        "objectType", "choice", "sphere", "object",
        "target object: sphere (a dodecahedron), cube or cylinder (the dowel)",
        origin="ours", choices=OBJECT_TYPES,
        aliases=(("dodecahedron", "sphere"), ("dowel", "cylinder")),
    ),
    Tag(
        "objectSize", "float", None, "object",
        "sphere: circumradius (132); cube: side (66); cylinder: radius (100). auto: by type",
        origin="ours", auto=True, lo=0, lo_open=True, hi=MAX_LENGTH,
    ),
    Tag(
        "objectLength", "float", 700.0, "object", "cylinder length", origin="ours",
        lo=0, lo_open=True, hi=MAX_LENGTH,
    ),
    Tag(
        "cylinderSection", "choice", "round", "object",
        "cylinder cross-section: round, or hexagonal (the original simulator's bar: a prism "
        "of circumradius objectSize, flat faces up and down at tilt 0)",
        origin="ours", choices=CYLINDER_SECTIONS,
    ),
    Tag(
        "objectLocPAR", "float", -20.0, "object",
        "object centre from the shoulder: elevation (degrees; + up)", origin="ours",
        lo=-90, hi=90,
    ),
    Tag(
        "objectLocMER", "float", 0.0, "object",
        "object centre from the shoulder: azimuth (degrees; + to the right)", origin="ours",
        lo=-180, hi=180,
    ),
    Tag(
        "objectLocRAD", "float", 1100.0, "object",
        "object centre from the shoulder: distance (length units)", origin="ours",
        lo=0, lo_open=True, hi=MAX_LENGTH,
    ),
    Tag(
        "objectTILT", "floats", (0.0,), "object",
        "cylinder tilt(s) in the frontal plane (degrees; 0 horizontal, 90 vertical); "
        "several values: one input condition each", origin="ours", lo=-180, hi=180,
    ),
    Tag(
        "minTILT", "float", 0.0, "object", "lowest tilt the Affordance layer encodes (degrees)",
        lo=-180, hi=180,
    ),
    Tag(
        "maxTILT", "float", 90.0, "object", "highest tilt the Affordance layer encodes (degrees)",
        lo=-180, hi=180,
    ),
    # The table of SE2 (ours).
    Tag(
        "table", "choice", "none", "table",
        "none, below the object (SE2a: on the table) or above it (SE2b: under the table)",
        origin="ours", choices=TABLE_MODES,
    ),
    Tag(
        "tableGap", "float", 0.0, "table",
        "distance from the object's nearest face to the table surface (0: touching)",
        origin="ours", lo=0, hi=MAX_LENGTH,
    ),
    Tag(
        "tableThickness", "float", 40.0, "table", "slab thickness", origin="ours",
        lo=0, lo_open=True, hi=MAX_LENGTH,
    ),
    # Hand Position preferred radii (ours; D12).
    Tag(
        "hand_locRAD_min", "float", 200.0, "hand position",
        "smallest preferred radius of the H layer (length units)", origin="ours",
        lo=0, lo_open=True, hi=MAX_LENGTH,
    ),
    Tag(
        "hand_locRAD_max", "float", 600.0, "hand position",
        "largest preferred radius of the H layer (a 1-unit radius dimension: the midpoint)",
        origin="ours", lo=0, lo_open=True, hi=MAX_LENGTH,
    ),
    # Wrist: automatic palm orientation (Appendix 2), ours as a switch.
    Tag(
        "autoPalm", "bool", None, "wrist",
        "automatic palm orientation drives the wrist (auto: on exactly when the R layer is N/A)",
        origin="ours", auto=True,
    ),
    # Affordance layer (ours).
    Tag(
        "affordance", "choice", "existence", "affordance",
        "what A encodes: existence (1 unit), tilt (population code of the tilt), "
        "tilt_off (tilt units all 1, SE3a), location (SE4 grid)",
        origin="ours", choices=AFFORDANCES,
    ),
    Tag(
        "obj_tilt_code_len", "int", 10, "affordance",
        "A units for the tilt (the paper: ten)", origin="ours", lo=1,
        hi=MAX_LAYER_UNITS,
    ),
    Tag(
        "obj_locPAR_code_len", "int", 10, "affordance",
        "A units (and grid nodes) along elevation for affordance = location", origin="ours",
        lo=1, hi=MAX_LAYER_UNITS,
    ),
    Tag(
        "obj_locMER_code_len", "int", 10, "affordance",
        "A units (and grid nodes) along azimuth for affordance = location", origin="ours", lo=1,
        hi=MAX_LAYER_UNITS,
    ),
    Tag(
        "gridPARmin", "float", -45.0, "affordance",
        "location grid: lowest elevation (degrees, from the shoulder)", origin="ours",
        lo=-90, hi=90,
    ),
    Tag(
        "gridPARmax", "float", 45.0, "affordance", "location grid: highest elevation",
        origin="ours", lo=-90, hi=90,
    ),
    Tag(
        "gridMERmin", "float", -45.0, "affordance",
        "location grid: leftmost azimuth (degrees)", origin="ours", lo=-180, hi=180,
    ),
    Tag(
        "gridMERmax", "float", 45.0, "affordance", "location grid: rightmost azimuth",
        origin="ours", lo=-180, hi=180,
    ),
    Tag(
        "gridRAD", "float", None, "affordance",
        "location grid: radius of the shoulder-centred sphere patch (auto: 1100, or the "
        "simulator's 1300 with se4Coding = nearest)", origin="ours", auto=True,
        lo=0, lo_open=True, hi=MAX_LENGTH,
    ),
    # Profiles and switches (D17; the registry is ilgm.config.profiles).
    Tag(
        "profile", "choice", DEFAULT_PROFILE, "profile",
        "paper (the equations as written, our decisions), original (the 2002 simulator) or "
        "hybrid (paper's mechanics, the simulator's cost and learner; a diagnostic, "
        "docs/results/hybrid) or mujoco (paper's mechanics, success when the grasp holds in "
        "MuJoCo): the default of every switch below", origin="ours",
        choices=PROFILES,
    ),
    *(
        Tag(
            s.name, "int" if s.kind == "int" else "choice", None, "profile",
            f"({s.item}) {s.doc}; auto: the profile's ({s.paper} / {s.original})",
            origin="ours", auto=True, lo=1 if s.kind == "int" else None, choices=s.choices,
            aliases=(("paper", str(s.paper)), ("original", str(s.original))),
            note=" (or paper, original: the profile's value)",
        )
        for s in SWITCHES
    ),
    Tag(
        "pullingContacts", "choice", None, "stability",
        "contacts whose push leaves the object (d . N <= 0, the back of a finger or hand): "
        "apart, bearing no force (D1), or counted in the cost as the simulator's "
        "ContactList.newton did (auto: counted with costModel = simulator, else apart)",
        origin="ours", auto=True, choices=PULLING_CONTACTS,
    ),
    # The physics of successModel = physics (ilgm.physics.params.LiftParams: the rest there)
    Tag(
        "physicsFriction", "float", 1.0, "physics",
        "successModel physics: the sliding friction of skin on the object (1: dry skin on "
        "wood; the sensitivity table varies it)", origin="ours", lo=0, lo_open=True, hi=10,
    ),
    Tag(
        "objectDensity", "float", 500.0, "physics",
        "successModel physics: the object's density in kg/m^3 (500: light wood, a toy "
        "block's material)", origin="ours", lo=0, lo_open=True, hi=1e5,
    ),
)
# fmt: on

TAGS: dict[str, Tag] = {t.name: t for t in TAGS_LIST}

ROT_TAGS = ("hand_rotBANK_code_len", "hand_rotPITCH_code_len", "hand_rotHEADING_code_len")
LOC_TAGS = ("hand_locMER_code_len", "hand_locPAR_code_len", "hand_locRAD_code_len")
OBJECT_LOC_TAGS = ("objectLocPAR", "objectLocMER", "objectLocRAD")

# A compound tag: "objectLoc PAR -20 MER 0 RAD 1100" (or three numbers in PAR MER RAD
# order) sets the three objectLoc* tags, the paper's PAR/MER/RAD convention for positions.
COMPOUND_TAGS = {"objectLoc": OBJECT_LOC_TAGS}

# Tags whose automatic value follows others: when an override changes one of the latter, an
# automatic-looking value of the former follows it (see ``auto_value``). Resolved in this
# order: the switches (by the profile) before gridRAD (by se4Coding) and pullingContacts (by
# costModel).
SWITCH_TAGS = tuple(s.name for s in SWITCHES)
AUTO_DEPENDS = {
    "objectSize": ("objectType",),
    "autoPalm": ROT_TAGS,
    **{name: ("profile",) for name in SWITCH_TAGS},
    "gridRAD": ("se4Coding", "profile"),
    "pullingContacts": ("costModel", "profile"),
}
# SE4's grid radius: ours, and the original simulator's (KolParameters.res: minRAD 700, maxRAD
# 1300 and one RAD unit, whose preferred value Motor.convertInput_Loc maps to maxRAD).
GRID_RAD = {"fractional": 1100.0, "nearest": 1300.0}

_ALL_NAMES = tuple(TAGS) + tuple(COMPOUND_TAGS)


def resolve_tag(written: str) -> str:
    """The canonical name of a tag as written. Exact match first; then a case-insensitive
    match, accepted when exactly one tag matches (no two of ours differ only in case, so
    'maxbabble' is read as MAXBABBLE); else a Problem suggesting the nearest tags."""
    if written in TAGS or written in COMPOUND_TAGS:
        return written
    low = written.lower()
    same = [n for n in _ALL_NAMES if n.lower() == low]
    if len(same) == 1:
        return same[0]
    lowered = {n.lower(): n for n in _ALL_NAMES}
    near = difflib.get_close_matches(low, list(lowered), n=1, cutoff=0.6)
    hint = f"; did you mean '{lowered[near[0]]}'?" if near else ""
    raise Problem(written, f"unknown tag '{written}'{hint}")


def parse_compound(name: str, tokens: list[str]) -> list[tuple[str, float]]:
    """objectLoc: 'PAR x MER y RAD z' (labels in any order) or 'x y z' (PAR MER RAD)."""
    parts = COMPOUND_TAGS[name]
    usage = f"{name} takes PAR MER RAD: three numbers, or 'PAR x MER y RAD z'"
    if not tokens:
        raise Problem(name, f"{name} has no value; {usage}")
    suffixes = [p[len(name) :] for p in parts]  # "PAR", "MER", "RAD"
    if len(tokens) == 3:
        pairs = list(zip(suffixes, tokens, strict=True))
    elif len(tokens) == 6:
        pairs = [(tokens[i].upper(), tokens[i + 1]) for i in range(0, 6, 2)]
        if sorted(p[0] for p in pairs) != sorted(suffixes):
            raise Problem(name, f"{name}: {' '.join(tokens)} is not understood; {usage}")
    else:
        raise Problem(name, f"{name}: {' '.join(tokens)} is not understood; {usage}")
    return [(name + s, TAGS[name + s].check(TAGS[name + s].parse_tokens([w]))) for s, w in pairs]


def coerce_compound(name: str, value: Any) -> list[tuple[str, float]]:
    """objectLoc from a Python value: a string, a (PAR, MER, RAD) sequence or a mapping."""
    if isinstance(value, str):
        return parse_compound(name, value.split())
    if isinstance(value, dict):
        tokens = [str(w) for k, v in value.items() for w in (k, v)]
        return parse_compound(name, tokens)
    if isinstance(value, list | tuple):
        return parse_compound(name, [str(v) for v in value])
    raise Problem(name, f"{name} must be PAR MER RAD, got {value!r}")


def auto_value(tag: str, values: dict[str, Any]) -> Any:
    """The automatic value of an ``auto`` tag given the other values."""
    if tag == "objectSize":
        return DEFAULT_OBJECT_SIZE[values["objectType"]]
    if tag == "autoPalm":
        return all(values[t] is None for t in ROT_TAGS)
    if tag in SWITCH_TAGS:
        return profile_value(values["profile"], tag)
    if tag == "pullingContacts":
        cost = values["costModel"]
        if cost is None:
            cost = profile_value(values["profile"], "costModel")
        return pulling_contacts_for(cost)
    if tag == "gridRAD":
        coding = values["se4Coding"]
        if coding is None:
            coding = profile_value(values["profile"], "se4Coding")
        return GRID_RAD[coding]
    raise KeyError(tag)


def resolve_auto(values: dict[str, Any]) -> None:
    """Fill the ``auto`` tags left None, in place."""
    for tag in AUTO_DEPENDS:
        if values[tag] is None:
            values[tag] = auto_value(tag, values)


def cross_check(v: dict[str, Any]) -> None:
    """Rules between tags, on resolved values. Raises a Problem naming the tags involved."""
    rot = [v[t] for t in ROT_TAGS]
    if any(r is None for r in rot) and not all(r is None for r in rot):
        raise Problem(
            ROT_TAGS,
            "the Wrist Rotation layer is absent (all three hand_rot*_code_len N/A) or present "
            "(all three numbers), got "
            + ", ".join(
                f"{t} = {TAGS[t].format_res(r)}" for t, r in zip(ROT_TAGS, rot, strict=True)
            )
            + "; use 1 to collapse one dimension",
        )
    if v["autoPalm"] and rot[0] is not None:
        raise Problem(
            ("autoPalm", *ROT_TAGS),
            "autoPalm = on needs the Wrist Rotation layer N/A (both would drive the wrist)",
        )
    _layer_units(v, "Wrist Rotation", ROT_TAGS)
    _layer_units(v, "Hand Position", LOC_TAGS)
    _layer_units(v, "Affordance (location grid)", ("obj_locPAR_code_len", "obj_locMER_code_len"))
    if len(v["objectTILT"]) > MAX_CONDITIONS:
        raise Problem(
            "objectTILT",
            f"objectTILT has {len(v['objectTILT'])} values; at most {MAX_CONDITIONS} "
            "(one input condition each)",
        )
    _ordered(v, "minTILT", "maxTILT")
    _ordered(v, "hand_locRAD_min", "hand_locRAD_max")
    _ordered(v, "gridPARmin", "gridPARmax")
    _ordered(v, "gridMERmin", "gridMERmax")
    lo, hi = v["minTILT"], v["maxTILT"]
    for t in v["objectTILT"]:
        if not lo <= t <= hi:
            raise Problem(
                ("objectTILT", "minTILT", "maxTILT"),
                f"objectTILT = {_fmt(t)} is outside [minTILT, maxTILT] = [{_fmt(lo)}, {_fmt(hi)}]",
            )


def _layer_units(v: dict[str, Any], layer: str, tags: tuple[str, ...]) -> None:
    sizes = [v[t] for t in tags]
    if any(n is None for n in sizes):
        return
    units = math.prod(sizes)
    if units > MAX_LAYER_UNITS:
        raise Problem(
            tags,
            f"the {layer} layer would have {' x '.join(map(str, sizes))} = {units} units; at "
            f"most {MAX_LAYER_UNITS} (its code table grows as the square of its units)",
        )


def _ordered(v: dict[str, Any], lo: str, hi: str) -> None:
    if v[lo] > v[hi]:
        raise Problem((lo, hi), f"{lo} = {_fmt(v[lo])} is greater than {hi} = {_fmt(v[hi])}")


def tag_names(origin: str | None = None) -> Iterable[str]:
    """The canonical tag names, in file order; ``origin="ours"`` for the invented ones."""
    for t in TAGS_LIST:
        if origin is None or t.origin == origin:
            yield t.name
