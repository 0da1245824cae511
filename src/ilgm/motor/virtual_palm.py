"""The palm as a virtual finger (D10; Appendix 3, palmThreshold).

"If the distance of the touched object to the palm is less than palmThreshold and the movement
of the object due to finger contact is towards the palm, then the palm is used as a virtual
finger to counteract the force exerted by the fingers." The distance is taken along the palm
normal from the palm centre (original simulator); the palm pushes along its normal.
"""

from __future__ import annotations

import numpy as np

from ilgm.motor.trial import Contact, Trial
from ilgm.world.scene import Scene, surface_along_ray


def virtual_palm_contact(trial: Trial, scene: Scene, palm_threshold: float) -> Contact | None:
    """The palm's virtual contact for a trial, or None when D10's conditions do not hold (the
    palm already touches, the object is farther than palm_threshold along the palm normal, or
    the finger forces do not push the object toward the palm)."""
    if not (np.isfinite(palm_threshold) and palm_threshold >= 0):
        raise ValueError(f"palm_threshold must be >= 0, got {palm_threshold!r}")
    if any(c.segment == "palm" for c in trial.contacts):
        return None
    fingers = [c for c in trial.contacts if c.segment != "palm"]
    if not fingers:
        return None
    normal = trial.palm_normal
    # The net push of the fingers along the palm normal: negative means toward the palm.
    push = sum(
        float(np.dot(c.direction, c.normal)) * float(np.dot(c.normal, normal)) for c in fingers
    )
    if push >= 0:
        return None
    hit = surface_along_ray(
        trial.palm_center, normal, scene.object_solid(), max_dist=palm_threshold
    )
    if hit is None:
        return None
    dist, point, inward = hit
    if dist > palm_threshold:
        return None
    return Contact("palm", point, inward, normal.copy(), gap=dist, virtual=True)
