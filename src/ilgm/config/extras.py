"""The optional extras a config needs, checked before the work starts (issue 30): a profile or
a ``--set`` that asks for MuJoCo (``successModel = physics``, the `mujoco` profile) without
the physics extra installed is one line naming the extra, not a run of 0% success or a
traceback mid-run. Light: no numpy, and MuJoCo is looked for, never imported."""

from __future__ import annotations

import importlib.util
from collections.abc import Iterable, Mapping
from typing import Any

from ilgm.config.errors import MissingExtra

PHYSICS_INSTALL = "pip install 'ilgm[physics]' (from a clone: pip install '.[physics]')"


def mujoco_installed() -> bool:
    """Whether ``import mujoco`` would find the package (without importing it)."""
    try:
        return importlib.util.find_spec("mujoco") is not None
    except (ImportError, ValueError):  # a broken or half-imported package
        return False


def require_physics(what: str) -> None:
    """Raise MissingExtra, naming ``what`` asked for it, when MuJoCo is not installed."""
    if not mujoco_installed():
        raise MissingExtra(what, "MuJoCo", PHYSICS_INSTALL)


def config_needs_physics(config: Any) -> bool:
    """A resolved config (SimulationConfig) whose success is judged in MuJoCo."""
    return getattr(config, "successModel", None) == "physics"


def _values(value: Any) -> list[str]:
    # a --set value, or a sweep's list of them ("physics,criterion")
    items = value if isinstance(value, (list, tuple)) else str(value).split(",")
    return [str(v).strip().lower() for v in items]


def physics_asked(
    profile: str | None = None,
    sets: Iterable[str] | Mapping[str, Any] = (),
) -> str | None:
    """What, among a ``--profile`` and ``--set TAG=VALUE`` options (or an overrides mapping),
    asks for MuJoCo: ``"--profile mujoco"``, ``"--set successModel=physics"``; None if
    nothing does. A successModel set to ``criterion`` alone takes the physics off the
    `mujoco` profile."""
    pairs: list[tuple[str, Any]] = []
    if isinstance(sets, Mapping):
        pairs = [(str(k), v) for k, v in sets.items()]
    else:
        for s in sets:
            k, sep, v = str(s).partition("=")
            if sep:
                pairs.append((k, v))
    model: list[str] | None = None
    profiles = [] if profile is None else [str(profile).strip().lower()]
    for k, v in pairs:
        key = k.strip().lower()
        if key == "successmodel":
            model = _values(v)
        elif key == "profile":
            profiles += _values(v)
    if model is not None:
        return "--set successModel=physics" if "physics" in model else None
    if "mujoco" in profiles:
        given = profile is not None and str(profile).strip().lower() == "mujoco"
        return "--profile mujoco" if given else "--set profile=mujoco"
    return None
