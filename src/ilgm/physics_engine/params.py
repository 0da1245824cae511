"""Every constant of the physics check in one record (docs/decisions.md, "The lift test": a
reason for each).

SI units throughout (ilgm.physics_engine.units converts the body's lengths once). The body's
geometry is not here: it comes from ilgm.body and ilgm.world, never a second copy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields


@dataclass(frozen=True)
class LiftParams:
    """The physical model and the lift test's protocol."""

    # --- the engine
    # 2 ms: every lift-test verdict of 1,002 simulated SE1b and SE4 trials as at 1 ms, 2.3x
    # faster (docs/benchmarks.md, "The physics verdict's speed"); 2.5 ms already loses some
    timestep_s: float = 0.002
    gravity_m_s2: float = 9.81  # along -y: y is up in the paper's frame
    impratio: float = 10.0  # friction as stiff as the normal: soft friction lets a grip creep
    # The friction model (docs/decisions.md "The friction model"; FRICTION_MODELS below):
    cone: str = "elliptic"  # MuJoCo's default is "pyramidal"
    noslip_iterations: int = 0  # MuJoCo's noslip post-solver (0: off, MuJoCo's default)
    solref_timeconst_s: float = 0.02  # contacts' solref time constant (MuJoCo's default)
    # --- materials
    object_density_kg_m3: float = 500.0  # light wood (pine), a toy block's material
    body_density_kg_m3: float = 1000.0  # soft tissue is about water's density
    friction: float = 1.0  # sliding: skin on wood, dry
    torsional_friction_m: float = 0.005  # a finger pad's contact patch resists twisting
    # --- the servos that hold the posture (joint space: torque = kp (target - q) - kv qdot)
    arm_kp_nm_rad: float = 50.0  # shoulder, elbow, wrist: stiff, the arm is not under test
    arm_kv_nms_rad: float = 1.0
    arm_armature_kg_m2: float = 0.01
    digit_kp_nm_rad: float = 1.0  # fingers and thumb: the grip's strength
    digit_kv_nms_rad: float = 0.02
    digit_armature_kg_m2: float = 1e-4
    # --- the protocol
    squeeze_deg: float = 5.0  # digit targets this far past the final posture into flexion
    settle_s: float = 0.3  # the squeeze settles with gravity off
    hold_s: float = 1.0  # then gravity on for this long
    max_slip_m: float = 0.005  # held: the object moved less than this in the hand's frame
    # --- stop_early (successModel physics): the settling ends at rest, not after settle_s
    min_settle_s: float = 0.05  # the squeeze needs this long to reach the object at all
    rest_speed: float = 0.01  # at rest: every joint slower than this (rad/s, m/s) ...
    # --- the six-direction test (issue 29): the load along each axis direction this long
    direction_hold_s: float = 1.0
    # --- successModel physics: the posture as the test starts
    max_overlap_m: float = 0.001  # a hand segment at most this deep in the object (issue 23)
    backoff_deg: float = 0.5  # the digits open in steps of this until they are
    # --- the stricter variant: after the hold, the shoulder moves up and shakes
    lift_kp_n_m: float = 1000.0  # the slide that carries the shoulder
    lift_kv_ns_m: float = 40.0
    lift_armature_kg: float = 0.1
    lift_m: float = 0.05
    lift_s: float = 0.5
    shake_amplitude_m: float = 0.01
    shake_hz: float = 2.0
    shake_s: float = 1.0

    def __post_init__(self) -> None:
        if self.cone not in CONES:
            raise ValueError(
                f"LiftParams.cone must be one of {', '.join(CONES)}, got {self.cone!r}"
            )
        for f in fields(self):
            if f.name == "cone":
                continue
            v = getattr(self, f.name)
            if not isinstance(v, int | float) or isinstance(v, bool) or not math.isfinite(v):
                raise ValueError(f"LiftParams.{f.name} must be a finite number, got {v!r}")
            if v < 0 or (v == 0 and f.name in _POSITIVE):
                need = "positive" if f.name in _POSITIVE else "non-negative"
                raise ValueError(f"LiftParams.{f.name} must be {need}, got {v!r}")


CONES = ("elliptic", "pyramidal")

_POSITIVE = frozenset(
    {
        "timestep_s",
        "impratio",
        "object_density_kg_m3",
        "body_density_kg_m3",
        "arm_armature_kg_m2",
        "digit_armature_kg_m2",
        "hold_s",
        "direction_hold_s",
        "lift_armature_kg",
        "max_slip_m",
        "rest_speed",
        "solref_timeconst_s",
        "backoff_deg",
    }
)

DEFAULT_PARAMS = LiftParams()

# The tag physicsFrictionModel's values: the friction model as a measured choice (issue 29).
# "elliptic10" is the profile's; "mujoco" MuJoCo's own defaults (pyramidal cone, impratio 1);
# the others change one thing of "elliptic10".
FRICTION_MODELS: dict[str, dict[str, float | int | str]] = {
    "elliptic10": {},
    "mujoco": {"cone": "pyramidal", "impratio": 1.0},
    "elliptic1": {"impratio": 1.0},
    "noslip": {"noslip_iterations": 10},
    "soft": {"solref_timeconst_s": 0.05},
}

__all__ = ["CONES", "DEFAULT_PARAMS", "FRICTION_MODELS", "LiftParams"]
