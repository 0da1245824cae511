"""Simulation configuration: the paper's resource files (Appendix 3) and their TOML form.

>>> from ilgm.config import load_config
>>> cfg = load_config("se1a")               # a shipped experiment
>>> cfg.rot_shape is None, cfg.autoPalm       # SE1a: no Wrist Rotation layer
(True, True)
>>> load_config("se2", {"table": "above"}).table
'above'
"""

from ilgm._lazy import lazy_attributes

# The names load on first use (PEP 562), so that the CLI's parsers can read the profiles
# (ilgm.config.profiles) without the schema's imports (numpy).
_WHERE = {
    "ConfigError": "errors",
    "SUBEXPERIMENTS": "loader",
    "list_shipped": "loader",
    "load_config": "loader",
    "parse_set_options": "loader",
    "shipped_path": "loader",
    "SimulationConfig": "model",
    "spherical_to_offset": "model",
    "AFFORDANCES": "schema",
    "DEFAULT_OBJECT_SIZE": "schema",
    "NA": "schema",
    "OBJECT_TYPES": "schema",
    "REACH_TARGETS": "schema",
    "TABLE_MODES": "schema",
    "TAGS": "schema",
    "Tag": "schema",
    "tag_names": "schema",
    "DEFAULT_PROFILE": "profiles",
    "PROFILES": "profiles",
    "profile_overrides": "profiles",
}

__all__ = sorted(_WHERE)
__getattr__ = lazy_attributes(__name__, _WHERE)
