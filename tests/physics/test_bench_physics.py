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
