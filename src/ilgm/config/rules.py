"""How the tags act on each other: a compound tag (objectLoc) sets three, an automatic value
follows the tags it depends on (the switches their profile, gridRAD se4Coding,
pullingContacts costModel), and rules tie the resolved values together (``cross_check``)."""

from __future__ import annotations

import math
from typing import Any

from ilgm.config.errors import Problem
from ilgm.config.profiles import NUMBER_DEFAULTS, SWITCHES, profile_number, profile_value
from ilgm.config.schema import (
    COMPOUND_TAGS,
    DEFAULT_OBJECT_SIZE,
    LOC_TAGS,
    ROT_TAGS,
    TAGS,
    pulling_contacts_for,
)
from ilgm.config.tag import MAX_CONDITIONS, MAX_LAYER_UNITS, _fmt

# Tags whose automatic value follows others: when an override changes one of the latter, an
# automatic-looking value of the former follows it (see ``auto_value``). Resolved in this
# order: the switches (by the profile) before gridRAD (by se4Coding) and pullingContacts (by
# costModel).
SWITCH_TAGS = tuple(s.name for s in SWITCHES)
AUTO_DEPENDS = {
    "objectSize": ("objectType",),
    "autoPalm": ROT_TAGS,
    **{name: ("profile",) for name in SWITCH_TAGS},
    **{name: ("profile",) for name in NUMBER_DEFAULTS},
    "gridRAD": ("se4Coding", "profile"),
    "pullingContacts": ("costModel", "profile"),
}
# SE4's grid radius: ours, and the original simulator's (KolParameters.res: minRAD 700, maxRAD
# 1300 and one RAD unit, whose preferred value Motor.convertInput_Loc maps to maxRAD).
GRID_RAD = {"fractional": 1100.0, "nearest": 1300.0}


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
    if tag in NUMBER_DEFAULTS:
        return profile_number(values["profile"], tag)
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
