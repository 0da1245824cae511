"""The session's public functions: training, resuming, testing and reading runs.

Every function takes or makes a run folder (see ``ilgm.session.run_folder`` for its layout).
They live by concept: ``training`` (``train``, ``resume``), ``testing`` (``test`` and its
table by location), ``reading`` (``load_run``, ``summarize``) and ``run_setup`` (the folder's
name, the config resolved, the checks made before a loop runs); this module keeps their names
where callers import them.
"""

from __future__ import annotations

from ilgm.session.reading import (  # noqa: F401  (this module's old names)
    Run,
    RunInfo,
    load_run,
    summarize,
)
from ilgm.session.run_setup import (  # noqa: F401  (this module's old names)
    config_changes,
    default_run_dir,
    resolve_config,
)
from ilgm.session.testing import (  # noqa: F401  (this module's old names)
    DEFAULT_TEST_TRIALS,
    INITIAL_WEIGHTS,
    LOCATION_COLUMNS,
    TestSummary,
    location_rows,
    select_conditions,
    test,
)
from ilgm.session.training import (  # noqa: F401  (this module's old names)
    RUN_FORMAT,
    RunSummary,
    resume,
    train,
)

__all__ = [
    "Run",
    "RunInfo",
    "RunSummary",
    "TestSummary",
    "default_run_dir",
    "load_run",
    "resume",
    "summarize",
    "test",
    "train",
]
