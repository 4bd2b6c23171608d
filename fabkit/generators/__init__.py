"""Generators: a design and its derived quantities in, neutral artefacts out (drawings, solids,
meshes, scenes, documents, tables); nothing here writes a file or produces bytes.

Names are imported on first use: the printed parts (:func:`printable_parts`, :func:`spine_assembly`)
need the CAD stack (``fabkit-malleable[print]``), the others do not. The print report is
:func:`fabkit.generators.print_report.print_report` (the function shares its module's name).
"""

from __future__ import annotations

import importlib
from typing import Any

_WHERE = {
    "BomRow": "bom",
    "bill_of_materials": "bom",
    "Document": "document",
    "Figure": "document",
    "Heading": "document",
    "Paragraph": "document",
    "Table": "document",
    "Drawing2D": "drawing",
    "Layer": "drawing",
    "assembly_guide": "guide",
    "PlacedPiece": "laser",
    "flap_sheets": "laser",
    "membrane_sheets": "laser",
    "passive_sheets": "laser",
    "place_pieces": "laser",
    "Lines3D": "mesh",
    "Mesh": "mesh",
    "Scene": "mesh",
    "weld": "mesh",
    "Assembly": "parts",
    "Part": "parts",
    "printable_parts": "parts",
    "spine_assembly": "parts",
    "PrintProject": "prints",
    "SewingGuide": "sewing",
    "sewing_guide": "sewing",
    "SolidModel": "solids",
}

__all__ = sorted(_WHERE)


def __getattr__(name: str) -> Any:
    if name in _WHERE:
        return getattr(importlib.import_module(f"fabkit.generators.{_WHERE[name]}"), name)
    raise AttributeError(f"module 'fabkit.generators' has no attribute {name!r}")


def __dir__() -> list[str]:
    return __all__
