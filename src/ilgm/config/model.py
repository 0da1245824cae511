"""``SimulationConfig``: every parameter of a simulation session, typed and validated.

Field names are the tag names (the paper's where it gives them, Appendix 3), so a field, a
resource-file line and a TOML key are spelt alike. N/A is None. Construction validates
(ranges and the rules between tags) and resolves the automatic tags, so any instance, however
made (a file, ``dataclasses.replace``, the constructor), is a valid, fully resolved config.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from os import PathLike
from pathlib import Path
from typing import Any

from ilgm.config.errors import ConfigError, Problem
from ilgm.config.formats import (
    Entry,
    dumps_res,
    dumps_toml,
    entry,
    full_values,
    merge,
    parse_overrides,
    parse_res,
    parse_toml,
)
from ilgm.config.profiles import profile_switches
from ilgm.config.rules import SWITCH_TAGS, cross_check, resolve_auto
from ilgm.config.schema import ROT_TAGS, TAGS_LIST

_SELF = "SimulationConfig"


@dataclass(frozen=True)
class SimulationConfig:
    """All tags of a run; see docs/resource-files.md for each one's meaning and origin."""

    # Layer sizes (Appendix 3 eqs. 26-27; None = N/A = no Wrist Rotation layer).
    hand_rotBANK_code_len: int | None = 9
    hand_rotPITCH_code_len: int | None = 9
    hand_rotHEADING_code_len: int | None = 1
    hand_locMER_code_len: int = 7
    hand_locPAR_code_len: int = 7
    hand_locRAD_code_len: int = 1
    vf_code_len: int = 10
    # Learning session (eq. 28; None = N/A = no such loop level).
    MAXREACH: int | None = 5
    MAXROTATE: int | None = 7
    MAXBABBLE: int = 10000
    weightSave: int = 4500
    Reach2Target: str = "INDEX1"
    # Grasp stability (eq. 29).
    costThreshold: float = 0.8
    palmThreshold: float = 150.0
    costAlpha: float = 0.5
    costBeta: float = 0.1
    negReinforcement: float = -0.05
    # Exploration and learning (eq. 25 and ours).
    Randomness: float = 0.95
    eta: float = 0.5
    sigma2: float = 0.25
    affordanceSigma2: float = 0.5
    softmaxTemperature: float | None = None  # None = the profile's (1 but in PROFILE_NUMBERS)
    seed: int = 0
    # The object (ours, but minTILT/maxTILT: eq. 24). objectSize None = by objectType.
    objectType: str = "sphere"
    objectSize: float | None = None
    objectLength: float = 700.0
    cylinderSection: str = "round"
    objectLocPAR: float = -20.0
    objectLocMER: float = 0.0
    objectLocRAD: float = 1100.0
    objectTILT: tuple[float, ...] = (0.0,)
    minTILT: float = 0.0
    maxTILT: float = 90.0
    # The table (SE2; ours).
    table: str = "none"
    tableGap: float = 0.0
    tableThickness: float = 40.0
    # Hand Position preferred radii (ours).
    hand_locRAD_min: float = 200.0
    hand_locRAD_max: float = 600.0
    # Wrist: None = on exactly when the Wrist Rotation layer is N/A.
    autoPalm: bool | None = None
    # Affordance layer (ours).
    affordance: str = "existence"
    obj_tilt_code_len: int = 10
    obj_locPAR_code_len: int = 10
    obj_locMER_code_len: int = 10
    gridPARmin: float = -45.0
    gridPARmax: float = 45.0
    gridMERmin: float = -45.0
    gridMERmax: float = 45.0
    gridRAD: float | None = None  # None = by se4Coding: 1100, or 1300 (nearest)
    # Profile and switches (D17; ilgm.config.profiles). None = the profile's value.
    profile: str = "paper"
    contactModel: str | None = None
    palmModel: str | None = None
    costModel: str | None = None
    forceSearch: str | None = None
    enclosureModel: str | None = None
    viaMiss: str | None = None
    hpLearning: str | None = None
    contactRepeats: int | None = None
    testChoice: str | None = None
    hpRanges: str | None = None
    se4Coding: str | None = None
    rewardForm: str | None = None
    transportContact: str | None = None
    collisionModel: str | None = None
    wristTiming: str | None = None
    handModel: str | None = None
    palmDistance: str | None = None
    reachModel: str | None = None
    contactFace: str | None = None
    successModel: str | None = None
    hpUpdate: str | None = None
    layerActivation: str | None = None
    rewardAggregate: str | None = None
    physicsTest: str | None = None
    exploration: str | None = None
    # None = by costModel: counted with the simulator's cost, else apart (D1)
    pullingContacts: str | None = None
    physicsFriction: float = 1.0
    physicsFrictionModel: str = "elliptic10"
    objectDensity: float = 500.0

    def __post_init__(self) -> None:
        values: dict[str, Any] = {}
        try:
            for tag in TAGS_LIST:
                values[tag.name] = tag.check(tag.coerce(getattr(self, tag.name)))
            resolve_auto(values)
            cross_check(values)
        except Problem as p:
            raise ConfigError(p.reason, source=_SELF, tag=p.tags[0]) from None
        for name, value in values.items():
            object.__setattr__(self, name, value)  # frozen: set the coerced, resolved value

    # -- reading -------------------------------------------------------------------------

    @classmethod
    def from_res(cls, path: str | PathLike[str]) -> SimulationConfig:
        """Read a resource file (the paper's ``TAG value`` format)."""
        return build(parse_res(_read(path), str(path)), str(path))

    @classmethod
    def from_toml(cls, path: str | PathLike[str]) -> SimulationConfig:
        """Read a TOML config (the tags as keys; N/A as the string "N/A")."""
        return build(parse_toml(_read(path), str(path)), str(path))

    @classmethod
    def from_res_text(cls, text: str, source: str = "<text>") -> SimulationConfig:
        return build(parse_res(text, source), source)

    @classmethod
    def from_toml_text(cls, text: str, source: str = "<text>") -> SimulationConfig:
        return build(parse_toml(text, source), source)

    @classmethod
    def from_dict(cls, values: Mapping[str, Any], source: str = "<dict>") -> SimulationConfig:
        """From a tag -> value mapping, with the same tag matching and messages as a file."""
        return build(parse_overrides(values, source), source)

    def with_overrides(
        self, overrides: Mapping[str, Any], source: str = "override"
    ) -> SimulationConfig:
        """A copy with some tags changed, checked like a file; errors name ``source``."""
        base = {name: entry(value, _SELF, None) for name, value in self.to_dict().items()}
        return build(merge(base, parse_overrides(overrides, source)), source)

    # -- writing -------------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        """Tag -> value (N/A as None), in file order."""
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def dumps_toml(self, header: str = "ILGM simulation config (resolved)") -> str:
        return dumps_toml(self.to_dict(), header)

    def dumps_res(self, header: str = "ILGM simulation config (resolved)") -> str:
        return dumps_res(self.to_dict(), header)

    def to_toml(self, path: str | PathLike[str]) -> Path:
        """Write as TOML; a directory (a run folder) gets ``config.toml``. Returns the file."""
        return _write(path, "config.toml", self.dumps_toml())

    def to_res(self, path: str | PathLike[str]) -> Path:
        """Write in the resource format; a directory gets ``config.res``. Returns the file."""
        return _write(path, "config.res", self.dumps_res())

    # -- derived views -------------------------------------------------------------------

    @property
    def switches(self) -> dict[str, str | int]:
        """Every switch's resolved value (D17), in registry order."""
        return {name: getattr(self, name) for name in SWITCH_TAGS}

    def switches_off_profile(self) -> dict[str, str | int]:
        """The switches set to another value than their profile's (for people: what this
        config changes in its profile)."""
        own = profile_switches(self.profile)
        return {k: v for k, v in self.switches.items() if v != own[k]}

    @property
    def has_rot_layer(self) -> bool:
        return self.hand_rotBANK_code_len is not None

    @property
    def rot_shape(self) -> tuple[int, int, int] | None:
        """Wrist Rotation layer (BANK, PITCH, HEADING) units, or None when N/A."""
        if not self.has_rot_layer:
            return None
        return tuple(getattr(self, t) for t in ROT_TAGS)  # type: ignore[return-value]

    @property
    def loc_shape(self) -> tuple[int, int, int]:
        """Hand Position layer (MER azimuth, PAR elevation, RAD radius) units."""
        return (self.hand_locMER_code_len, self.hand_locPAR_code_len, self.hand_locRAD_code_len)

    @property
    def hand_locRAD_range(self) -> tuple[float, float]:
        return (self.hand_locRAD_min, self.hand_locRAD_max)

    @property
    def reach_finger(self) -> str:
        """INDEX, MIDDLE or THUMB, from Reach2Target."""
        return self.Reach2Target[:-1]

    @property
    def reach_joint(self) -> int:
        """0 the knuckle .. 2 the tip, from Reach2Target."""
        return int(self.Reach2Target[-1])

    @property
    def max_reach(self) -> int:
        """MAXREACH with N/A read as 1 (one reach per input condition)."""
        return 1 if self.MAXREACH is None else self.MAXREACH

    @property
    def max_rotate(self) -> int:
        """MAXROTATE with N/A read as 1 (one grasp attempt per reach)."""
        return 1 if self.MAXROTATE is None else self.MAXROTATE

    @property
    def object_location(self) -> tuple[float, float, float]:
        """(PAR elevation, MER azimuth, RAD radius) of the object centre from the shoulder."""
        return (self.objectLocPAR, self.objectLocMER, self.objectLocRAD)

    def object_offset_from_shoulder(self) -> tuple[float, float, float]:
        """The object centre minus the shoulder, (x, y, z) in the simulator frame."""
        return spherical_to_offset(*self.object_location)

    @property
    def affordance_size(self) -> int:
        """Units of the Affordance layer for this ``affordance`` encoding."""
        if self.affordance == "existence":
            return 1
        if self.affordance in ("tilt", "tilt_off"):
            return self.obj_tilt_code_len
        return self.obj_locPAR_code_len * self.obj_locMER_code_len

    def grid_nodes(self) -> tuple[tuple[float, float], ...]:
        """The SE4 location grid, (PAR, MER) pairs in degrees, PAR-major: the training
        locations and the Affordance layer's preferred values (radius ``gridRAD``)."""
        pars = _linspace(self.gridPARmin, self.gridPARmax, self.obj_locPAR_code_len)
        mers = _linspace(self.gridMERmin, self.gridMERmax, self.obj_locMER_code_len)
        return tuple((p, m) for p in pars for m in mers)


