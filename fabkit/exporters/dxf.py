"""Drawing2D -> DXF bytes (ezdxf): R2000, millimetres, one layer per purpose, closed LWPOLYLINEs
with true arcs (bulges), CIRCLEs for holes; provenance in header custom variables. Fixed metadata
(creation time, GUIDs) so that the same parameters give the same bytes."""

from __future__ import annotations

import io

from fabkit.generators.drawing import LAYERS, Circle, Drawing2D, Line, Polyline, Text


def dxf_bytes(drawing: Drawing2D) -> bytes:
    import ezdxf
    from ezdxf import units
    from ezdxf.enums import TextEntityAlignment

    doc = ezdxf.new("R2000", setup=False)
    doc.units = units.MM
    doc.header["$MEASUREMENT"] = 1
    doc.header["$EXTMIN"] = (0.0, 0.0, 0.0)
    doc.header["$EXTMAX"] = (drawing.width, drawing.height, 0.0)
    for key, value in sorted(drawing.metadata.items()):
        doc.header.custom_vars.append(key, value)
    for layer in LAYERS:
        doc.layers.add(layer.name, color=layer.colour)
    msp = doc.modelspace()
    for e in drawing.entities:
        attribs = {"layer": e.layer.name}
        if isinstance(e, Polyline):
            msp.add_lwpolyline(list(e.vertices), format="xyb", close=e.closed, dxfattribs=attribs)
        elif isinstance(e, Circle):
            msp.add_circle(e.centre, e.radius, dxfattribs=attribs)
        elif isinstance(e, Line):
            msp.add_line(e.start, e.end, dxfattribs=attribs)
        elif isinstance(e, Text):
            align = TextEntityAlignment.MIDDLE_CENTER if e.centred else TextEntityAlignment.LEFT
            msp.add_text(e.text, height=e.height, rotation=e.rotation,
                         dxfattribs=attribs).set_placement(e.position, align=align)
    previous = ezdxf.options.write_fixed_meta_data_for_testing
    ezdxf.options.write_fixed_meta_data_for_testing = True
    try:
        stream = io.StringIO()
        doc.write(stream)
    finally:
        ezdxf.options.write_fixed_meta_data_for_testing = previous
    return stream.getvalue().encode("utf-8")
