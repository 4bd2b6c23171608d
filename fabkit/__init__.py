"""fabkit: design, fabrication files and kinematics for layer-jammed malleable robot links.

The public surface a script uses (:mod:`fabkit.api`): load a design, check it, build its bundle,
load a robot; every failure is a :class:`FabkitError`. Nothing is imported until it is first
used (``import fabkit`` costs nothing, so the command line can take Ctrl-C from its first
moment), and heavy libraries (cadquery, reportlab, ezdxf, trimesh) are imported only by the steps
and exporters that need them.
"""

from fabkit.version import __version__

TYPE_CHECKING = False  # not typing's: importing typing would be this module's only cost

if TYPE_CHECKING:
    from fabkit.api import build_bundle, link_geometry, load_robot
    from fabkit.checks import Report, check_design
    from fabkit.derived import Derived, derive
    from fabkit.errors import BuildError, BundleError, FabkitError, InputError, ParameterError
    from fabkit.params import LinkDesign, design_from_dict, load_design, load_preset, preset_names

_HOME = {
    "BuildError": "fabkit.errors",
    "BundleError": "fabkit.errors",
    "FabkitError": "fabkit.errors",
    "InputError": "fabkit.errors",
    "ParameterError": "fabkit.errors",
    "Derived": "fabkit.derived",
    "derive": "fabkit.derived",
    "LinkDesign": "fabkit.params",
    "design_from_dict": "fabkit.params",
    "load_design": "fabkit.params",
    "load_preset": "fabkit.params",
    "preset_names": "fabkit.params",
    "Report": "fabkit.checks",
    "check_design": "fabkit.checks",
    "build_bundle": "fabkit.api",
    "link_geometry": "fabkit.api",
    "load_robot": "fabkit.api",
}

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


def __getattr__(name: str) -> object:  # PEP 562: the public names, imported when first used
    if name in _HOME:
        import importlib

        value = getattr(importlib.import_module(_HOME[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'fabkit' has no attribute {name!r}")


def __dir__() -> list[str]:
    return __all__
