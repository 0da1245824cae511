"""The training session (Appendix 1, DESIGN D8) and its run folder.

>>> from ilgm import session
>>> summary = session.train("se1a", "runs/se1a-seed7", trials=300, seed=7)  # doctest: +SKIP
>>> session.resume("runs/se1a-seed7")                                       # doctest: +SKIP
>>> session.test("runs/se1a-seed7", 64)                                     # doctest: +SKIP
>>> run = session.load_run("runs/se1a-seed7"); run.learner, run.log         # doctest: +SKIP
>>> print(session.summarize("runs/se1a-seed7"))                             # doctest: +SKIP

A run is a folder (``run_folder``): config.toml, run.json (seed, status), checkpoint.npz,
weights.npz and weights/ snapshots, log/ (Parquet parts), tests/. The loop (``TrainingLoop``)
is a resumable state machine; logging, checkpoints and progress are ``Callback`` objects.
"""

from ilgm.session.api import (
    Run,
    RunInfo,
    RunSummary,
    TestSummary,
    default_run_dir,
    load_run,
    resolve_config,
    resume,
    select_conditions,
    summarize,
    test,
    train,
)
from ilgm.session.callbacks import (
    CheckpointWriter,
    ProgressBar,
    SuccessCounter,
    TrialLogWriter,
    WeightSaver,
)
from ilgm.session.loop import STREAMS, Callback, TestLoop, TrainingLoop, make_streams
from ilgm.session.records import LOG_SCHEMA, TrialRecord
from ilgm.session.run_folder import SessionError, read_test_log, read_trial_log

__all__ = [
    "LOG_SCHEMA",
    "STREAMS",
    "Callback",
    "CheckpointWriter",
    "ProgressBar",
    "Run",
    "RunInfo",
    "RunSummary",
    "SessionError",
    "SuccessCounter",
    "TestLoop",
    "TestSummary",
    "TrainingLoop",
    "TrialLogWriter",
    "TrialRecord",
    "WeightSaver",
    "default_run_dir",
    "load_run",
    "make_streams",
    "read_test_log",
    "read_trial_log",
    "resolve_config",
    "resume",
    "select_conditions",
    "summarize",
    "test",
    "train",
]
