"""The action of the Gymnasium environments: a grasp plan scaled to [-1, 1].

Seven numbers, in this order (the plan of Steps 2-8: ``Plan.v``, ``Plan.h``, ``Plan.r``):
enclosure rate, approach azimuth, elevation, radius, wrist bank, pitch, heading. Each is
scaled over the range that the experiment's ILGM layer spans: the span of its units'
preferred values (``Mesh``), which is where the layer's population vector (eq. 15, D16) can
fall. Azimuth on a circular layer spans the whole circle, [-180, 180]. A dimension whose layer
has one unit (SE2's heading, SE1b's radius, the `original` profile's Virtual Finger layer) is
a single value: the action's number there is ignored, as the learner cannot vary it either,
so that every learner gets the same plan space.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ilgm.learn import Learner, Plan
from ilgm.learn.mesh import Dimension, Mesh
from ilgm.motor import MotorPlan

__all__ = ["ACTION_NAMES", "PlanScale"]

ACTION_NAMES: tuple[str, ...] = (
    "enclosure",
    "azimuth",
    "elevation",
    "radius",
    "bank",
    "pitch",
    "heading",
)
# An action's tolerance beyond [-1, 1] (float32 rounding of a bound), clipped silently.
_TOLERANCE = 1e-5


def _span(d: Dimension) -> tuple[float, float]:
    """The range of values a layer dimension's population vector can take."""
    if d.n == 1:
        return (float(d.single_value), float(d.single_value))
    if d.circular:
        return (float(d.lo), float(d.hi))
    values = d.preferred_values()
    return (float(values.min()), float(values.max()))


@dataclass(frozen=True)
class PlanScale:
    """Per action dimension its (lo, hi) in plan units (degrees, the simulator's lengths, the
    enclosure rate in [0, 1]); ``has_wrist`` False (SE1a): the wrist's three numbers are
    ignored and the plan has no r (the automatic palm orientation drives the wrist)."""

    lo: np.ndarray
    hi: np.ndarray
    has_wrist: bool

    @classmethod
    def from_meshes(cls, v: Mesh, h: Mesh, r: Mesh | None) -> PlanScale:
        dims = [*v.dimensions, *h.dimensions]
        if r is not None:
            dims += list(r.dimensions)
        spans = [_span(d) for d in dims]
        if r is None:
            spans += [(0.0, 0.0)] * 3
        lo, hi = (np.array(x, dtype=np.float64) for x in zip(*spans, strict=True))
        for a in (lo, hi):
            a.flags.writeable = False
        return cls(lo, hi, r is not None)

    @classmethod
    def from_learner(cls, learner: Learner) -> PlanScale:
        """The ranges of ``learner``'s layers (``ilgm.experiments.conditions.make_learner``)."""
        return cls.from_meshes(
            learner.virtual_finger, learner.hand_position, learner.wrist_rotation
        )

    @property
    def free(self) -> np.ndarray:
        """Which action dimensions change the plan (a layer of more than one unit)."""
        return self.hi > self.lo

    def to_plan(self, action: Sequence[float] | np.ndarray) -> MotorPlan:
        """The motor plan of an action in [-1, 1]^7 (ValueError naming the bad value)."""
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (len(ACTION_NAMES),):
            raise ValueError(
                f"action must have shape ({len(ACTION_NAMES)},) "
                f"({', '.join(ACTION_NAMES)}), got shape {a.shape}"
            )
        if not np.all(np.isfinite(a)) or np.any(np.abs(a) > 1.0 + _TOLERANCE):
            i = int(np.flatnonzero(~(np.abs(a) <= 1.0 + _TOLERANCE))[0])
            raise ValueError(
                f"action[{i}] ({ACTION_NAMES[i]}) = {float(a[i])!r} is outside [-1, 1]"
            )
        a = np.clip(a, -1.0, 1.0)
        x = self.lo + 0.5 * (a + 1.0) * (self.hi - self.lo)
        v, h, r = float(x[0]), (float(x[1]), float(x[2]), float(x[3])), None
        if self.has_wrist:
            r = (float(x[4]), float(x[5]), float(x[6]))
        return MotorPlan(v, h, r)

    def to_action(self, plan: Plan | MotorPlan) -> np.ndarray:
        """The action (float64) whose motor plan is ``plan``: a learner's plan as an action;
        a fixed dimension maps to 0, an azimuth is first wrapped into the layer's range."""
        values = [plan.v, *plan.h, *(plan.r if plan.r is not None else (0.0, 0.0, 0.0))]
        x = np.array(values, dtype=np.float64)
        width = self.hi - self.lo
        if width[1] >= 360.0 - 1e-9:  # a circular azimuth: wrap into [lo, lo + 360)
            x[1] = self.lo[1] + (x[1] - self.lo[1]) % 360.0
        out = np.zeros_like(x)
        free = self.free
        out[free] = 2.0 * (x[free] - self.lo[free]) / width[free] - 1.0
        return np.clip(out, -1.0, 1.0)
