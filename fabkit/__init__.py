"""fabkit: design, fabrication files and kinematics for layer-jammed malleable robot links.

The public surface a script uses (:mod:`fabkit.api`): load a design, check it, build its bundle,
load a robot; every failure is a :class:`FabkitError`. Heavy libraries (cadquery, reportlab,
ezdxf, trimesh) are imported only by the steps and exporters that need them.
"""

from fabkit.checks import Report, check_design
from fabkit.derived import Derived, derive
from fabkit.errors import BuildError, BundleError, FabkitError, InputError, ParameterError
from fabkit.params import LinkDesign, design_from_dict, load_design, load_preset, preset_names
from fabkit.version import __version__

# fabkit.api imports the kinematics (numpy): loaded when a script first asks for one of these
_API = ("build_bundle", "link_geometry", "load_robot")

__all__ = [
    "BuildError",
    "BundleError",
    "Derived",
    "FabkitError",
    "InputError",
    "LinkDesign",
    "ParameterError",
    "Report",
    "__version__",
    "build_bundle",
    "check_design",
    "derive",
    "design_from_dict",
    "link_geometry",
    "load_design",
    "load_preset",
    "load_robot",
    "preset_names",
]


def __getattr__(name: str) -> object:
    if name in _API:
        from fabkit import api

        return getattr(api, name)
    raise AttributeError(f"module 'fabkit' has no attribute {name!r}")
