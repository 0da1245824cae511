"""Does the lift test's rig run in MuJoCo XLA (MJX), and does it give the same verdicts?

    python studies/physics_gpu/check_mjx.py EXPORT.npz [BATCH] [RIGS] [POSTURES]

Run in an environment with `mujoco-mjx` and `jax` (not the package's: ilgm is not needed;
export.py wrote the rigs and starting states). For each rig: `mjx.put_model` (what MJX
refuses is printed), then the six-direction test of the exported postures as a batch (each
posture x each of +-x, +-y, +-z): the squeeze's settling with no load, then the object's
weight along the direction for `hold_s`; slip as the package measures it (the object's centre
in the hand's frame). The load is a force on the object's centre instead of gravity: every
body of the arm and hand is gravity-compensated, so the two are the same load. Prints the
verdicts kept against the package's (MuJoCo's C engine) and the time a batch step takes on
this machine's JAX device.
"""

import sys
import time

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
from mujoco import mjx

e = np.load(sys.argv[1], allow_pickle=True)
batch = int(sys.argv[2]) if len(sys.argv) > 2 else 64
n_rigs = int(sys.argv[3]) if len(sys.argv) > 3 else 3  # the rigs with the most postures
n_postures = int(sys.argv[4]) if len(sys.argv) > 4 else None  # the first of each rig's
UNIT = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)
print("jax", jax.__version__, jax.devices(), "mujoco", mujoco.__version__)


def six_directions(m, hand: int, obj: int, n_settle: int, n_hold: int, load_n: float):
    """The batched six-direction hold on MJX: (qpos, ctrl, unit) -> the object's slip."""
    m.opt.gravity[:] = 0.0  # the load is a force on the object (see the docstring)
    mx = mjx.put_model(m)
    nbody = m.nbody

    def in_hand(d):
        rot = d.xmat[hand]
        return rot.T @ (d.xpos[obj] - d.xpos[hand])

    def run(qpos, ctrl, unit):
        d = mjx.make_data(mx).replace(qpos=qpos, ctrl=ctrl)
        d = mjx.forward(mx, d)
        d = jax.lax.fori_loop(0, n_settle, lambda _, d: mjx.step(mx, d), d)
        start = in_hand(d)
        d = d.replace(xfrc_applied=jnp.zeros((nbody, 6)).at[obj, :3].set(load_n * unit))
        d = jax.lax.fori_loop(0, n_hold, lambda _, d: mjx.step(mx, d), d)
        return jnp.linalg.norm(in_hand(d) - start)

    return jax.jit(jax.vmap(run))


for k in np.argsort(-np.bincount(e["scene"]), kind="stable")[:n_rigs]:
    m = mujoco.MjModel.from_xml_string(str(e["xml"][k]))
    try:
        mjx.put_model(m)
    except Exception as exc:  # what MJX does not support, in its words
        print(f"rig {k}: mjx.put_model refused: {type(exc).__name__}: {exc}")
        continue
    print(f"rig {k}: accepted (nv {m.nv}, ngeom {m.ngeom})")
    idx = np.flatnonzero(e["scene"] == k)[:n_postures]
    hand, obj = m.body(str(e["hand_body"])).id, m.body("object").id
    dt = float(e["timestep_s"])
    n_settle, n_hold = int(round(float(e["settle_s"]) / dt)), int(round(float(e["hold_s"]) / dt))
    load = float(m.body_subtreemass[obj]) * float(e["gravity"])
    f = six_directions(m, hand, obj, n_settle, n_hold, load)
    qs, cs, us, who = [], [], [], []
    for i in idx:
        for j, u in enumerate(UNIT):
            qs.append(e["qpos"][i]), cs.append(e["ctrl"][i]), us.append(u), who.append((i, j))
    qs, cs, us = (np.array(x, dtype=np.float64) for x in (qs, cs, us))
    slips, t_run = np.zeros(len(who)), []
    for s in range(0, len(who), batch):
        sl = slice(s, s + batch)
        pad = batch - len(qs[sl])
        args = [np.concatenate([x[sl], np.repeat(x[sl][-1:], pad, 0)]) for x in (qs, cs, us)]
        t0 = time.perf_counter()
        out = np.asarray(f(*args))
        t_run.append(time.perf_counter() - t0)
        slips[sl] = out[: batch - pad]
        print(f"  batch {s // batch}: {t_run[-1]:.1f} s", flush=True)
    ref = np.array([e["slips"][i][j] for i, j in who])
    lim = float(e["max_slip_m"])
    grip = (slips.reshape(-1, 6) < lim).all(1)
    kept_dir = np.mean((slips < lim) == (ref < lim))
    kept_grip = np.mean(grip == e["grip"][idx])
    steps = (n_settle + n_hold) * batch
    t = np.median(t_run[1:]) if len(t_run) > 1 else t_run[0]
    c_grips = e["grip"][idx].sum()
    print(
        f"rig {k}: {len(idx)} postures; direction verdicts kept {100 * kept_dir:.1f}%, "
        f"grip verdicts kept {100 * kept_grip:.1f}% ({grip.sum()} grips, C {c_grips}); "
        f"a batch of {batch} holds {t:.2f} s ({1e6 * t / steps:.1f} us a world-step; "
        f"the first, compiling, {t_run[0]:.1f} s)"
    )
