"""Exporters: one artefact in, bytes out, never the build's context.

:data:`EXPORTERS` maps (artefact kind, format) to the function that writes it; :func:`export`
dispatches. A new format is one module and one line here. Heavy libraries are imported inside each
exporter function, so this table costs nothing to import.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from fabkit.exporters import dxf, pdf, plot, svg, table
from fabkit.generators.bom import BomRow
from fabkit.generators.document import Document
from fabkit.generators.drawing import Drawing2D
from fabkit.generators.mesh import Lines3D, Scene

EXPORTERS: dict[tuple[type, str], Callable[[Any], bytes]] = {
    (Drawing2D, "dxf"): dxf.dxf_bytes,
    (Drawing2D, "svg"): svg.svg_bytes,
    (Drawing2D, "png"): plot.drawing_png,
    (Scene, "png"): plot.scene_png,
    (Lines3D, "png"): plot.lines_png,
    (Document, "pdf"): pdf.document_pdf,
    (BomRow, "csv"): table.bom_csv,
}


def export(artefact: Any, fmt: str) -> bytes:
    """``artefact`` as the bytes of a ``fmt`` file (a list of rows is exported by its row type)."""
    kind = type(artefact[0]) if isinstance(artefact, list) and artefact else type(artefact)
    for cls in kind.__mro__:
        if (cls, fmt) in EXPORTERS:
            return EXPORTERS[(cls, fmt)](artefact)
    known = sorted(f for k, f in EXPORTERS if issubclass(kind, k))
    raise KeyError(f"no {fmt} exporter for {kind.__name__} (it exports to {', '.join(known)})")


__all__ = ["EXPORTERS", "export"]
