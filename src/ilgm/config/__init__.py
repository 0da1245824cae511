"""Simulation configuration: the paper's resource files (Appendix 3) and their TOML form.

>>> from ilgm.config import load_config
>>> cfg = load_config("se1a")               # a shipped experiment
>>> cfg.rot_shape is None, cfg.autoPalm       # SE1a: no Wrist Rotation layer
(True, True)
>>> load_config("se2", {"table": "above"}).table
'above'
"""

from ilgm.config.errors import ConfigError
from ilgm.config.loader import (
    SUBEXPERIMENTS,
    list_shipped,
    load_config,
    parse_set_options,
    shipped_path,
)
from ilgm.config.model import SimulationConfig, spherical_to_offset
from ilgm.config.schema import (
    AFFORDANCES,
    DEFAULT_OBJECT_SIZE,
    NA,
    OBJECT_TYPES,
    REACH_TARGETS,
    TABLE_MODES,
    TAGS,
    Tag,
    tag_names,
)

__all__ = [
    "AFFORDANCES",
    "DEFAULT_OBJECT_SIZE",
    "NA",
    "OBJECT_TYPES",
    "REACH_TARGETS",
    "SUBEXPERIMENTS",
    "TABLE_MODES",
    "TAGS",
    "ConfigError",
    "SimulationConfig",
    "Tag",
    "list_shipped",
    "load_config",
    "parse_set_options",
    "shipped_path",
    "spherical_to_offset",
    "tag_names",
]
