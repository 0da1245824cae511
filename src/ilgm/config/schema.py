"""Every tag a simulation config knows: its kind, default, range and provenance.

The table ``TAGS`` is the single source of truth: the dataclass fields, the parsers, the
writers and ``docs/resource-files.md`` all follow it (a test checks the dataclass and the doc
against it). Tag names are the paper's (Appendix 3) where it gives one; the others are ours, in
its style, and marked ``origin="ours"``.

What one tag is (its kind, range, reading and writing) lives in ``ilgm.config.tag``; how tags
act on each other (compound tags, automatic values, the rules between them) in
``ilgm.config.rules``.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable

from ilgm import bounds
from ilgm.config.errors import Problem
from ilgm.config.profiles import DEFAULT_PROFILE, PROFILES, SWITCHES
from ilgm.config.tag import (  # noqa: F401  (the bounds and Tag: this module's old names)
    MAX_CONDITIONS,
    MAX_LAYER_UNITS,
    MAX_LENGTH,
    MAX_RATE,
    MAX_TRIALS,
    NA,
    Tag,
)

REACH_TARGETS = tuple(f"{f}{j}" for f in ("INDEX", "MIDDLE", "THUMB") for j in range(3))
OBJECT_TYPES = ("sphere", "cube", "cylinder")
# A cylinder's cross-section and its side count (ilgm.world.objects.Cylinder; 0 round).
CYLINDER_SECTIONS = ("round", "hexagonal")
CYLINDER_SIDES = {"round": 0, "hexagonal": 6}
TABLE_MODES = ("none", "below", "above")
PULLING_CONTACTS = ("apart", "counted")
# physicsFrictionModel's values (ilgm.physics_engine.params.FRICTION_MODELS says what each sets)
FRICTION_MODEL_NAMES = ("elliptic10", "mujoco", "elliptic1", "noslip", "soft")


def pulling_contacts_for(cost_model: str) -> str:
    """pullingContacts' automatic value: counted with the simulator's cost (its
    ContactList.newton took every contact), apart with eq. 4 (D1)."""
    return "counted" if cost_model == "simulator" else "apart"


AFFORDANCES = ("existence", "tilt", "tilt_off", "location")

# The original simulator's object sizes (DESIGN, "Facts from the original simulator"):
# dodecahedron circumradius, cube side, dowel radius.
DEFAULT_OBJECT_SIZE = {"sphere": 132.0, "cube": 66.0, "cylinder": 100.0}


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
        "affordanceSigma2", "float", 0.5, "learning",
        "sigma^2 of the Affordance layer's tilt and location codes, exp(-d / (2 sigma^2)) "
        "over unsquared index distances d (D5; 0.5: the nearest unit at exp(-1), as the "
        "simulator's input code; wider spreads what is learned at one location or tilt to "
        "its neighbours; issue 31)", origin="ours", lo=0, lo_open=True, hi=1e6,
    ),
    Tag(
        "softmaxTemperature", "float", None, "learning",
        "with layerActivation softmax: the temperature in units of the layer's learning rate "
        "(eta_AV, eta_AH, eta), so 1 raises a unit's odds e-fold per unit of reward it gains "
        "(auto: the profile's, 1 but where docs/resource-files.md says)",
        origin="ours", auto=True, lo=0, lo_open=True, hi=MAX_RATE,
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
    # The physics of successModel = physics (ilgm.physics_engine.params.LiftParams: the rest there)
    Tag(
        "physicsFriction", "float", 1.0, "physics",
        "successModel physics: the sliding friction of skin on the object (1: dry skin on "
        "wood; the sensitivity table varies it)", origin="ours", lo=0, lo_open=True, hi=10,
    ),
    Tag(
        "physicsFrictionModel", "choice", "elliptic10", "physics",
        "successModel physics: the friction model: elliptic10 (elliptic cones, impratio 10: "
        "the profile's), mujoco (MuJoCo's defaults: pyramidal cones, impratio 1), elliptic1 "
        "(impratio 1), noslip (10 noslip iterations), soft (contacts' solref 0.05 s)",
        origin="ours", choices=FRICTION_MODEL_NAMES,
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


def tag_names(origin: str | None = None) -> Iterable[str]:
    """The canonical tag names, in file order; ``origin="ours"`` for the invented ones."""
    for t in TAGS_LIST:
        if origin is None or t.origin == origin:
            yield t.name
