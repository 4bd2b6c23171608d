"""fabkit: design, fabrication files and kinematics for layer-jammed malleable robot links."""

__version__ = "0.1.0"
