"""Structural summaries of written files, read back by independent readers: what a golden file
compares when bytes cannot be equal (another writer-library version), and always for STEP and
3MF, whose bytes carry timestamps and tessellation noise."""

from __future__ import annotations

import hashlib
import io
from pathlib import Path
from typing import Any

COORD_MM = 6  # decimals: coordinates to 1e-6 mm


def _r(x: float, n: int = COORD_MM) -> float:
    value = round(float(x), n)
    return 0.0 if value == 0 else value


def dxf_summary(data: bytes) -> dict[str, Any]:
    """Every entity of the modelspace in order: type, layer and its geometry to 1e-6 mm."""
    import ezdxf

    doc = ezdxf.read(io.StringIO(data.decode("utf-8")))
    entities = []
    for e in doc.modelspace():
        row: dict[str, Any] = {"type": e.dxftype(), "layer": e.dxf.layer}
        if e.dxftype() == "LWPOLYLINE":
            row["closed"] = bool(e.closed)
            row["points"] = [[_r(x), _r(y), _r(b)] for x, y, _, _, b in e.get_points("xyseb")]
        elif e.dxftype() == "CIRCLE":
            row["centre"] = [_r(e.dxf.center.x), _r(e.dxf.center.y)]
            row["radius"] = _r(e.dxf.radius)
        elif e.dxftype() == "LINE":
            row["line"] = [_r(e.dxf.start.x), _r(e.dxf.start.y), _r(e.dxf.end.x), _r(e.dxf.end.y)]
        elif e.dxftype() in ("TEXT", "MTEXT"):
            row["text"] = e.dxf.text if e.dxftype() == "TEXT" else e.text
        entities.append(row)
    return {
        "units": doc.header.get("$INSUNITS"),
        "layers": sorted(layer.dxf.name for layer in doc.layers),
        "entities": entities,
    }


def svg_summary(data: bytes) -> dict[str, Any]:
    from lxml import etree

    root = etree.fromstring(data)
    elements = []
    for el in root.iter():
        if not isinstance(el.tag, str):
            continue
        tag = etree.QName(el).localname
        attrs = {k: v for k, v in sorted(el.attrib.items()) if not k.startswith("{")}
        elements.append([tag, attrs, (el.text or "").strip()])
    return {"width": root.get("width"), "height": root.get("height"), "elements": elements}


def pdf_summary(data: bytes) -> dict[str, Any]:
    from pypdf import PdfReader

    reader = PdfReader(io.BytesIO(data))
    return {
        "pages": len(reader.pages),
        "sizes_pt": [[_r(p.mediabox.width, 2), _r(p.mediabox.height, 2)] for p in reader.pages],
        "text": [" ".join(p.extract_text().split()) for p in reader.pages],
        # every picture as pypdf decodes it: its size and a digest of its RGB pixels
        "images": [
            [
                [*image.image.size, hashlib.sha256(image.image.convert("RGB").tobytes()).hexdigest()[:16]]
                for image in page.images
            ]
            for page in reader.pages
        ],
    }


def step_summary(data: bytes) -> dict[str, Any]:
    """Solids, faces, total volume (mm3, to 1e-3) and bounding box (mm, to 1e-3) read by OCCT."""
    import tempfile

    import cadquery as cq

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "part.step"
        path.write_bytes(data)
        shape = cq.importers.importStep(str(path)).val()
    solids = shape.Solids()
    bb = shape.BoundingBox()
    return {
        "solids": len(solids),
        "faces": len(shape.Faces()),
        "volume_mm3": _r(sum(s.Volume() for s in solids), 3),
        "bbox_mm": [_r(v, 3) for v in (bb.xmin, bb.ymin, bb.zmin, bb.xmax, bb.ymax, bb.zmax)],
    }


def threemf_summary(data: bytes) -> dict[str, Any]:
    """Objects (name, triangle count, volume, bounding box), build items, materials and metadata
    keys, read by lib3mf."""
    import tempfile

    import lib3mf
    import numpy as np

    wrapper = lib3mf.get_wrapper()
    model = wrapper.CreateModel()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "part.3mf"
        path.write_bytes(data)
        model.QueryReader("3mf").ReadFromFile(str(path))
    objects = []
    it = model.GetMeshObjects()
    while it.MoveNext():
        obj = it.GetCurrentMeshObject()
        verts = np.array([v.Coordinates[0:3] for v in obj.GetVertices()], float)
        tris = np.array([t.Indices[0:3] for t in obj.GetTriangleIndices()], int)
        v = verts[tris]
        volume = float(np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6)
        objects.append(
            {
                "name": obj.GetName(),
                "triangles": len(tris),
                "volume_mm3": _r(volume, 1),
                "bbox_mm": [_r(x, 2) for x in (*verts.min(0), *verts.max(0))],
            }
        )
    items = model.GetBuildItems()
    count = 0
    while items.MoveNext():
        count += 1
    meta = model.GetMetaDataGroup()
    keys = sorted(meta.GetMetaData(i).GetName() for i in range(meta.GetMetaDataCount()))
    return {
        "unit": str(model.GetUnit()),
        "objects": sorted(objects, key=lambda o: o["name"]),
        "build_items": count,
        "metadata_keys": keys,
    }


READERS = {
    ".dxf": dxf_summary,
    ".svg": svg_summary,
    ".pdf": pdf_summary,
    ".step": step_summary,
    ".3mf": threemf_summary,
}
