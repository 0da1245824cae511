"""From a resolved config to what a session needs: the scenes of its input conditions, their
affordance vectors A, and the learner. This is where geometry (the world) and the learner's
affordance codes meet; neither knows the other."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ilgm.body.arm_hand import SHOULDER
from ilgm.config import SimulationConfig
from ilgm.config.model import spherical_to_offset
from ilgm.learn import Learner, affordance_off, existence, location_code, tilt_code
from ilgm.world import Cube, Cylinder, Scene, Sphere, Table


@dataclass(frozen=True)
class Condition:
    """One input condition of the session loop (D8): a scene and its affordance vector."""

    label: str
    scene: Scene
    affordance: np.ndarray
    tilt: float | None = None
    location: tuple[float, float] | None = None  # (PAR elevation, MER azimuth), degrees


def object_center(par: float, mer: float, rad: float) -> np.ndarray:
    """World position of a point given from the shoulder as (PAR, MER, RAD)."""
    return SHOULDER + np.array(spherical_to_offset(par, mer, rad))


def build_scene(config: SimulationConfig, *, tilt: float | None = None,
                location: tuple[float, float] | None = None) -> Scene:
    """The scene of a config: its object at its location (or at `location` on the SE4 patch),
    with the dowel at `tilt`, and the table if any."""
    if location is None:
        center = object_center(*config.object_location)
    else:
        center = object_center(location[0], location[1], config.gridRAD)
    c = tuple(float(x) for x in center)
    kind = config.objectType
    if kind == "sphere":
        obj = Sphere(132.0 if config.objectSize is None else config.objectSize, c)
    elif kind == "cube":
        obj = Cube(66.0 if config.objectSize is None else config.objectSize, c)
    elif kind == "cylinder":
        t = config.objectTILT[0] if tilt is None else tilt
        obj = Cylinder(100.0 if config.objectSize is None else config.objectSize,
                       config.objectLength, c, float(t))
    else:  # the config validates this; kept for a clear message if a new kind slips in
        raise ValueError(f"objectType {kind!r} has no scene builder")
    table = None
    if config.table != "none":
        half = _half_height(obj)
        if config.table == "below":  # SE2a: the object rests on the table (gap below it)
            top = c[1] - half - config.tableGap
        else:  # SE2b: the object just under the table
            top = c[1] + half + config.tableGap + config.tableThickness
        table = Table(top=top, thickness=config.tableThickness)
    return Scene(obj, table)


def _half_height(obj) -> float:
    if isinstance(obj, Cube):
        return obj.side / 2.0
    if isinstance(obj, Sphere):
        return obj.inradius
    return abs(obj.axis[1]) * obj.length / 2.0 + obj.radius * np.hypot(obj.axis[0], obj.axis[2])


def affordance(config: SimulationConfig, *, tilt: float | None = None,
               location: tuple[float, float] | None = None) -> np.ndarray:
    """The Affordance layer's input A for a condition (Step 0)."""
    mode = config.affordance
    if mode == "existence":
        return existence()
    if mode == "tilt_off":
        return affordance_off(config.obj_tilt_code_len)
    if mode == "tilt":
        t = config.objectTILT[0] if tilt is None else tilt
        return tilt_code(t, config.minTILT, config.maxTILT, config.obj_tilt_code_len)
    if mode == "location":
        par, mer = location if location is not None else config.object_location[:2]
        return location_code(mer, par, (config.gridMERmin, config.gridMERmax),
                             (config.gridPARmin, config.gridPARmax),
                             (config.obj_locMER_code_len, config.obj_locPAR_code_len))
    raise ValueError(f"affordance {mode!r} has no encoder")


def training_conditions(config: SimulationConfig) -> list[Condition]:
    """The input conditions a session cycles through (D8): one per dowel tilt (SE3), one per
    grid node (SE4), else the single scene."""
    if config.affordance == "location":
        return [
            Condition(f"PAR={p:g} MER={m:g}", build_scene(config, location=(p, m)),
                      affordance(config, location=(p, m)), location=(p, m))
            for p, m in config.grid_nodes()
        ]
    if config.objectType == "cylinder":
        return [
            Condition(f"tilt={t:g}", build_scene(config, tilt=t), affordance(config, tilt=t),
                      tilt=t)
            for t in config.objectTILT
        ]
    return [Condition("object", build_scene(config), affordance(config))]


def make_learner(config: SimulationConfig) -> Learner:
    """The LG module sized and parameterised by the config (Appendix 3)."""
    return Learner(
        n_affordance=config.affordance_size,
        hand_position_shape=config.loc_shape,
        radius_range=config.hand_locRAD_range,
        wrist_rotation_shape=config.rot_shape,
        randomness=config.Randomness,
        max_rotate=config.MAXROTATE,
        sigma2=config.sigma2,
        eta=config.eta,
        n_virtual_finger=config.vf_code_len,
    )
