"""Laser files as laser software reads them (issue 11): no TEXT, labels as vector strokes on the
engrave layer inside their piece, holes and slots cut before the outer contours, the glue line on
a score layer, header extents and limits on the sheet; read back by ezdxf (strict, audit), lxml and
Inkscape's own DXF importer (the dxf_input extension Inkscape runs to open a DXF)."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import ezdxf
import numpy as np
import pytest
from ezdxf import bbox
from ezdxf.path import make_path
from lxml import etree
from shapely.geometry import LineString, Polygon

from fabkit.geometry.strokefont import text_strokes, text_width
from fabkit.params import load_preset

INKSCAPE_DXF_INPUT = Path("/usr/share/inkscape/extensions/dxf_input.py")
SYSTEM_PYTHON = Path("/usr/bin/python3")


def read_strict(path):
    doc = ezdxf.readfile(path)
    auditor = doc.audit()
    assert not auditor.errors and not auditor.fixes, path
    return doc


def laser_files(bundle):
    return sorted((bundle / "laser").glob("*.dxf"))


@pytest.mark.parametrize("bundle_name", ["tutorial_laser_bundle", "chapter_laser_bundle"])
def test_no_text_entities_and_labels_are_strokes_inside_their_piece(bundle_name, request):
    bundle = request.getfixturevalue(bundle_name)
    for path in laser_files(bundle):
        msp = read_strict(path).modelspace()
        assert not msp.query("TEXT MTEXT INSERT"), path.name
        assert msp.query("LWPOLYLINE[layer=='ENGRAVE']"), path.name
    for path in sorted((bundle / "laser").glob("flap-sheet-*.dxf")):
        msp = read_strict(path).modelspace()
        outlines = [
            Polygon(np.array(list(make_path(e).flattening(0.01)))[:, :2])
            for e in msp.query("LWPOLYLINE[layer=='CUT_OUTER']")
        ]
        strokes = [
            LineString(np.array(e.get_points("xy")))
            for e in msp.query("LWPOLYLINE[layer=='ENGRAVE']")
            if not e.closed
        ]
        # every piece carries its engraved labels (the P/L numbering sewing depends on)
        for outline in outlines:
            assert sum(outline.contains(s) for s in strokes) > 10, path.name
        # every stroke that is not the sheet's own label lies inside a piece, not across a cut
        for s in strokes:
            inside = any(o.contains(s) for o in outlines)
            assert inside or s.bounds[1] < 20.0, (path.name, s.bounds)


@pytest.mark.parametrize("bundle_name", ["tutorial_laser_bundle", "chapter_laser_bundle"])
def test_every_hole_and_slot_is_cut_before_any_outer_contour(bundle_name, request):
    bundle = request.getfixturevalue(bundle_name)
    for path in laser_files(bundle):
        layers = [e.dxf.layer for e in read_strict(path).modelspace()]
        outer = [i for i, name in enumerate(layers) if name == "CUT_OUTER"]
        inner = [i for i, name in enumerate(layers) if name == "CUT_INNER"]
        marks = [i for i, name in enumerate(layers) if name in ("ENGRAVE", "SCORE")]
        assert outer, path.name
        assert max(inner, default=-1) < min(outer), path.name
        assert max(marks) < min(outer), path.name  # marks before the piece can move


@pytest.mark.parametrize("bundle_name", ["tutorial_laser_bundle", "chapter_laser_bundle"])
def test_header_extents_and_limits_are_the_sheet(bundle_name, request):
    bundle = request.getfixturevalue(bundle_name)
    design = load_preset("tutorial" if bundle_name.startswith("tutorial") else "chapter")
    w, h = design.laser.bed_width, design.laser.bed_height
    for path in laser_files(bundle):
        doc = read_strict(path)
        assert tuple(doc.header["$EXTMIN"])[:2] == (0, 0)
        assert tuple(doc.header["$EXTMAX"])[:2] == (w, h)
        assert tuple(doc.header["$LIMMIN"])[:2] == (0, 0)
        assert tuple(doc.header["$LIMMAX"])[:2] == (w, h)
        # and everything drawn lies on the sheet
        box = bbox.extents(doc.modelspace())
        assert box.extmin.x >= 0 and box.extmin.y >= 0
        assert box.extmax.x <= w and box.extmax.y <= h


def test_glue_line_is_a_score_line_of_its_own(tutorial_laser_bundle):
    doc = read_strict(tutorial_laser_bundle / "laser" / "membranes.dxf")
    msp = doc.modelspace()
    assert len(msp.query("LINE[layer=='SCORE']")) == 2
    assert "SCORE" in doc.layers and not msp.query("LINE[layer=='CUT_OUTER']")


def test_svg_has_no_text_on_laser_layers(tutorial_laser_bundle):
    ns = {"s": "http://www.w3.org/2000/svg"}
    for path in sorted((tutorial_laser_bundle / "laser").glob("*.svg")):
        root = etree.parse(str(path))
        assert not root.findall(".//s:text", ns), path.name
        groups = [g.get("id") for g in root.findall(".//s:g[@id]", ns)]
        if "CUT_INNER" in groups:
            assert groups.index("CUT_INNER") < groups.index("CUT_OUTER")


def test_stroke_font_capital_height_and_placement():
    strokes = text_strokes("H", 10.0, (100.0, 50.0))
    pts = np.vstack(strokes)
    assert pts[:, 1].min() == pytest.approx(50.0) and pts[:, 1].max() == pytest.approx(60.0)
    assert pts[:, 0].min() == pytest.approx(100.0)
    centred = np.vstack(text_strokes("H", 10.0, (0.0, 0.0), rotation_deg=90.0, centred=True))
    assert centred.mean(axis=0) == pytest.approx([0.0, 0.0], abs=1.0)
    assert text_width("P1 L10", 2.5) > text_width("P1 L1", 2.5) > 0


@pytest.mark.skipif(
    not (INKSCAPE_DXF_INPUT.exists() and SYSTEM_PYTHON.exists()),
    reason="Inkscape is not installed (CI installs Debian's inkscape package)",
)
@pytest.mark.parametrize("bundle_name", ["tutorial_laser_bundle", "chapter_laser_bundle"])
def test_inkscape_imports_every_outline_on_its_layer(bundle_name, request, tmp_path):
    bundle = request.getfixturevalue(bundle_name)
    ns = {"s": "http://www.w3.org/2000/svg"}
    label = "{http://www.inkscape.org/namespaces/inkscape}label"
    for path in laser_files(bundle):
        msp = read_strict(path).modelspace()
        run = subprocess.run(
            [str(SYSTEM_PYTHON), str(INKSCAPE_DXF_INPUT), str(path)],
            capture_output=True,
            timeout=120,
            check=False,
            cwd=str(tmp_path),
            env={"PATH": os.environ["PATH"]},
        )
        assert run.returncode == 0, run.stderr.decode()[-500:]
        root = etree.fromstring(run.stdout)
        imported = {g.get(label): len(g.findall("s:path", ns)) for g in root.iterfind(".//s:g", ns)}
        for layer in ("CUT_OUTER", "CUT_INNER", "ENGRAVE"):
            expected = len(msp.query(f"*[layer=='{layer}']"))
            assert imported.get(layer, 0) == expected, (path.name, layer)
