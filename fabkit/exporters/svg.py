"""Drawing2D -> SVG bytes: width and height in mm, a mm viewBox with y up (flipped group), true arcs
(SVG "A" commands), one group per layer in cut order (marks, holes and slots, outer contours),
provenance in <metadata>. Deterministic. Labels on the laser layers are single-stroke vector
paths (no <text>, which laser software drops or substitutes); printed guides keep <text>."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

from fabkit.generators.drawing import (
    CUT_ORDER,
    GUIDE_LAYERS,
    LAYERS,
    Circle,
    Drawing2D,
    Line,
    Polyline,
    Text,
)
from fabkit.geometry.strokefont import text_strokes

SVG_NS = "http://www.w3.org/2000/svg"


def _num(x: float) -> str:
    text = f"{x:.4f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def path_data(vertices, closed: bool = True) -> str:
    """SVG path of LWPOLYLINE vertices (x, y, bulge), arcs as elliptical-arc commands."""
    parts = [f"M {_num(vertices[0][0])} {_num(vertices[0][1])}"]
    n = len(vertices)
    for i in range(n if closed else n - 1):
        x0, y0, bulge = vertices[i]
        x1, y1, _ = vertices[(i + 1) % n]
        if bulge:
            sweep_angle = 4 * math.atan(bulge)
            chord = math.hypot(x1 - x0, y1 - y0)
            radius = chord / (2 * math.sin(abs(sweep_angle) / 2))
            large = 1 if abs(sweep_angle) > math.pi else 0
            sweep = 1 if sweep_angle > 0 else 0  # y up inside the flipped group: ccw is sweep 1
            parts.append(f"A {_num(radius)} {_num(radius)} 0 {large} {sweep} {_num(x1)} {_num(y1)}")
        else:
            parts.append(f"L {_num(x1)} {_num(y1)}")
    if closed:
        parts.append("Z")
    return " ".join(parts)


def svg_bytes(drawing: Drawing2D) -> bytes:
    ET.register_namespace("", SVG_NS)
    root = ET.Element(
        f"{{{SVG_NS}}}svg",
        {
            "width": f"{_num(drawing.width)}mm",
            "height": f"{_num(drawing.height)}mm",
            "viewBox": f"0 0 {_num(drawing.width)} {_num(drawing.height)}",
            "version": "1.1",
        },
    )
    ET.SubElement(root, f"{{{SVG_NS}}}title").text = drawing.title
    meta = ET.SubElement(root, f"{{{SVG_NS}}}metadata")
    for key, value in sorted(drawing.metadata.items()):
        ET.SubElement(meta, f"{{{SVG_NS}}}desc", {"id": f"meta-{key}"}).text = value
    flip = ET.SubElement(root, f"{{{SVG_NS}}}g", {"transform": f"matrix(1 0 0 -1 0 {_num(drawing.height)})"})
    for layer in (*(x for x in CUT_ORDER if x in LAYERS), *GUIDE_LAYERS):
        entities = drawing.on(layer)
        if not entities:
            continue
        style = {"id": layer.name, "stroke": layer.rgb, "fill": "none", "stroke-width": _num(layer.width)}
        if layer.dash:
            style["stroke-dasharray"] = " ".join(_num(x) for x in layer.dash)
        g = ET.SubElement(flip, f"{{{SVG_NS}}}g", style)
        for e in entities:
            if isinstance(e, Polyline):
                ET.SubElement(g, f"{{{SVG_NS}}}path", {"d": path_data(e.vertices, e.closed)})
            elif isinstance(e, Circle):
                ET.SubElement(
                    g,
                    f"{{{SVG_NS}}}circle",
                    {"cx": _num(e.centre[0]), "cy": _num(e.centre[1]), "r": _num(e.radius)},
                )
            elif isinstance(e, Line):
                ET.SubElement(
                    g,
                    f"{{{SVG_NS}}}line",
                    {
                        "x1": _num(e.start[0]),
                        "y1": _num(e.start[1]),
                        "x2": _num(e.end[0]),
                        "y2": _num(e.end[1]),
                    },
                )
            elif isinstance(e, Text) and layer in LAYERS:
                for stroke in text_strokes(e.text, e.height, e.position, e.rotation, e.centred):
                    ET.SubElement(
                        g,
                        f"{{{SVG_NS}}}path",
                        {"d": path_data([(x, y, 0.0) for x, y in stroke], closed=False)},
                    )
            elif isinstance(e, Text):
                x, y = e.position
                ET.SubElement(
                    g,
                    f"{{{SVG_NS}}}text",
                    {
                        "transform": f"translate({_num(x)} {_num(y)}) rotate({_num(e.rotation)}) scale(1 -1)",
                        "font-size": _num(e.height * 1.4),
                        "font-family": "sans-serif",
                        "fill": layer.rgb,
                        "stroke": "none",
                        **({"text-anchor": "middle", "dominant-baseline": "middle"} if e.centred else {}),
                    },
                ).text = e.text
    ET.indent(root)
    return b'<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="utf-8") + b"\n"
