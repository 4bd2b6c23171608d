"""The laser files read back by independent readers: ezdxf (strict), lxml, pypdf."""

from __future__ import annotations

import json
import math
import re

import ezdxf
import numpy as np
import pytest
from ezdxf import bbox
from ezdxf.path import make_path
from lxml import etree
from pypdf import PdfReader
from shapely.geometry import LineString, Point, Polygon
from shapely.ops import unary_union

from fabkit.derived import derive
from fabkit.generators.laser import membrane_blanks
from fabkit.params import load_preset

MM = 72 / 25.4


def sheets(bundle):
    return sorted((bundle / "laser").glob("flap-sheet-*.dxf"))


def read_strict(path):
    doc = ezdxf.readfile(path)  # the strict reader: raises on a malformed file
    auditor = doc.audit()
    assert len(auditor.errors) == 0 and len(auditor.fixes) == 0, path
    return doc


def outer_polygons(doc) -> list[Polygon]:
    return [
        Polygon(np.array(list(make_path(e).flattening(0.01)))[:, :2])
        for e in doc.modelspace().query("LWPOLYLINE[layer=='CUT_OUTER']")
    ]


@pytest.mark.parametrize("bundle_name", ["tutorial_laser_bundle", "chapter_laser_bundle"])
def test_dxf_strict_read_audit_units_layers(bundle_name, request):
    bundle = request.getfixturevalue(bundle_name)
    for path in [*sheets(bundle), bundle / "laser" / "membranes.dxf"]:
        doc = read_strict(path)
        assert doc.dxfversion >= "AC1015"  # R2000 or newer
        assert doc.header["$INSUNITS"] == 4  # millimetres
        msp = doc.modelspace()
        assert not msp.query("SPLINE ELLIPSE")
        for e in msp.query("LWPOLYLINE[layer=='CUT_OUTER' | layer=='CUT_INNER']"):
            assert e.closed, f"{path.name}: open contour on {e.dxf.layer}"
        colours = {doc.layers.get(n).color for n in ("CUT_OUTER", "CUT_INNER", "ENGRAVE", "REFERENCE")}
        assert len(colours) == 4
        refs = msp.query("LINE[layer=='REFERENCE']")
        assert len(refs) == 1
        assert refs[0].dxf.start.distance(refs[0].dxf.end) == pytest.approx(100.0)
        provenance = dict(v.split("=", 1) for _, v in refs[0].get_xdata("FABKIT"))
        assert provenance["design"] == bundle.name and len(provenance["params_sha256"]) == 64


@pytest.mark.parametrize("bundle_name", ["tutorial_laser_bundle", "chapter_laser_bundle"])
def test_no_two_segments_overlap_and_pieces_stay_inside_the_margins(bundle_name, request):
    bundle = request.getfixturevalue(bundle_name)
    preset = load_preset(bundle.name)
    lz = preset.laser
    for path in sheets(bundle):
        doc = read_strict(path)
        segments = []
        for e in doc.modelspace().query("LWPOLYLINE CIRCLE"):
            pts = np.array(list(make_path(e).flattening(0.005)))[:, :2]
            segments += [LineString(pts[k : k + 2]) for k in range(len(pts) - 1)]
        total = sum(s.length for s in segments)
        # overlapping or duplicated segments would make the union shorter than the sum
        assert unary_union(segments).length == pytest.approx(total, rel=1e-9)
        polys = outer_polygons(doc)
        usable = Polygon(
            [
                (lz.margin, lz.margin),
                (lz.bed_width - lz.margin, lz.margin),
                (lz.bed_width - lz.margin, lz.bed_height - lz.margin),
                (lz.margin, lz.bed_height - lz.margin),
            ]
        )
        for i, a in enumerate(polys):
            assert a.is_valid and usable.contains(a)
            for b in polys[i + 1 :]:
                assert a.distance(b) >= lz.spacing - 1e-6
        extents = bbox.extents(
            [e for e in doc.modelspace().query("LWPOLYLINE CIRCLE") if e.dxf.layer != "TRIM"]
        )
        union = unary_union(polys).bounds
        assert extents.extmin.x == pytest.approx(union[0], abs=0.02)
        assert extents.extmax.y == pytest.approx(union[3], abs=0.02)


