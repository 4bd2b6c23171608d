"""What a user may ask for: the parameter model, units, presets and loading."""

from fabkit.params.load import (
    DEFAULT_PRESET,
    ParameterError,
    design_from_dict,
    load_design,
    load_preset,
    preset_names,
)
from fabkit.params.model import LinkDesign

__all__ = ["DEFAULT_PRESET", "LinkDesign", "ParameterError", "design_from_dict", "load_design",
           "load_preset", "preset_names"]
