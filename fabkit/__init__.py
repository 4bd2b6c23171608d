"""fabkit: design, fabrication files and kinematics for layer-jammed malleable robot links.

The light public API is importable from here; heavy libraries (cadquery, reportlab, ezdxf,
trimesh) are imported only by the exporters that need them.
"""

__version__ = "0.1.0"

from fabkit.checks.report import Report, check_design  # noqa: E402
from fabkit.derived import Derived, derive  # noqa: E402
from fabkit.params import (  # noqa: E402
    LinkDesign,
    ParameterError,
    design_from_dict,
    load_design,
    load_preset,
    preset_names,
)

__all__ = ["Derived", "LinkDesign", "ParameterError", "Report", "__version__", "check_design",
           "derive", "design_from_dict", "load_design", "load_preset", "preset_names"]