# the chapter's 358 x 168 mm arcs: one upright, one turned into its hollow, two a sheet (issue 11;
# clearance and margins are checked on the files above)
@pytest.mark.parametrize("preset,pieces,sheet_count", [("tutorial", 10, 5), ("chapter", 10, 5)])
def test_piece_and_sheet_counts(preset, pieces, sheet_count, request):
    bundle = request.getfixturevalue(f"{preset}_laser_bundle")
    files = sheets(bundle)
    assert len(files) == sheet_count
    assert (
        sum(len(outer_polygons(read_strict(p))) for p in files)
        == pieces
        == derive(load_preset(preset)).pieces
    )
    holes = sum(len(read_strict(p).modelspace().query("CIRCLE[layer=='CUT_INNER']")) for p in files)
    assert holes == 12 * 20  # one guide hole per flap, 12 per loop, 20 loops


def test_kerf_compensation_measured_on_a_hole_and_an_outer_edge(tutorial_laser_bundle):
    design = load_preset("tutorial")
    kerf = design.laser.kerf
    doc = read_strict(sheets(tutorial_laser_bundle)[0])
    circles = doc.modelspace().query("CIRCLE[layer=='CUT_INNER']")
    assert {round(c.dxf.radius, 9) for c in circles} == {
        round(design.flaps.guide_hole_diameter / 2 - kerf / 2, 9)
    }
    # the outer contour's flap tips: the grown tip edge lies kerf/2 beyond the drawn one
    from fabkit.geometry.flap_pattern import FlapPattern

    pat = FlapPattern(design, derive(design))
    nominal = Polygon(
        np.array(
            list(make_path(doc.modelspace().query("LWPOLYLINE[layer=='CUT_OUTER']")[0]).flattening(0.001))
        )[:, :2]
    )
    grown_area = nominal.area
    from fabkit.geometry.contour import polyline_points

    drawn = Polygon(polyline_points(pat.outline(), max_step_deg=0.05))
    # same shape moved into place: compare perimeter-normalised area growth
    assert (grown_area - drawn.area) / drawn.length == pytest.approx(kerf / 2, rel=2e-3)
    tip = pat.s + design.flaps.central_strip_height / 2 + design.flaps.flap_length
    psi = pat.flap_angle(5)
    grown = Polygon(polyline_points(pat.outline(kerf / 2), max_step_deg=0.05))
    assert grown.exterior.distance(Point(tip * math.cos(psi), tip * math.sin(psi))) == pytest.approx(
        kerf / 2, abs=1e-6
    )
    # slots shrink: their width is the drawn width minus the kerf
    slot = pat.slots[0]
    stadium = Polygon(polyline_points(pat.slot_outline(slot, kerf / 2), max_step_deg=0.1))
    ux, uy = slot.direction
    across = LineString(
        [
            (slot.centre[0] - 5 * uy, slot.centre[1] + 5 * ux),
            (slot.centre[0] + 5 * uy, slot.centre[1] - 5 * ux),
        ]
    )
    assert stadium.intersection(across).length == pytest.approx(slot.width - kerf, abs=1e-6)


def test_svg_physical_size_and_layers(tutorial_laser_bundle):
    design = load_preset("tutorial")
    for path in (tutorial_laser_bundle / "laser").glob("*.svg"):
        root = etree.parse(str(path)).getroot()
        assert root.get("width") == f"{design.laser.bed_width:g}mm"
        assert root.get("height") == f"{design.laser.bed_height:g}mm"
        assert root.get("viewBox") == f"0 0 {design.laser.bed_width:g} {design.laser.bed_height:g}"
        ids = {g.get("id") for g in root.iter("{http://www.w3.org/2000/svg}g")}
        assert {"CUT_OUTER", "REFERENCE"} <= ids


