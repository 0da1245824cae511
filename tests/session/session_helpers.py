"""Small, fast sessions shared by the session tests (a uniquely named module: test folders
have no __init__.py, so a shared name such as conftest could clash).

SE3 with MAXREACH 2 and MAXROTATE 5 changes condition every 10 trials and reach every 5, so a
run of under 100 trials crosses every level of the loop; checkpoints every 17 trials fall
mid-reach. SE1a is the case without a Wrist Rotation layer.
"""

from __future__ import annotations

import numpy as np

from ilgm.config import load_config

SE3_SMALL = {"MAXREACH": 2, "MAXROTATE": 5, "weightSave": 30}
N_SE3 = 90
CKPT_SE3 = 17


def se3_config(trials: int = N_SE3, seed: int = 11):
    return load_config("se3b", {**SE3_SMALL, "MAXBABBLE": trials, "seed": seed})


def weights_of(run_dir) -> dict[str, np.ndarray]:
    with np.load(run_dir / "weights.npz") as f:
        return {k: f[k] for k in f.files}


def assert_same_weights(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> None:
    assert sorted(a) == sorted(b)
    for k in a:
        assert a[k].shape == b[k].shape
        assert np.array_equal(a[k], b[k]), k  # exact, not approximately
