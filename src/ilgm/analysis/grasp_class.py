"""Grasp classes (D14): power (the palm in the grasp), precision (digits only, with the number
of digits), lateral pinch (the thumb against the side of the index finger); and the Lockman et
al. (1984) criterion for the dowel (a stable grasp, or a finger wrapped around the dowel)."""

from __future__ import annotations

import numpy as np

from ilgm.body.arm_hand import SEGMENT_INDEX, SEGMENTS

POWER = "power"
PRECISION = "precision"
LATERAL_PINCH = "lateral pinch"
NONE = "none"


def contact_digits(segments) -> list[str]:
    """The digits touching (index, middle, ring, little, thumb), in hand order, palm excluded."""
    out = []
    for name in segments:
        if name == "palm":
            continue
        d = SEGMENTS[SEGMENT_INDEX[name]].digit
        if d not in out:
            out.append(d)
    order = ("index", "middle", "ring", "little", "thumb")
    return sorted(out, key=order.index)


def grasp_class(contacts, hand_rotation: np.ndarray, success: bool) -> tuple[str, int]:
    """(class, number of digits) of a grasp; class "none" when the grasp is not a success.

    Lateral pinch: only the thumb and the index touch, and the index touches with its radial
    side: the contact normal lies within 45 degrees of the hand's transverse axis."""
    segs = [c.segment for c in contacts]
    digits = contact_digits(segs)
    if not success:
        return NONE, len(digits)
    if "palm" in segs:
        return POWER, len(digits)
    if set(digits) == {"thumb", "index"}:
        across = hand_rotation[:, 0]  # the hand frame's x: from the index toward the little
        for c in contacts:
            if c.segment.startswith("index") and abs(float(np.dot(c.normal, across))) > np.cos(
                np.radians(45)
            ):
                return LATERAL_PINCH, 2
    return PRECISION, len(digits)


def lockman_grasp(contacts, success: bool) -> bool:
    """Lockman et al.'s criterion: a stable grasp, or a finger wrapped around the dowel (both of
    its phalanges touching)."""
    if success:
        return True
    segs = {c.segment for c in contacts}
    return any(
        f"{d}_proximal" in segs and f"{d}_distal" in segs
        for d in ("index", "middle", "ring", "little")
    )


def touching(segments) -> str:
    """What touches, in hand order: "palm + index + thumb", or "no contact"."""
    segs = [s for s in segments if s]
    parts = (["palm"] if "palm" in segs else []) + contact_digits(segs)
    return " + ".join(parts) if parts else "no contact"


def grasp_label(grasp_class_name: str, segments) -> str:
    """The grasp in the words a grasp researcher uses: what touches, then the class, e.g.
    "palm + index (power)", "thumb-index pinch (precision)", "thumb against the side of the
    index (lateral pinch)", "thumb + index + middle (3-digit precision)". A class name alone
    ("power, 1 digit") reads as a contradiction: a power grasp is the palm against the digits."""
    digits = contact_digits([s for s in segments if s])
    if grasp_class_name == NONE:
        return f"no stable grasp ({touching(segments)})"
    if grasp_class_name == LATERAL_PINCH:
        return "thumb against the side of the index (lateral pinch)"
    if grasp_class_name == POWER:
        return f"palm + {' + '.join(digits)} (power)" if digits else "palm alone (power)"
    if len(digits) == 1:  # D14 calls it precision (digits only); say what it is
        return f"{digits[0]} alone (one digit, no palm)"
    if digits == ["index", "thumb"]:
        return "thumb-index pinch (precision)"
    if "thumb" not in digits:
        return f"{' + '.join(digits)}, no thumb ({len(digits)}-digit precision)"
    order = ["thumb"] + [d for d in digits if d != "thumb"]
    return f"{' + '.join(order)} ({len(digits)}-digit precision)"
