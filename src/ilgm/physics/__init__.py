"""Grasps checked in physics (issue 12): the commands on run folders, ``ilgm physics`` (the lift
test of a run's trials, ``run``) and ``ilgm view`` (a trial's final posture in MuJoCo,
``view``), with their parser (``cli``). The engine they drive (the MJCF, the lift test, the
judge of a trial) is ``ilgm.physics_engine``; its modules keep their old names here
(``ilgm.physics.lift`` and so on).

`mujoco` is an optional dependency (``pip install ilgm[physics]``); it is imported when a
model is built, not with this package.
"""

import ilgm.physics_engine  # noqa: F401  (MuJoCo's OpenGL backend, set before mujoco loads)
