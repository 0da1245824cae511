"""Which experiment each Gymnasium environment (``ilgm.gym``) is: its id and the config it
loads.

The configs are the shipped resource files (``ilgm list``), the same that ``ilgm run`` and
``ilgm reproduce`` train on, so an environment's scenes, affordance codes, layer ranges,
reward and mechanics are the experiment's. Here, apart from ``ilgm.gym``, with no gymnasium
or numpy import: the CLI reads it to build its help.
"""

from __future__ import annotations

__all__ = ["ENV_IDS", "EXPERIMENTS", "env_id"]

# Experiment key (as `ilgm baselines` takes it) -> the config name for ilgm.config.load_config.
EXPERIMENTS: dict[str, str] = {
    "se1b": "se1b",  # the sphere (objectType sphere); object_type= runs the cube or cylinder
    "se2a": "se2a",  # the small cube on the table
    "se2b": "se2b",  # the small cube under the table
    "se3": "se3b",  # the dowel at 0, 45, 90 deg, affordance on (the tilt as a population code)
    "se4": "se4",  # the sphere at the 100 nodes of the location grid, location coded
}

ENV_IDS: dict[str, str] = {
    "se1b": "ilgm/SE1b-v0",
    "se2a": "ilgm/SE2a-v0",
    "se2b": "ilgm/SE2b-v0",
    "se3": "ilgm/SE3-v0",
    "se4": "ilgm/SE4-v0",
}


def env_id(experiment: str) -> str:
    """The registered id of an experiment key (``se2a`` -> ``ilgm/SE2a-v0``)."""
    key = experiment.lower()
    if key not in ENV_IDS:
        raise ValueError(
            f"no environment for experiment {experiment!r} (experiments: {', '.join(ENV_IDS)})"
        )
    return ENV_IDS[key]
