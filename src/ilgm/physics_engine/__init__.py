"""The physics engine (issue 12, issue 23): the same body, objects and table in MuJoCo, and a
lift test of a trial's final posture, which judges a trial under ``successModel = physics``.
Below the trial, which calls it; the commands on run folders (``ilgm physics``, ``ilgm view``)
are in ``ilgm.physics``.

    scene_mjcf / build_model   mjcf    the MJCF, written from ilgm.body and ilgm.world
    LiftParams                 params  every constant of the check, with its reason
    lift_test / LiftResult     lift    held or dropped, the slip, the contact forces
    judge / PhysicalOutcome    judge   a trial's success in physics (successModel = physics)

`mujoco` is an optional dependency (``pip install ilgm[physics]``); it is imported when a
model is built, not with this package.
"""

import os as _os
import sys as _sys

# MuJoCo picks its OpenGL backend once, when it is first imported. Without a display (a
# server, CI) the offscreen renderer of `ilgm view --png` needs EGL, not GLFW's window.
if (
    "mujoco" not in _sys.modules
    and _sys.platform.startswith("linux")
    and not (_os.environ.get("DISPLAY") or _os.environ.get("WAYLAND_DISPLAY"))
):
    _os.environ.setdefault("MUJOCO_GL", "egl")
