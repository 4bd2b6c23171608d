"""Drawing2D -> DXF bytes (ezdxf): R2000, millimetres, one layer per purpose, closed LWPOLYLINEs
with true arcs (bulges), CIRCLEs for holes. Provenance as XDATA (application FABKIT) on the
reference line, since R2000 has no custom header properties. Fixed metadata (creation time, GUIDs)
so that the same parameters give the same bytes."""

from __future__ import annotations

import io

from fabkit.generators.drawing import (
    GUIDE_LAYERS,
    LAYERS,
    REFERENCE,
    Circle,
    Drawing2D,
    Line,
    Polyline,
    Text,
)

APPID = "FABKIT"


def dxf_bytes(drawing: Drawing2D) -> bytes:
    import ezdxf

    previous = ezdxf.options.write_fixed_meta_data_for_testing
    ezdxf.options.write_fixed_meta_data_for_testing = True  # fixed dates, GUIDs, ezdxf marker
    try:
        return _dxf_bytes(drawing)
    finally:
        ezdxf.options.write_fixed_meta_data_for_testing = previous


def _dxf_bytes(drawing: Drawing2D) -> bytes:
    import ezdxf
    from ezdxf import units
    from ezdxf.enums import TextEntityAlignment

    doc = ezdxf.new("R2000", setup=False)
    doc.units = units.MM
    doc.header["$MEASUREMENT"] = 1
    doc.header["$EXTMIN"] = (0.0, 0.0, 0.0)
    doc.header["$EXTMAX"] = (drawing.width, drawing.height, 0.0)
    doc.appids.add(APPID)
    provenance = [(1000, f"{k}={v}") for k, v in sorted(drawing.metadata.items())]
    used = {e.layer for e in drawing.entities}
    for layer in (*LAYERS, *(g for g in GUIDE_LAYERS if g in used)):
        doc.layers.add(layer.name, color=layer.colour)
    msp = doc.modelspace()
    for e in drawing.entities:
        attribs = {"layer": e.layer.name}
        if isinstance(e, Polyline):
            msp.add_lwpolyline(list(e.vertices), format="xyb", close=e.closed, dxfattribs=attribs)
        elif isinstance(e, Circle):
            msp.add_circle(e.centre, e.radius, dxfattribs=attribs)
        elif isinstance(e, Line):
            line = msp.add_line(e.start, e.end, dxfattribs=attribs)
            if e.layer == REFERENCE and provenance:
                line.set_xdata(APPID, provenance)
        elif isinstance(e, Text):
            align = TextEntityAlignment.MIDDLE_CENTER if e.centred else TextEntityAlignment.LEFT
            msp.add_text(e.text, height=e.height, rotation=e.rotation,
                         dxfattribs=attribs).set_placement(e.position, align=align)
    stream = io.StringIO()
    doc.write(stream)
    return stream.getvalue().encode("utf-8")
