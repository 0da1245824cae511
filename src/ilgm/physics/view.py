"""`ilgm view`: a logged trial in MuJoCo, interactively or as a rendered image.

Interactive (`mujoco.viewer`, a desktop): the movement replayed posture by posture, then held
at the final posture. Headless (`--png`): the final posture rendered by MuJoCo's offscreen
renderer; it needs a headless OpenGL: EGL (set by ilgm.physics where there is no display)
or the one MUJOCO_GL names (osmesa). Where it cannot be had, the matplotlib rendering of
`ilgm show` is written instead (its grip view first), and the message says why. Both are
drawn in a light room with a floor grid, the camera across the grip as `ilgm show`'s grip
panel (``viz.figures.grip_views``).
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import numpy as np

from ilgm.physics.units import to_m

WIDTH, HEIGHT = 1280, 960


# A light room (issue 24 j: the view was drawn on black, with no cue of which way is up): a
# pale sky, a floor with a 1 cm grid under the scene, a softer headlight.
_ROOM_ASSET = """\
    <texture name="ilgm-sky" type="skybox" builtin="gradient" rgb1="1 1 1"
             rgb2="0.82 0.87 0.93" width="256" height="1536"/>
    <texture name="ilgm-grid" type="2d" builtin="checker" rgb1="0.93 0.93 0.93"
             rgb2="0.88 0.88 0.88" mark="edge" markrgb="0.6 0.6 0.6" width="200" height="200"/>
    <material name="ilgm-floor" texture="ilgm-grid" texrepeat="50 50" texuniform="true"/>
"""
_HEADLIGHT = '<headlight ambient="0.3 0.3 0.3" diffuse="0.45 0.45 0.45"/>'
FOVY = 45.0  # degrees


def _look_at_xml(eye: np.ndarray, target: np.ndarray) -> str:
    """A camera at ``eye`` (metres) looking at ``target``, the world's up (y) up on screen."""
    f = (target - eye) / np.linalg.norm(target - eye)
    z = -f
    x = np.cross([0.0, 1.0, 0.0], z)
    if np.linalg.norm(x) < 1e-9:  # straight down or up: the screen's right is world x
        x = np.array([1.0, 0.0, 0.0])
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    v = " ".join(repr(float(a)) for a in (*x, *y))
    e = " ".join(repr(float(a)) for a in eye)
    return f'    <camera name="view" pos="{e}" xyaxes="{v}" fovy="{FOVY!r}"/>\n'


def _scene_points(scene, q: np.ndarray | None) -> np.ndarray:
    from ilgm.viz.figures import object_faces

    pts = [np.vstack(object_faces(scene.object))]
    if q is not None:
        from ilgm.body.arm_hand import SEGMENTS
        from ilgm.body.kinematics import segment_endpoints

        hand = [i for i, sg in enumerate(SEGMENTS) if sg.part != "arm"]
        pts.append(segment_endpoints(q)[hand].reshape(-1, 3))
    return np.vstack(pts)


