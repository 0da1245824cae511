"""ilgm.physics first: it chooses MuJoCo's headless OpenGL before mujoco is imported."""

import ilgm.physics  # noqa: F401
