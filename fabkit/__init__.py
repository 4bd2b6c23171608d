"""fabkit: design, fabrication files and kinematics for layer-jammed malleable robot links.

The public surface a script uses (:mod:`fabkit.api`): load a design, check it, build its bundle,
load a robot; every failure is a :class:`FabkitError`. Heavy libraries (cadquery, reportlab,
ezdxf, trimesh) are imported only by the steps and exporters that need them.
"""

from fabkit.version import __version__
from fabkit.errors import BuildError, BundleError, FabkitError, InputError, ParameterError
from fabkit.params import LinkDesign, design_from_dict, load_design, load_preset, preset_names
from fabkit.checks import Report, check_design
from fabkit.derived import Derived, derive

__all__ = ["BuildError", "BundleError", "Derived", "FabkitError", "InputError", "LinkDesign",
           "ParameterError", "Report", "__version__", "check_design", "derive", "design_from_dict",
           "load_design", "load_preset", "preset_names"]