def grip_camera(
    scene, q: np.ndarray | None = None, view: tuple[float, float] | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """(eye, target) in metres: the camera on the side ``view`` (elevation, azimuth in
    degrees, as ``ilgm show``'s panels: ``viz.figures.grip_views`` for a grasp) looks from,
    far enough for the object and the hand (posture ``q``) to fill about 80% of the frame.
    Without ``view``: in front of and above the object."""
    pts = _scene_points(scene, q)
    target = (pts.max(axis=0) + pts.min(axis=0)) / 2.0
    radius = float(np.max(np.linalg.norm(pts - target, axis=1)))
    if view is None:
        d = np.array([0.08, 0.06, 0.20]) / np.linalg.norm([0.08, 0.06, 0.20])
    else:  # mplot3d's camera, its plot axes (x, z, y) of the world
        el, az = np.radians(view[0]), np.radians(view[1])
        d = np.array([np.cos(el) * np.cos(az), np.sin(el), np.cos(el) * np.sin(az)])
    dist = 1.5 * radius / np.tan(np.radians(FOVY) / 2.0)
    return to_m(target + d * dist), to_m(target)


def _model_with_camera(scene, q: np.ndarray | None = None, view=None):
    import mujoco

    from ilgm.physics.mjcf import scene_mjcf

    xml = scene_mjcf(scene)
    eye, target = grip_camera(scene, q, view)
    low = float(np.min(_scene_points(scene, q)[:, 1]))
    if scene.table is not None:
        t = scene.table
        low = min(low, t.top - t.thickness)
    # The floor: a plane (normal +y, the world's up) under everything, drawn only (no contact)
    floor = np.array([target[0], to_m(low - 40.0), target[2]])
    floor_xml = (
        f'    <geom name="ilgm-floor" type="plane" size="5 5 0.1" zaxis="0 1 0" '
        f'pos="{" ".join(repr(float(a)) for a in floor)}" material="ilgm-floor" '
        'contype="0" conaffinity="0"/>\n'
    )
    xml = xml.replace("  <asset>\n", "  <asset>\n" + _ROOM_ASSET, 1)
    xml = xml.replace("<visual>", "<visual>" + _HEADLIGHT, 1)
    cam = _look_at_xml(eye, target)
    xml = xml.replace("  </worldbody>", floor_xml + cam + "  </worldbody>", 1)
    return mujoco.MjModel.from_xml_string(xml)


def _pose(model, data, q: np.ndarray) -> None:
    import mujoco

    from ilgm.body.arm_hand import JOINT_NAMES

    for name, angle in zip(JOINT_NAMES, q, strict=True):
        data.qpos[model.jnt_qposadr[model.joint(name).id]] = angle
    mujoco.mj_kinematics(model, data)
    mujoco.mj_camlight(model, data)  # the camera follows its target (kinematics alone leaves it)


def render_array(q: np.ndarray, scene, view: tuple[float, float] | None = None) -> np.ndarray:
    """The posture `q` with the scene's object and table, rendered offscreen: an RGB array
    (HEIGHT x WIDTH x 3), the camera on the side `view` (elevation, azimuth; see
    `grip_camera`). Raises RuntimeError naming the OpenGL backend (MUJOCO_GL) when it does
    not work."""
    # MuJoCo reads MUJOCO_GL once, when it is first imported (ilgm.physics sets egl where
    # there is no display): one backend a process, so one try
    if "mujoco" not in sys.modules:
        os.environ.setdefault("MUJOCO_GL", "egl")
    gl = os.environ.get("MUJOCO_GL", "glfw")
    try:
        import mujoco

        m = _model_with_camera(scene, q, view)
        d = mujoco.MjData(m)
        _pose(m, d, q)
        with mujoco.Renderer(m, HEIGHT, WIDTH) as r:
            r.update_scene(d, camera="view")
            return np.asarray(r.render())
    except Exception as e:  # noqa: BLE001 - any GL failure: say which; the caller falls back
        first = str(e).splitlines()[0] if str(e) else type(e).__name__
        raise RuntimeError(
            f"no headless OpenGL for MuJoCo's renderer (MUJOCO_GL={gl}: {first}; "
            "MUJOCO_GL=osmesa with OSMesa installed is the other way)"
        ) from e


def render_png(
    q: np.ndarray,
    scene,
    path: str | os.PathLike[str],
    view: tuple[float, float] | None = None,
) -> Path:
    """`render_array` written to the PNG `path`."""
    from PIL import Image

    pixels = render_array(q, scene, view)
    out = Path(path)
    Image.fromarray(pixels).save(out)
    return out


MUJOCO_PANEL = "in MuJoCo (offscreen), across the grip:\nthe final posture as its test starts"


def mujoco_panels(items) -> list[tuple[str, np.ndarray]]:
    """For each logged trial (``session.replay``'s items), its final posture rendered by
    MuJoCo across the grip, with a title: the panels ``ilgm show --mujoco`` draws beside the
    kinematic ones (``viz.show.still_figure``'s ``beside``). Raises RuntimeError where
    there is no headless OpenGL."""
    from ilgm.viz.figures import grip_views

    out = []
    for it in items:
        ev = it.evaluation
        side = grip_views(ev.trial, it.condition.scene, ev.contacts)[0]
        out.append((MUJOCO_PANEL, render_array(ev.trial.q_final, it.condition.scene, side)))
    return out


def _has_display() -> bool:
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def view(
    run_dir: str | os.PathLike[str],
    *,
    test: str | None = None,
    trial: int,
    png: str | os.PathLike[str] | None = None,
) -> list[str]:
    """Show trial `trial` of a run (of its test log `test`, else training) in MuJoCo; with
    `png`, render it to that file. Returns the lines to print."""
    from ilgm.session.api import load_run
    from ilgm.session.replay import execute_row, select_trials

    run = load_run(run_dir)
    source, (row,) = select_trials(run, test=test, trial=trial)
    ev, cond = execute_row(run, row)
    where = f"{Path(run_dir).name}, {source} trial {trial}"
    from ilgm.viz.figures import grip_views

    # across the grip, as `ilgm show`'s grip panel: a fixed camera had the hand behind the
    # object (issue 24 j)
    side = grip_views(ev.trial, cond.scene, ev.contacts)[0]
    if png is not None:
        try:
            out = render_png(ev.trial.q_final, cond.scene, png, side)
        except RuntimeError as e:
            from ilgm.session.replay import replay
            from ilgm.viz.show import write_still

            items = replay(run_dir, test=test, trial=trial)
            out = write_still(items, png, views=("grip", "side"))  # the grip side first
            return [f"ilgm view: {e}; wrote the matplotlib rendering instead", f"wrote {out}"]
        return [f"wrote {out} ({where}, final posture, MuJoCo offscreen)"]
    if not _has_display():
        raise ValueError("no display for MuJoCo's viewer (DISPLAY unset): use --png FILE")
    import mujoco
    import mujoco.viewer

    m = _model_with_camera(cond.scene, ev.trial.q_final, side)
    d = mujoco.MjData(m)
    with mujoco.viewer.launch_passive(m, d) as v:
        v.cam.type = mujoco.mjtCamera.mjCAMERA_FIXED  # open on the grip side's camera
        v.cam.fixedcamid = m.camera("view").id
        while v.is_running():
            for q in ev.trial.path_q:  # the movement, then the final posture for 2 s
                _pose(m, d, q)
                v.sync()
                time.sleep(0.03)
                if not v.is_running():
                    break
            time.sleep(2.0)
    return [f"viewed {where}"]


__all__ = ["MUJOCO_PANEL", "grip_camera", "mujoco_panels", "render_array", "render_png", "view"]
