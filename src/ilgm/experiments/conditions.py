"""From a resolved config to what a session needs: the scenes of its input conditions, their
affordance vectors A, and the learner. This is where geometry (the world) and the learner's
affordance codes meet; neither knows the other."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from threadpoolctl import threadpool_limits

from ilgm.body import solve_ik, zero_posture
from ilgm.body.arm_hand import SHOULDER
from ilgm.config import SimulationConfig
from ilgm.config.model import spherical_to_offset
from ilgm.config.schema import CYLINDER_SIDES
from ilgm.learn import Learner, affordance_off, existence, location_code, tilt_code
from ilgm.learn.affordance import location_code_nearest
from ilgm.learn.hand_position import (
    SIMULATOR_AZIMUTH_RANGE,
    SIMULATOR_ELEVATION_RANGE,
    SIMULATOR_RADIUS,
)
from ilgm.learn.wrist_rotation import SIMULATOR_BANK_RANGE
from ilgm.world import Cube, Cylinder, Scene, Sphere, Table

TABLE_HALF_WIDTH = 300.0  # the SE2 table: a board 600 x 600 around the object (ours)


@dataclass(frozen=True)
class Condition:
    """One input condition of the session loop (D8): a scene and its affordance vector."""

    label: str
    scene: Scene
    affordance: np.ndarray
    tilt: float | None = None
    location: tuple[float, float] | None = None  # (PAR elevation, MER azimuth), degrees
    # The arm's rest posture (four angles, degrees) when not the zero posture: with a table
    # below the object the hand starts resting above the table, near the body.
    start_arm_deg: tuple[float, float, float, float] | None = None


def object_center(par: float, mer: float, rad: float) -> np.ndarray:
    """World position of a point given from the shoulder as (PAR, MER, RAD)."""
    return SHOULDER + np.array(spherical_to_offset(par, mer, rad))


def build_scene(
    config: SimulationConfig,
    *,
    tilt: float | None = None,
    location: tuple[float, float] | None = None,
    center: tuple[float, float, float] | None = None,
) -> Scene:
    """The scene of a config: its object at its location (or at `location` on the SE4 patch,
    or at the world point `center`), with the dowel at `tilt`, and the table if any."""
    if center is not None:
        center = np.asarray(center, dtype=float)
    elif location is None:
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
        obj = Cylinder(
            100.0 if config.objectSize is None else config.objectSize,
            config.objectLength,
            c,
            float(t),
            CYLINDER_SIDES[config.cylinderSection],
        )
    else:  # the config validates this; kept for a clear message if a new kind slips in
        raise ValueError(f"objectType {kind!r} has no scene builder")
    table = None
    if config.table != "none":
        half = _half_height(obj)
        if config.table == "below":  # SE2a: the object rests on the table (gap below it)
            top = c[1] - half - config.tableGap
        else:  # SE2b: the object just under the table
            top = c[1] + half + config.tableGap + config.tableThickness
        # A board centred on the object (TABLE_HALF_WIDTH each way), not a slab under the
        # whole workspace: the zero posture (hand at shoulder height - 800) would otherwise
        # start under it. See docs/decisions.md.
        w = TABLE_HALF_WIDTH
        table = Table(
            top=top,
            thickness=config.tableThickness,
            x_range=(c[0] - w, c[0] + w),
            z_range=(c[2] - w, c[2] + w),
        )
    return Scene(obj, table)


def _half_height(obj) -> float:
    if isinstance(obj, Cube):
        return obj.side / 2.0
    if isinstance(obj, Sphere):
        return obj.inradius
    return abs(obj.axis[1]) * obj.length / 2.0 + obj.radius * np.hypot(obj.axis[0], obj.axis[2])


def affordance(
    config: SimulationConfig,
    *,
    tilt: float | None = None,
    location: tuple[float, float] | None = None,
) -> np.ndarray:
    """The Affordance layer's input A for a condition (Step 0)."""
    mode = config.affordance
    if mode == "existence":
        return existence()
    if mode == "tilt_off":
        return affordance_off(config.obj_tilt_code_len)
    if mode == "tilt":
        t = config.objectTILT[0] if tilt is None else tilt
        return tilt_code(
            t, config.minTILT, config.maxTILT, config.obj_tilt_code_len, config.affordanceSigma2
        )
    if mode == "location":
        par, mer = location if location is not None else config.object_location[:2]
        where = (
            mer,
            par,
            (config.gridMERmin, config.gridMERmax),
            (config.gridPARmin, config.gridPARmax),
            (config.obj_locMER_code_len, config.obj_locPAR_code_len),
        )
        if config.se4Coding == "nearest":
            return location_code_nearest(*where)
        return location_code(*where, sigma2=config.affordanceSigma2)
    raise ValueError(f"affordance {mode!r} has no encoder")


def training_conditions(config: SimulationConfig) -> list[Condition]:
    """The input conditions a session cycles through (D8): one per dowel tilt (SE3), one per
    grid node (SE4), else the single scene."""
    if config.affordance == "location":
        return [
            Condition(
                f"PAR={p:g} MER={m:g}",
                build_scene(config, location=(p, m)),
                affordance(config, location=(p, m)),
                location=(p, m),
            )
            for p, m in config.grid_nodes()
        ]
    if config.objectType == "cylinder":
        return [
            Condition(
                f"tilt={t:g}", build_scene(config, tilt=t), affordance(config, tilt=t), tilt=t
            )
            for t in config.objectTILT
        ]
    scene = build_scene(config)
    start = rest_posture(scene, config.handModel)
    return [Condition("object", scene, affordance(config), start_arm_deg=start)]


