"""Grasps checked in physics (issue 12): the same body, objects and table in MuJoCo, and a
lift test of a trial's final posture.

    scene_mjcf / build_model   ilgm.physics.mjcf    the MJCF, written from ilgm.body and ilgm.world
    LiftParams                 ilgm.physics.params  every constant of the check, with its reason
    lift_test / LiftResult     ilgm.physics.lift    held or dropped, the slip, the contact forces

`mujoco` is an optional dependency (``pip install ilgm[physics]``); it is imported when a
model is built, not with this package.
"""
