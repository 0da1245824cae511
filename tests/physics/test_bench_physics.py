"""`ilgm bench`'s physics row (issue 23): SE4 under the mujoco profile, timed."""

from __future__ import annotations

from ilgm.bench import bench_physics


def test_the_physics_row_times_learning_trials_and_lift_tests():
    import ilgm.physics.lift as lift

    before = lift.lift_test
    r = bench_physics(60)
    assert lift.lift_test is before  # the timer is taken out again
    assert r["trials"] == 60 and r["trials_per_s"] > 0
    assert 0 < r["lift_tests"] < 60  # the necessary condition skips most trials
    assert r["ms_per_lift_test"] > 0
    assert abs(r["se4_training_s"] - 10_000 * r["us_per_trial"] / 1e6) < 1e-6


def test_the_physics_row_gives_the_lift_test_in_kinematic_trials(monkeypatch):
    import ilgm.bench as bench

    fake = {"us_per_trial": 40.0, "trials_per_s": 25_000.0}
    monkeypatch.setattr(bench, "bench_scene", lambda name, trials=0: fake)
    monkeypatch.setattr(bench, "bench_stability", lambda: {})
    r = bench.run_bench(scenes=[], trials=60, compile=False)["physics"]
    assert r["kinematic_us_per_trial"] == 40.0
    assert abs(r["lift_test_over_trial"] - 1e3 * r["ms_per_lift_test"] / 40.0) < 1e-9