def rest_posture(scene: Scene, hand: str = "ours") -> tuple[float, float, float, float] | None:
    """The arm's start posture for a scene: the zero posture, except with a table below the
    object, where the zero posture's hand would be under the board; then the hand rests above
    the board's near edge (its knuckle 120 above the top, 80 short of the edge), palm down
    (the knuckle of the hand model `hand`)."""
    t = scene.table
    if t is None or t.top > scene.center[1]:
        return None
    target = np.array([scene.center[0], t.top + 120.0, t.z_range[0] - 80.0])
    res = solve_ik(zero_posture(), target, "INDEX0", max_steps=2000, hand=hand)
    if not res.reached:
        raise ValueError(f"no rest posture above the table: {res.reason}")
    return tuple(float(x) for x in np.degrees(res.q[:4]))


def location_from_shoulder(center) -> tuple[float, float, float]:
    """(PAR elevation, MER azimuth, RAD distance) of a world point from the shoulder, degrees:
    the inverse of ``object_center``."""
    d = np.asarray(center, dtype=float) - SHOULDER
    rad = float(np.linalg.norm(d))
    if rad == 0.0:
        return (0.0, 0.0, 0.0)
    par = float(np.degrees(np.arcsin(np.clip(d[1] / rad, -1.0, 1.0))))
    mer = float(np.degrees(np.arctan2(d[0], d[2])))
    return (par, mer, rad)


def location_label(par: float, mer: float) -> str:
    return f"PAR={par:g} MER={mer:g}"


def off_grid_conditions(
    config: SimulationConfig, locations: Sequence[tuple[float, float]]
) -> list[Condition]:
    """SE4 test conditions at locations that need not be grid nodes."""
    return [
        Condition(
            location_label(p, m),
            build_scene(config, location=(p, m)),
            affordance(config, location=(p, m)),
            location=(float(p), float(m)),
        )
        for p, m in locations
    ]


def conditions_at(
    config: SimulationConfig, centers: list[tuple[float, float, float]]
) -> list[Condition]:
    """Test conditions with the config's object at world points (``ilgm test --object-at``),
    the affordance coded as the config's experiment codes it: SE4 (affordance = location) by
    the point's direction from the shoulder (its PAR, MER; the nearest node with se4Coding =
    nearest), a dowel once per training tilt, otherwise as in training. The table (SE2) comes
    along, placed about the object as in training."""
    out = []
    for c in centers:
        c = tuple(float(x) for x in c)
        par, mer, rad = location_from_shoulder(c)
        where = f"x={c[0]:g} y={c[1]:g} z={c[2]:g}"
        tilts = config.objectTILT if config.objectType == "cylinder" else (None,)
        for t in tilts:
            scene = build_scene(config, tilt=t, center=c)
            label = where if t is None or len(tilts) == 1 else f"{where} tilt={t:g}"
            start = rest_posture(scene, config.handModel)
            out.append(
                Condition(
                    label,
                    scene,
                    affordance(config, tilt=t, location=(par, mer)),
                    tilt=None if t is None else float(t),
                    location=(par, mer),
                    start_arm_deg=start,
                )
            )
    return out


def make_learner(config: SimulationConfig) -> Learner:
    """The LG module sized and parameterised by the config (Appendix 3) and its switches
    (D17): hpRanges (the preferred ranges), hpLearning (H's code and rate), testChoice,
    hpUpdate (when H learns), layerActivation (with softmaxTemperature) and rewardAggregate
    (issue 31)."""
    ranges = {}
    radius_range = config.hand_locRAD_range
    if config.hpRanges == "simulator":
        ranges = dict(
            azimuth_range=SIMULATOR_AZIMUTH_RANGE,
            elevation_range=SIMULATOR_ELEVATION_RANGE,
            radius_single=SIMULATOR_RADIUS,
            bank_range=SIMULATOR_BANK_RANGE,
        )
        radius_range = (SIMULATOR_RADIUS, SIMULATOR_RADIUS)
    alone = config.hpLearning == "alone"
    # The layers' tables (population codes, their preferred-value tables) are built with one
    # BLAS thread: a threaded BLAS sums their products in an order set by its thread count,
    # which changes their last bits (5.7e-14 in SE1b's Wrist Rotation values) and, trials
    # later, the run (issue 10). So a seed gives the same tables, and the same run, under
    # any OPENBLAS_NUM_THREADS, in `ilgm run` and in a sweep's worker alike.
    with threadpool_limits(limits=1):
        learner = _learner(config, ranges, radius_range, alone)
    learner.hand_position_update = config.hpUpdate
    return learner


def training_randomness(config: SimulationConfig) -> float:
    """The Randomness training draws with (eqs. 8, 13): the experiment's, or, with the switch
    exploration set to a number, at most that number (issue 31)."""
    if config.exploration == "table":
        return config.Randomness
    return min(config.Randomness, float(config.exploration))


def _learner(config: SimulationConfig, ranges: dict, radius_range, alone: bool) -> Learner:
    return Learner(
        n_affordance=config.affordance_size,
        hand_position_shape=config.loc_shape,
        radius_range=radius_range,
        wrist_rotation_shape=config.rot_shape,
        randomness=training_randomness(config),
        max_rotate=config.MAXROTATE,
        sigma2=config.sigma2,
        eta=config.eta,
        n_virtual_finger=config.vf_code_len,
        hand_position_spread=not alone,
        hand_position_rate_scale=5.0 if alone else 1.0,
        test_choice=config.testChoice,
        layer_activation=config.layerActivation,
        softmax_temperature=config.softmaxTemperature,
        reward_aggregate=config.rewardAggregate,
        **ranges,
    )
