"""The run folder (DESIGN, "Beyond one machine": a run is a folder) and its files.

    RUN/
      run.json            what ran: experiment, seed, status, trials done, versions
      config.toml         the resolved config (SimulationConfig.to_toml); reads back equal
      checkpoint.npz      the latest checkpoint: loop state (JSON) + the learner's weights
      weights.npz         the final weights (Learner.load reads it), once the run is complete
      weights/trial-00004500.npz   snapshots every weightSave trials
      log/train-00000000-00004500.parquet   the trial log, one part per checkpoint interval
      tests/test-001.parquet (+ .json)      test sessions (phase "test")

      .lock               held (flock) by the one process writing the folder

The folder is a small transactional store (docs/decisions.md, "The run folder's
guarantees"):

- Every file is written under a temporary name unique to the writer (``NAME.PID-RANDOM.tmp``),
  flushed to disk (fsync) and renamed into place, and the rename itself made durable (fsync of
  the folder), so a reader (or a run killed mid-write) sees either the old file or the new
  one, never half of one.
- One writer at a time: ``RunLock`` takes an exclusive ``flock`` on ``.lock``; a second
  ``run --force``, ``resume`` or ``test`` of the folder is refused with the holder's PID.
- The checkpoint is committed after the log rows it covers are durable, so it never points
  past the log; ``validate_log`` checks the whole log before a resume trains a trial.
- Each weight snapshot ``weights/trial-N.npz`` has the loop's state beside it
  (``trial-N.json``), so a folder whose checkpoint or log tail is damaged restarts exactly
  from it (``ilgm resume --from-snapshot``).

The folder is split by concept: its names, atomic writes, lock and run.json in ``folder``;
the checkpoint, snapshots and their run stamps in ``npz_files``; the trial and test logs in
``log_files``. This module keeps every name where callers import it.
"""

from __future__ import annotations

from ilgm.session.folder import (  # noqa: F401  (this module's old names)
    CHECKPOINT,
    CHECKPOINT_FORMAT,
    CONFIG,
    LOCK,
    LOG_DIR,
    META,
    TESTS_DIR,
    TMP_SUFFIX,
    WEIGHTS,
    WEIGHTS_DIR,
    RunLock,
    SessionError,
    _tmp,
    check_run_folder,
    is_run_folder,
    is_unstarted,
    read_meta,
    remove_temporaries,
    save_npz_atomic,
    write_json_atomic,
    write_parquet_atomic,
    write_text_atomic,
)
from ilgm.session.log_files import (  # noqa: F401  (this module's old names)
    PHYSICS_SUFFIX,
    PROVENANCE_KEY,
    check_provenance,
    iter_log,
    latest_test,
    log_end,
    log_parts,
    part_path,
    partial_tests,
    read_part,
    read_test_log,
    read_trial_log,
    stamp_of,
    stamped,
    test_log_names,
    truncate_log,
    validate_log,
)
from ilgm.session.npz_files import (  # noqa: F401  (this module's old names)
    RunIdentity,
    check_npz_stamp,
    foreign_npz,
    load_checkpoint,
    load_snapshot,
    npz_stamp,
    run_identity,
    run_stamp,
    save_checkpoint,
    save_snapshot,
    snapshot_path,
    snapshots,
)

__all__ = [
    "CHECKPOINT",
    "CONFIG",
    "LOCK",
    "LOG_DIR",
    "META",
    "RunIdentity",
    "RunLock",
    "SessionError",
    "PHYSICS_SUFFIX",
    "TESTS_DIR",
    "WEIGHTS",
    "WEIGHTS_DIR",
    "is_run_folder",
    "is_unstarted",
    "latest_test",
    "partial_tests",
    "read_test_log",
    "read_trial_log",
]
