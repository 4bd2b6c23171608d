"""An install without the CAD stack (`pip install fabkit-malleable`, no [print]), simulated on a full one.

On ``PYTHONPATH``, Python imports this file at start-up; it puts a finder first on
``sys.meta_path`` that refuses the CAD stack's packages, exactly as a missing package
does (``ModuleNotFoundError`` with its name). tests/conftest.py installs the same finder in the
test process when ``FABKIT_LIGHT=1`` and puts this folder on the ``PYTHONPATH`` of the commands the
tests start.
"""

from __future__ import annotations

import sys
from importlib.abc import MetaPathFinder

# the CAD stack (fabkit-malleable[print]): cadquery, lib3mf, trimesh and what they pull in. The other
# extras (reconfig, control) stay: the light run is the install without the CAD stack.
EXTRA_OF = {
    "cadquery": "print",
    "OCP": "print",
    "casadi": "print",
    "nlopt": "print",
    "lib3mf": "print",
    "trimesh": "print",
}


class LightInstall(MetaPathFinder):
    """Refuse every module of the CAD stack, as if it were not installed."""

    def find_spec(self, fullname, path=None, target=None):  # type: ignore[no-untyped-def]
        top = fullname.partition(".")[0]
        if top in EXTRA_OF:
            raise ModuleNotFoundError(
                f"No module named {fullname!r} "
                f"(light install: pip install 'fabkit-malleable[{EXTRA_OF[top]}]')",
                name=fullname,
            )
        return None


def install() -> None:
    if not any(isinstance(f, LightInstall) for f in sys.meta_path):
        sys.meta_path.insert(0, LightInstall())


install()
