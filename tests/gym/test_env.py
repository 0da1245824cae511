"""The Gymnasium environments: API conformance (check_env) for every registered id, seeding,
the action's scaling over the layers' ranges, and the vector form against Gymnasium's own."""

from __future__ import annotations

import re

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from ilgm.experiments.conditions import make_learner
from ilgm.gym import ACTION_NAMES, ENV_IDS, GraspEnv, GraspVectorEnv, PlanScale  # registers


@pytest.mark.parametrize("env_id", sorted(ENV_IDS.values()))
def test_check_env_passes(env_id):
    env = gymnasium.make(env_id)
    check_env(env.unwrapped)
    assert env.action_space.shape == (len(ACTION_NAMES),)
    env.close()


@pytest.mark.parametrize("experiment", sorted(ENV_IDS))
def test_same_seed_same_episode(experiment):
    """A seed fixes the condition and, with the action, the whole trial: every info entry."""
    runs = []
    for _ in range(2):
        env = gymnasium.make(ENV_IDS[experiment])
        env.action_space.seed(11)
        out = []
        obs, info = env.reset(seed=5)
        for _ in range(4):
            a = env.action_space.sample()
            obs2, r, term, trunc, step_info = env.step(a)
            out.append((obs.tobytes(), info["condition"], a.tobytes(), r, term, trunc, step_info))
            obs, info = env.reset()
        runs.append(out)
    assert runs[0] == runs[1]
    assert all(t[4] and not t[5] for t in runs[0])  # one trial, one episode


def test_seeds_draw_different_conditions():
    env = GraspEnv("se4")
    seen = {env.reset(seed=s)[1]["condition"] for s in range(30)}
    assert len(seen) > 10  # 100 grid nodes drawn uniformly


def test_reward_and_info_are_the_trials():
    """The reward is eq. 5's rs of the package's one trial; info holds E_min's terms."""
    from ilgm.trial import run_trial

    env = GraspEnv("se2a")
    env.reset(seed=0)
    rng = np.random.default_rng(3)
    for _ in range(30):
        env.reset()
        a = rng.uniform(-1, 1, 7).astype(np.float32)
        _, r, _, _, info = env.step(a)
        cond = env.conditions[info["condition"]]
        ev = run_trial(
            env.plan(a), cond.scene, reach_target=env.config.Reach2Target,
            params=env._params, settings=env._settings, start_arm_deg=cond.start_arm_deg,
        )  # fmt: skip
        assert r == ev.reward == info["rs"]
        assert info["success"] == (r > 0) == ev.success
        assert info["grasp_class"] == ev.grasp_class
        if info["n_contacts"] >= 2:
            terms = info["E_force"] + info["E_torque"] + info["E_slip"]
            assert info["E_min"] == pytest.approx(terms, rel=1e-9)
        else:
            assert info["E_min"] == np.inf and info["E_force"] is None
            assert r == env.config.negReinforcement


def test_action_spans_the_layers_ranges():
    """-1 and 1 are the ends of each layer's preferred values; a one-unit dimension is fixed."""
    env = GraspEnv("se3")
    s = env.plan_scale
    lo = env.plan(-np.ones(7))
    hi = env.plan(np.ones(7))
    assert (lo.v, hi.v) == (0.0, 1.0)
    assert (lo.h[0], hi.h[0]) == (-180.0, 180.0)  # circular azimuth, the whole circle
    assert (lo.h[1], hi.h[1]) == (-90.0, 90.0)
    assert lo.h[2] < hi.h[2]  # SE3 has five radius units
    assert (lo.r[0], hi.r[0]) == (-180.0, 80.0)  # bank over the wrist's limits
    assert lo.r[2] == hi.r[2] == 0.0  # SE3's one heading unit
    assert not s.free[6] and s.free[:6].all()


def test_plan_to_action_round_trip():
    """A learner's plan, as an action, gives back the same motor plan."""
    env = GraspEnv("se1b")
    learner = make_learner(env.config)
    scale = PlanScale.from_learner(learner)
    rng = np.random.default_rng(0)
    for _ in range(20):
        plan = learner.plan(np.ones(1), rng)
        back = env.plan(scale.to_action(plan))
        assert back.v == pytest.approx(plan.v, abs=1e-9)
        assert np.allclose(back.r, plan.r, atol=1e-9)
        d = (back.h[0] - plan.h[0] + 180.0) % 360.0 - 180.0
        assert abs(d) < 1e-9 and np.allclose(back.h[1:], plan.h[1:], atol=1e-9)


@pytest.mark.parametrize(
    "action, words",
    [(np.zeros(6), "shape"), (np.array([0, 0, 1.5, 0, 0, 0, 0]), "action[2] (elevation) = 1.5"),
     (np.array([np.nan, 0, 0, 0, 0, 0, 0]), "action[0] (enclosure) = nan")],
)  # fmt: skip
def test_bad_actions_are_named(action, words):
    env = GraspEnv("se2a")
    env.reset(seed=0)
    with pytest.raises(ValueError, match=re.escape(words)):
        env.step(action)


def test_bad_experiment_and_condition_are_named():
    with pytest.raises(ValueError, match="unknown experiment 'se9'"):
        GraspEnv("se9")
    env = GraspEnv("se3")
    with pytest.raises(ValueError, match="condition = 3 is not one of 0..2"):
        env.reset(options={"condition": 3})
    with pytest.raises(RuntimeError, match="reset"):
        GraspEnv("se2a").step(np.zeros(7))


def test_profile_original_changes_the_task():
    paper, original = GraspEnv("se2a"), GraspEnv("se2a", profile="original")
    assert original.config.profile == "original"
    # the simulator's Hand Position ranges (hpRanges = simulator): azimuth -30..90
    assert original.plan_scale.lo[1] == -30.0 and paper.plan_scale.lo[1] == -180.0


def test_vector_env_equals_sync_vector_of_envs():
    """make_vec's vector entry point gives the episodes of SyncVectorEnv over GraspEnv (same
    seeds, SAME_STEP autoreset)."""
    n = 4
    fast = gymnasium.make_vec("ilgm/SE3-v0", n, vectorization_mode="vector_entry_point")
    assert isinstance(fast, GraspVectorEnv)
    slow = gymnasium.vector.SyncVectorEnv(
        [lambda: GraspEnv("se3") for _ in range(n)],
        autoreset_mode=gymnasium.vector.AutoresetMode.SAME_STEP,
    )
    o1, _ = fast.reset(seed=9)
    o2, _ = slow.reset(seed=9)
    assert np.array_equal(o1, o2)
    rng = np.random.default_rng(1)
    for _ in range(3):
        a = rng.uniform(-1, 1, (n, 7)).astype(np.float32)
        o1, r1, t1, _, i1 = fast.step(a)
        o2, r2, t2, _, i2 = slow.step(a)
        assert np.array_equal(o1, o2) and np.array_equal(r1, r2) and t1.all() and t2.all()
        assert np.array_equal(i1["success"], i2["final_info"]["success"].astype(bool))
        assert np.array_equal(i1["final_obs"], np.stack(i2["final_obs"]))
    fast.close()
    slow.close()