def spherical_to_offset(par: float, mer: float, rad: float) -> tuple[float, float, float]:
    """A position given as (PAR elevation, MER azimuth, RAD radius) from a centre, degrees, as
    an (x, y, z) offset in the simulator frame (y up, x right, z away from the body): MER 0
    PAR 0 is straight ahead, MER > 0 to the right, PAR > 0 up. This is the original
    simulator's object placement; eq. 17 (the Hand Position offset) has z the other way
    because there azimuth 0 is the near side of the object."""
    b, a = math.radians(par), math.radians(mer)
    return (rad * math.cos(b) * math.sin(a), rad * math.sin(b), rad * math.cos(b) * math.cos(a))


def build(entries: Mapping[str, Entry], source: str) -> SimulationConfig:
    """A config from entries, the rules between tags checked first so that an error names
    the place where the last of the tags involved was set."""
    values = full_values(entries)
    try:
        for tag in TAGS_LIST:
            values[tag.name] = tag.check(tag.coerce(values[tag.name]))
        resolve_auto(values)
        cross_check(values)
    except Problem as p:
        placed = [entries[t] for t in p.tags if t in entries]
        if not placed:
            raise ConfigError(p.reason, source=source, tag=p.tags[0]) from None
        last = max(placed, key=lambda e: e.seq)
        tag = next(t for t in p.tags if t in entries and entries[t] is last)
        raise ConfigError(p.reason, source=last.source, line=last.line, tag=tag) from None
    return SimulationConfig(**values)


def _linspace(lo: float, hi: float, n: int) -> tuple[float, ...]:
    if n == 1:
        return ((lo + hi) / 2,)
    return tuple(lo + (hi - lo) * i / (n - 1) for i in range(n))


def _read(path: str | PathLike[str]) -> str:
    try:
        return Path(path).read_text(encoding="utf-8")
    except OSError as e:
        raise ConfigError(f"cannot read: {e.strerror or e}", source=str(path)) from None


def _write(path: str | PathLike[str], default_name: str, text: str) -> Path:
    p = Path(path)
    if p.is_dir():
        p = p / default_name
    p.write_text(text, encoding="utf-8")
    return p
