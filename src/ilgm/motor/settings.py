"""Step sizes and tolerances of movement generation (lengths in body units)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ilgm.body.arm_hand import HAND_MODELS
from ilgm.config.profiles import switch_choices


class Steps(NamedTuple):
    """`MotorSettings` as compiled code takes it (a record of scalars)."""

    max_transport_steps: int
    via_tolerance: float
    approach_step: float
    wrist_steps: int
    max_joint_step: float
    enclosure_step: float
    enclosure_iterations: int
    touch_tolerance: float
    penetration_tolerance: float
    bisection_steps: int
    # Only comparisons of gaps with the tolerances steer the movement: a capsule provably
    # farther than this need not be measured to the end (the margin dwarfs rounding).
    cut: float
    synergy: bool  # enclosureModel = synergy (the simulator's), else each joint alone
    centreline: bool  # contactModel = centreline: contacts of the segments' centre lines
    palm_virtual: bool  # palmModel = virtual: the palm only as a virtual finger
    palm_through_centre: bool  # palmDistance = throughCentre: the simulator's palm distance
    ghost_transport: bool  # transportContact = ignore: the transport passes through the object
    keep_inside: bool  # collisionModel = inside: the reflex keeps a step that enters the object
    point_collisions: bool  # collisionModel = points: collisions of distal ends and middles
    wrist_at_approach: bool  # wristTiming = at_approach: the wrist turns at once, there
    simulator_reach: bool  # reachModel = simulator: the simulator's REACH1 and REACH2
    crossed_face: bool  # contactFace = crossed: a crossing line's face gives point and normal


# The switches' values, as the config registry defines them (each defined there once).
ENCLOSURE_MODELS = switch_choices("enclosureModel")
CONTACT_MODELS = switch_choices("contactModel")
PALM_MODELS = switch_choices("palmModel")
PALM_DISTANCES = switch_choices("palmDistance")
VIA_POINTS = ("reach_target", "wrist")  # no switch: hpRanges picks it (from_config)
TRANSPORT_CONTACTS = switch_choices("transportContact")
COLLISION_MODELS = switch_choices("collisionModel")
WRIST_TIMINGS = switch_choices("wristTiming")
REACH_MODELS = switch_choices("reachModel")
CONTACT_FACES = switch_choices("contactFace")


@dataclass(frozen=True)
class MotorSettings:
    """Step sizes and tolerances of movement generation (lengths in body units)."""

    max_transport_steps: int = 200
    via_tolerance: float = 5.0  # the via point counts as reached within this distance
    approach_step: float = 12.0  # path length per approach step
    wrist_steps: int = 40  # steps the wrist takes from its start to r
    max_joint_step: float = 0.06  # rad, cap on an arm joint's change per step
    enclosure_step: float = 0.15  # rad per reflex step (original simulator)
    enclosure_iterations: int = 40  # reflex steps at most (original simulator)
    touch_tolerance: float = 1.0  # a segment within this gap touches
    penetration_tolerance: float = 2.0  # deepest allowed penetration after bisection
    bisection_steps: int = 16
    start_wrist_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)  # horizontal, palm down
    # switch enclosureModel (d): "independent" (each digit joint flexes alone, ours) or
    # "synergy" (the simulator's fixed ratios, no flexion during the approach)
    enclosure_model: str = "independent"
    # switch contactModel (a): "capsule" (ours: the skin touches; push directions from the
    # whole digit) or "centreline" (the simulator: a segment's centre line meets the object;
    # the metacarpals are never contacts; push direction from the segment's own joint)
    contact_model: str = "capsule"
    # switch palmModel (b): "capsule" (ours: the palm's capsules are contacts; D10's virtual
    # palm when they do not touch) or "virtual" (the simulator: the palm only as a virtual
    # finger, and a grasp with the object's centre behind the palm plane rejected)
    palm_model: str = "capsule"
    # with palm_model "virtual": the palm's distance to the object along the palm normal from
    # the palm centre ("alongNormal", issue 14's switch b) or, as the simulator's Hand.java
    # measured it, from the palm centre to the nearer crossing of the line through the
    # object's centre along the palm normal ("throughCentre")
    palm_distance: str = "alongNormal"
    # switch hpRanges (i): what the transport brings to the via point o + h: the
    # Reach2Target point (ours, "reach_target") or the wrist (the simulator's REACH1:
    # `Graspable.reachoffset` targets the WRISTx joint, "wrist"); the approach always brings
    # the Reach2Target point to o
    via_point: str = "reach_target"
    # switch transportContact (l): "stop" (ours: a touch of the object ends the transport;
    # the approach and the reflex start from there) or "ignore" (the simulator's REACH1, which
    # never checks the object: the hand may pass into it; the table still stops it)
    transport_contact: str = "stop"
    # switch collisionModel (m): "touch" (ours: every step that enters the object is backed
    # off to the first touch) or "inside" (the simulator's GRASP1: a digit joint's step that
    # enters the object is kept, the joint blocked, and a segment wholly inside the object is
    # no contact, as `Object3d.segmentIntersection` finds none within the segment) or
    # "points" (as "inside", and in the approach and the reflex a segment collides only when
    # its distal end or its middle is inside the object, the simulator's
    # `segmentCollision` / `new_segmentCollision`; the contacts are then found as the contact
    # model finds them)
    collision_model: str = "touch"
    # switch wristTiming (n): "gradual" (ours: the wrist turns from its start to r over
    # wrist_steps steps of the transport and the approach) or "at_approach" (the simulator:
    # REACH1 leaves the wrist unrotated, REACH2 sets it at once, `constrainedRotate`; a first
    # step that enters the object is then backed off toward the unrotated via posture, as
    # `weighted_restoreAngles(lastOK, w)` was, which partly undoes the rotation)
    wrist_timing: str = "gradual"
    # switch handModel (o): the hand's geometry, "ours" (docs/body.md: parallel fingers, the
    # knuckles centred) or "simulator" (the simulator's hand as it babbles, erharm.seg after
    # Hand.adjustHand: fanned fingers, each flexing about its own axis, its knuckles and thumb
    # base); the chain, lengths and limits are the same
    hand_model: str = "ours"
    # switch reachModel (q), MG steps 2-3: "straight" (ours: steps of eq. 20 to the via
    # point, then of approach_step along the straight line to o, stopped at the first touch)
    # or "simulator" (REACH1 and REACH2, `Object3d.tickBabble`: ticks of five fixed-gain
    # Jacobian-transpose steps; a colliding approach posture blended back toward the last
    # free one until free; `ilgm.motor.transport`)
    reach_model: str = "straight"
    # switch contactFace (r): a contact's point and normal, the surface point nearest the
    # segment ("nearest") or, on a polytope, where its centre line crosses the first crossed
    # face in the face order ("crossed", the simulator's `Hand.addseg_and_child`)
    contact_face: str = "nearest"

    @classmethod
    def from_config(cls, config) -> MotorSettings:
        """The settings a config asks for (its enclosureModel, contactModel, palmModel,
        palmDistance, transportContact, collisionModel, wristTiming, handModel, reachModel and
        contactFace; the via point's effector by hpRanges; the rest the defaults)."""
        settings = cls(
            enclosure_model=config.enclosureModel,
            contact_model=config.contactModel,
            palm_model=config.palmModel,
            palm_distance=config.palmDistance,
            via_point="wrist" if config.hpRanges == "simulator" else "reach_target",
            transport_contact=config.transportContact,
            collision_model=config.collisionModel,
            wrist_timing=config.wristTiming,
            hand_model=config.handModel,
            reach_model=config.reachModel,
            contact_face=config.contactFace,
        )
        # the shared default object where nothing differs (its compiled Steps are built once)
        return DEFAULT_SETTINGS if settings == DEFAULT_SETTINGS else settings

    def __post_init__(self):
        for name, allowed in (
            ("enclosure_model", ENCLOSURE_MODELS),
            ("contact_model", CONTACT_MODELS),
            ("palm_model", PALM_MODELS),
            ("palm_distance", PALM_DISTANCES),
            ("via_point", VIA_POINTS),
            ("transport_contact", TRANSPORT_CONTACTS),
            ("collision_model", COLLISION_MODELS),
            ("wrist_timing", WRIST_TIMINGS),
            ("hand_model", HAND_MODELS),
            ("reach_model", REACH_MODELS),
            ("contact_face", CONTACT_FACES),
        ):
            if getattr(self, name) not in allowed:
                raise ValueError(
                    f"MotorSettings.{name} must be one of {', '.join(allowed)}, "
                    f"got {getattr(self, name)!r}"
                )
        for name in (
            "via_tolerance",
            "approach_step",
            "max_joint_step",
            "enclosure_step",
            "touch_tolerance",
            "penetration_tolerance",
        ):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise ValueError(f"MotorSettings.{name} must be positive, got {v!r}")
        for name in (
            "max_transport_steps",
            "wrist_steps",
            "enclosure_iterations",
            "bisection_steps",
        ):
            v = getattr(self, name)
            if int(v) != v or v < 1:
                raise ValueError(f"MotorSettings.{name} must be a positive integer, got {v!r}")

    def steps(self) -> Steps:
        return Steps(
            int(self.max_transport_steps),
            float(self.via_tolerance),
            float(self.approach_step),
            int(self.wrist_steps),
            float(self.max_joint_step),
            float(self.enclosure_step),
            int(self.enclosure_iterations),
            float(self.touch_tolerance),
            float(self.penetration_tolerance),
            int(self.bisection_steps),
            float(self.touch_tolerance) + 1e-6,
            self.enclosure_model == "synergy",
            self.contact_model == "centreline",
            self.palm_model == "virtual",
            self.palm_distance == "throughCentre",
            self.transport_contact == "ignore",
            self.collision_model in ("inside", "points"),
            self.collision_model == "points",
            self.wrist_timing == "at_approach",
            self.reach_model == "simulator",
            self.contact_face == "crossed",
        )


DEFAULT_SETTINGS = MotorSettings()
