"""Does it learn (STYLE 8): on the SE1a scene, the test-mode success rate after a short
training (the paper's own budget, MAXBABBLE 1000) is at least twice the success rate of
untrained uniform babbling, for several seeds."""

import pytest

from ilgm.config import load_config
from ilgm.experiments.conditions import make_learner
from ilgm.session import test as test_run
from ilgm.session import train
from ilgm.session.api import select_conditions
from ilgm.session.callbacks import SuccessCounter
from ilgm.session.loop import TestLoop

N_TEST = 150


def babbling_success(config, seed: int) -> float:
    """Testing mode on an untrained learner: its distributions are uniform, so every plan is a
    uniform draw (babbling)."""
    counter = SuccessCounter()
    loop = TestLoop(config, make_learner(config), select_conditions(config, None), N_TEST, seed)
    loop.run([counter])
    return counter.successes / counter.trials


@pytest.mark.parametrize("seed", [0, 1])
def test_se1a_learning_beats_babbling(tmp_path, seed):
    config = load_config("se1a", {"seed": seed})
    base = babbling_success(config, seed + 100)
    train(config, tmp_path / "run", progress=False)
    summary = test_run(tmp_path / "run", N_TEST)
    learned = summary.successes / summary.trials
    assert learned >= min(2.0 * base, 0.9), (seed, base, learned)
    assert learned > base
