"""A sweep then a joblib run in one process (issue 25, found with the signal tests): the
sweep's loky pool, one a process and left up, was reused by joblib's Parallel (as a
reproduction's runs use it), which expects its own kind of executor: "AttributeError:
'_ReusablePoolExecutor' object has no attribute '_temp_folder_manager'". Now the sweep shuts
its pool down when it is done, and joblib makes its own."""

from __future__ import annotations

from pathlib import Path

from joblib import Parallel, delayed

from ilgm.sweep.runner import run_sweep


def test_a_joblib_run_after_a_sweep_in_the_same_process(tmp_path: Path):
    result = run_sweep(
        "se1a", [0, 1], {}, trials=12, test_trials=2, out=tmp_path / "s", jobs=2, progress=False
    )
    assert result.complete
    # what reproduce.runner._parallel does with --jobs 2
    par = Parallel(n_jobs=2, return_as="generator_unordered", batch_size=1)
    assert sorted(par(delayed(abs)(i) for i in (-1, -2, -3))) == [1, 2, 3]
    again = run_sweep(  # and a sweep after joblib's pool: still fine
        "se1a", [2, 3], {}, trials=12, test_trials=2, out=tmp_path / "t", jobs=2, progress=False
    )
    assert again.complete