def test_membrane_blanks_by_hand(tutorial_laser_bundle):
    design = load_preset("tutorial")
    inner, outer = membrane_blanks(design, derive(design))
    stack = 11 * 0.2
    assert inner.width == pytest.approx(math.pi * (50 - stack - 0.2) + 10)
    assert outer.width == pytest.approx(math.pi * (50 + stack + 0.2) + 10)
    # the stack-up: spine span 14 x 8 + 15 x 4.1 = 173.5 mm between the end-support faces; the
    # inner membrane covers both layer seats (8 mm) and the end-support rings (10 mm) beyond them,
    # the outer one also the outer-membrane seats (8 mm more at each end)
    assert inner.height == pytest.approx(173.5 + 2 * (8 + 10)) and outer.height == pytest.approx(
        173.5 + 2 * (8 + 8 + 10)
    )
    doc = read_strict(tutorial_laser_bundle / "laser" / "membranes.dxf")
    cuts = sorted(outer_polygons(doc), key=lambda p: p.area)
    k = design.laser.kerf
    for blank, poly in zip((inner, outer), cuts, strict=True):
        x0, y0, x1, y1 = poly.bounds
        assert x1 - x0 == pytest.approx(blank.width + k) and y1 - y0 == pytest.approx(blank.height + k)
    # the glue overlaps: a score (or pen) line of their own, never engraved into 0.25 mm latex
    assert len(doc.modelspace().query("LINE[layer=='SCORE']")) == 2
    assert not doc.modelspace().query("LINE[layer=='ENGRAVE']")


def test_sewing_pdf_pages_and_a_100_mm_scale_bar(tutorial_laser_bundle):
    pdf = PdfReader(tutorial_laser_bundle / "guides" / "sewing-route.pdf")
    from fabkit.exporters.pdf import page_count_for
    from fabkit.generators.sewing import sewing_guide

    design = load_preset("tutorial")
    guide = sewing_guide(design, derive(design), {})
    assert len(guide.pieces) == derive(design).pieces  # every piece, each at 1:1 on its tiles
    assert len(pdf.pages) == 1 + sum(page_count_for(piece, "A4") for piece in guide.pieces)
    text = pdf.pages[0].extract_text()
    assert "running stitch" in text and f"{guide.route.line_mm / 1000:.2f} m" in text
    for page in pdf.pages:
        w, h = float(page.mediabox.width), float(page.mediabox.height)
        assert sorted((round(w / MM), round(h / MM))) == [210, 297]
        ops = page.get_contents().get_data().decode("latin-1")
        bars = [
            m
            for m in re.finditer(r"([-\d.]+) ([-\d.]+) m ([-\d.]+) ([-\d.]+) l", ops)
            if abs(float(m[2]) - float(m[4])) < 1e-6 and abs(float(m[3]) - float(m[1]) - 100 * MM) < 0.01
        ]
        assert bars, "no 100 mm scale bar on the page"
    assert pdf.metadata.title.startswith("fabkit sewing route")


def test_route_length_and_stitch_counts():
    from fabkit.geometry.sewing import TIE_OFF_MM, sewing_route

    design = load_preset("tutorial")
    route = sewing_route(design, derive(design))
    assert len(route.stitches) == 240
    assert sum(s.through_slot for s in route.stitches) == 3 * 19
    assert all(s.to_inside for s in route.stitches if s.through_slot)
    # about one circumference per loop, pitch included
    per_loop = math.hypot(math.pi * 50, 9.5)
    assert route.route_mm == pytest.approx(per_loop * 20 - per_loop / 12, rel=0.01)
    assert route.line_mm == pytest.approx(route.route_mm * 1.1 + 2 * TIE_OFF_MM)


def test_manifest_roles(tutorial_laser_bundle):
    manifest = json.loads((tutorial_laser_bundle / "manifest.json").read_text())
    roles = {f["role"] for f in manifest["files"]}
    assert {"flap-sheet", "membrane", "sewing-route"} <= roles


def test_a_portrait_bed_turns_the_pieces(run_cli, tmp_path):
    design = tmp_path / "portrait.toml"
    design.write_text("[laser]\nbed_width = 300\nbed_height = 400\n")
    code, _, err = run_cli("build", design, "-o", tmp_path / "b", "--only", "laser", "-q")
    assert code == 0, err
    usable = Polygon([(5, 5), (295, 5), (295, 395), (5, 395)])
    for path in sheets(tmp_path / "b"):
        for poly in outer_polygons(read_strict(path)):
            assert usable.contains(poly)
            x0, y0, x1, y1 = poly.bounds
            assert y1 - y0 > x1 - x0  # the long side runs along the bed's long side
