"""The scenes and plans of the golden trials (tests/golden/test_golden.py).

The golden file was recorded by `python tests/golden/record.py` from main at b429c52 (the
numpy reference `ilgm.trial.run_trial` of that day and its bit-equal compiled twin), before the
mechanics were written once: every scene the experiments use, the table above and below, the
automatic palm orientation (SE1a) and the SE4 patch.
"""

from __future__ import annotations

import numpy as np

from ilgm.config import load_config
from ilgm.experiments.conditions import build_scene, rest_posture, training_conditions
from ilgm.motor import MotorPlan
from ilgm.motor.plan import WRIST_LIMITS_DEG
from ilgm.trial import EvaluationParams
from ilgm.world import Scene, Sphere, Table

PARAMS = EvaluationParams(cost_threshold=0.8, palm_threshold=150.0, beta=0.1)


def cases() -> dict[str, tuple]:
    """name -> (scene, start_arm_deg, reach_target, auto_palm)."""
    se1b = training_conditions(load_config("se1b"))[0].scene  # the sphere
    se2a = training_conditions(load_config("se2a"))[0]  # the cube on the table, rest posture
    se2b = training_conditions(load_config("se2b"))[0].scene  # the cube under the table
    se3 = load_config("se3b")  # the dowel
    se4 = training_conditions(load_config("se4"))
    sphere_on_table = Scene(
        Sphere(132.0, se2a.scene.object.center),
        Table(
            top=se2a.scene.object.center[1] - 110.0, x_range=(-300.0, 300.0), z_range=(-53.0, 547.0)
        ),
    )
    return {
        "sphere": (se1b, None, "INDEX0", False),
        "sphere_front_auto_palm": (
            training_conditions(load_config("se1a"))[0].scene,
            None,
            "INDEX1",
            True,
        ),
        "cube": (Scene(se2a.scene.object), None, "INDEX1", False),
        "cube_table_below_rest": (se2a.scene, se2a.start_arm_deg, "INDEX2", False),
        "cube_table_below_zero": (se2a.scene, None, "INDEX2", False),
        "cube_table_above": (se2b, None, "INDEX2", False),
        "sphere_table_below_rest": (
            sphere_on_table,
            rest_posture(sphere_on_table),
            "MIDDLE0",
            False,
        ),
        "dowel0": (build_scene(se3, tilt=0.0), None, "MIDDLE0", False),
        "dowel45": (build_scene(se3, tilt=45.0), None, "MIDDLE0", False),
        "dowel90": (build_scene(se3, tilt=90.0), None, "MIDDLE0", False),
        "dowel45_table_above": (
            Scene(build_scene(se3, tilt=45.0).object, Table(top=se2b.table.top + 120.0)),
            None,
            "THUMB2",
            False,
        ),
        "se4_first": (se4[0].scene, se4[0].start_arm_deg, "INDEX1", False),
        "se4_last": (se4[-1].scene, se4[-1].start_arm_deg, "INDEX1", False),
    }


def random_plan(rng: np.random.Generator, auto_palm: bool) -> MotorPlan:
    v = float(rng.uniform(0.0, 1.0))
    h = (
        float(rng.uniform(-180.0, 180.0)),
        float(rng.uniform(-90.0, 90.0)),
        float(rng.uniform(200.0, 600.0)),
    )
    if auto_palm:
        return MotorPlan(v, h, None)
    return MotorPlan(v, h, tuple(float(rng.uniform(lo, hi)) for lo, hi in WRIST_LIMITS_DEG))


def plan_from_record(rec: dict) -> MotorPlan:
    r = rec["r"]
    return MotorPlan(rec["v"], tuple(rec["h"]), None if r is None else tuple(r))


def summary(ev) -> dict:
    """What a golden trial records of a TrialEvaluation."""
    e = ev.error.value
    return {
        "outcome": ev.trial.outcome,
        "reward": float(ev.reward),
        "success": bool(ev.success),
        "E_min": None if not np.isfinite(e) else float(e),
        "contacts": [[c.segment, bool(c.virtual)] for c in ev.contacts],
        "touching": [c.segment for c in ev.trial.contacts],
        "q_final": [float(x) for x in ev.trial.q_final],
        "grasp_class": ev.grasp_class,
    }
