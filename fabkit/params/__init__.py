"""What a user may ask for: the parameter models (:class:`LinkDesign`, the continuum robot's
:class:`ContinuumDesign`), units, presets, loading, and
the model as documents (a commented parameter file, the JSON schema). Every problem with a file is a
:class:`ParameterError` naming the field, the value, the limit and the unit."""

from __future__ import annotations

import importlib
from typing import Any

from fabkit.params.continuum import ContinuumDesign
from fabkit.params.load import (
    DEFAULT_PRESET,
    DEFAULT_PRESETS,
    MODELS,
    ParameterError,
    design_from_dict,
    load_any_design,
    load_design,
    load_preset,
    load_spec,
    preset_kind,
    preset_names,
    read_toml,
)
from fabkit.params.model import LinkDesign, Unit
from fabkit.params.units import UnitError, parse_quantity

# imported on first use: tomlkit (documents) is not needed to load and check a design
_LAZY = {
    "json_schema": "fabkit.params.document",
    "parameter_file": "fabkit.params.document",
    "RobotFile": "fabkit.params.robot",
}

__all__ = [
    "DEFAULT_PRESET",
    "DEFAULT_PRESETS",
    "MODELS",
    "ContinuumDesign",
    "LinkDesign",
    "ParameterError",
    "RobotFile",
    "Unit",
    "UnitError",
    "design_from_dict",
    "json_schema",
    "load_any_design",
    "load_design",
    "load_preset",
    "load_spec",
    "parameter_file",
    "parse_quantity",
    "preset_kind",
    "preset_names",
    "read_toml",
]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'fabkit.params' has no attribute {name!r}")
