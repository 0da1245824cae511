"""Grasps checked in physics (issue 12): the same body, objects and table in MuJoCo, and a
lift test of a trial's final posture.

    scene_mjcf / build_model   ilgm.physics.mjcf    the MJCF, written from ilgm.body and ilgm.world
    LiftParams                 ilgm.physics.params  every constant of the check, with its reason
    lift_test / LiftResult     ilgm.physics.lift    held or dropped, the slip, the contact forces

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
