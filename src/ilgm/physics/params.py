"""The old name of ``ilgm.physics_engine.params`` (issue 24: the engine below the trial, the
commands here above the session): the same module object, so that its names, private ones
included, and any attribute set on it are shared."""

import sys

from ilgm.physics_engine import params as _engine

sys.modules[__name__] = _engine
