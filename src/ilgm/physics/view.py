"""`ilgm view`: a logged trial in MuJoCo, interactively or as a rendered image.

Interactive (`mujoco.viewer`, a desktop): the movement replayed posture by posture, then held
at the final posture. Headless (`--png`): the final posture rendered by MuJoCo's offscreen
renderer; it needs a headless OpenGL: EGL (set by ilgm.physics where there is no display)
or the one MUJOCO_GL names (osmesa). Where it cannot be had, the matplotlib rendering of
`ilgm show` is written instead, and the message says why.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import numpy as np

from ilgm.physics.units import to_m

WIDTH, HEIGHT = 1280, 960


def _camera_xml(center_m: np.ndarray) -> str:
    """A camera in front of and above the object, looking at it with y up on screen."""
    eye = center_m + np.array([0.08, 0.06, 0.20])
    f = (center_m - eye) / np.linalg.norm(center_m - eye)
    z = -f
    x = np.cross([0.0, 1.0, 0.0], z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    v = " ".join(repr(float(a)) for a in (*x, *y))
    e = " ".join(repr(float(a)) for a in eye)
    return f'    <camera name="view" pos="{e}" xyaxes="{v}" fovy="45"/>\n'


def _model_with_camera(scene):
    import mujoco

    from ilgm.physics.mjcf import scene_mjcf

    xml = scene_mjcf(scene)
    cam = _camera_xml(to_m(np.asarray(scene.center)))
    xml = xml.replace("  </worldbody>", cam + "  </worldbody>", 1)
    return mujoco.MjModel.from_xml_string(xml)


def _pose(model, data, q: np.ndarray) -> None:
    import mujoco

    from ilgm.body.arm_hand import JOINT_NAMES

    for name, angle in zip(JOINT_NAMES, q, strict=True):
        data.qpos[model.jnt_qposadr[model.joint(name).id]] = angle
    mujoco.mj_kinematics(model, data)
    mujoco.mj_camlight(model, data)  # the camera follows its target (kinematics alone leaves it)


def render_png(q: np.ndarray, scene, path: str | os.PathLike[str]) -> Path:
    """The posture `q` with the scene's object and table, rendered offscreen to a PNG.
    Raises RuntimeError naming the OpenGL backend (MUJOCO_GL) when it does not work."""
    # MuJoCo reads MUJOCO_GL once, when it is first imported (ilgm.physics sets egl where
    # there is no display): one backend a process, so one try
    if "mujoco" not in sys.modules:
        os.environ.setdefault("MUJOCO_GL", "egl")
    gl = os.environ.get("MUJOCO_GL", "glfw")
    try:
        import mujoco
        from PIL import Image

        m = _model_with_camera(scene)
        d = mujoco.MjData(m)
        _pose(m, d, q)
        with mujoco.Renderer(m, HEIGHT, WIDTH) as r:
            r.update_scene(d, camera="view")
            pixels = r.render()
    except Exception as e:  # noqa: BLE001 - any GL failure: say which; the caller falls back
        first = str(e).splitlines()[0] if str(e) else type(e).__name__
        raise RuntimeError(
            f"no headless OpenGL for MuJoCo's renderer (MUJOCO_GL={gl}: {first}; "
            "MUJOCO_GL=osmesa with OSMesa installed is the other way)"
        ) from e
    out = Path(path)
    Image.fromarray(pixels).save(out)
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
    if png is not None:
        try:
            out = render_png(ev.trial.q_final, cond.scene, png)
        except RuntimeError as e:
            from ilgm.session.replay import replay
            from ilgm.viz.show import write_still

            items = replay(run_dir, test=test, trial=trial)
            out = write_still(items, png)
            return [f"ilgm view: {e}; wrote the matplotlib rendering instead", f"wrote {out}"]
        return [f"wrote {out} ({where}, final posture, MuJoCo offscreen)"]
    if not _has_display():
        raise ValueError("no display for MuJoCo's viewer (DISPLAY unset): use --png FILE")
    import mujoco
    import mujoco.viewer

    m = _model_with_camera(cond.scene)
    d = mujoco.MjData(m)
    with mujoco.viewer.launch_passive(m, d) as v:
        while v.is_running():
            for q in ev.trial.path_q:  # the movement, then the final posture for 2 s
                _pose(m, d, q)
                v.sync()
                time.sleep(0.03)
                if not v.is_running():
                    break
            time.sleep(2.0)
    return [f"viewed {where}"]


__all__ = ["render_png", "view"]
