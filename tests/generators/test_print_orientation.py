"""Parts print as oriented (issue 10, item 9), measured on the written files.

The STL and 3MF files of each part are read back by trimesh and lib3mf; the overhangs are measured
here from their facets (normal within 45 deg of straight down, centroid more than a layer above
the bed), independently of fabkit.geometry.support; PrusaSlicer, where installed, slices each part
with its support off and on: equal filament means it generated no support.
"""

from __future__ import annotations

import json
import math
import zipfile

import numpy as np
import pytest
import trimesh

from fabkit.params import load_preset
from tests.print_faces import overhangs
from tests.slicer import needs_slicer

pytestmark = pytest.mark.cad

PRESETS = ["tutorial", "chapter"]
PARTS = ["spine-disc", "spine-end-support", "spine-ligament", "termination-proximal", "termination-distal"]


def report(bundle) -> dict:
    return json.loads((bundle / "print" / "print-report.json").read_text())


def test_the_support_estimate_by_hand():
    """A box needs none; a table (12 x 8 top, 2 thick, 8 up, on a 2 x 2 leg) needs 92 mm2 x 8 mm;
    the same table over a 3 mm block: columns stop on the block (92 x 5)."""
    import cadquery as cq

    from fabkit.generators.mesh import mesh_of
    from fabkit.geometry.support import support_estimate

    def estimate(shape):
        m = mesh_of(shape)
        return support_estimate(m.vertices, m.faces)

    assert estimate(cq.Solid.makeBox(10, 10, 10)).volume_mm3 == 0.0
    table = cq.Solid.makeBox(12, 8, 2, cq.Vector(0, 0, 8)).fuse(cq.Solid.makeBox(2, 2, 8, cq.Vector(5, 3, 0)))
    e = estimate(table.clean())
    assert e.area_mm2 == pytest.approx(92.0) and e.volume_mm3 == pytest.approx(92 * 8, rel=1e-3)
    assert e.bed_area_mm2 == pytest.approx(4.0)
    on_block = table.fuse(cq.Solid.makeBox(12, 8, 3)).clean()
    assert estimate(on_block).volume_mm3 == pytest.approx(92 * 5, rel=1e-3)


@pytest.mark.parametrize("preset", PRESETS)
def test_parts_said_to_need_no_support_have_no_overhang_in_their_files(preset, print_bundles):
    design = load_preset(preset)
    layer = design.printer.layer_height
    rows = {r["name"]: r for r in report(print_bundles[preset])["parts"]}
    assert set(rows) == set(PARTS)
    for name in PARTS:
        row = rows[name]
        stl = trimesh.load(print_bundles[preset] / "print" / f"{name}.stl")
        three = trimesh.load(print_bundles[preset] / "print" / f"{name}.3mf", force="mesh")
        assert stl.vertices[:, 2].min() == pytest.approx(0.0, abs=1e-6), name  # on the bed
        area, columns = overhangs(stl, layer)
        assert overhangs(three, layer)[0] == pytest.approx(area, rel=1e-5, abs=1e-6), name  # same pose
        if not row["support"]["needed"]:
            assert area == 0.0, name
            assert "no supports" in row["orientation"]
            assert row["support"]["volume_mm3"] == 0.0
        else:
            assert "needs supports" in row["orientation"], name
            # the envelope: positive, and at most the columns down to the bed (+ a grid cell's rim)
            assert 0 < row["support"]["envelope_mm3"] <= 1.05 * columns, name
            v = row["support"]["volume_mm3"]  # what the plate extrudes (the print model)
            assert v > 0, name
            assert row["support"]["mass_g"] == pytest.approx(
                v
                * 1e-3
                * getattr(design.materials, "flexible" if name == "spine-ligament" else "rigid").density,
                rel=1e-3,
            )


def test_the_distal_termination_prints_without_support_and_the_ligament_with(print_bundles):
    rows = {r["name"]: r for r in report(print_bundles["tutorial"])["parts"]}
    assert not rows["termination-distal"]["support"]["needed"]
    assert rows["spine-ligament"]["support"]["needed"]
    assert rows["spine-ligament"]["orientation"].startswith("on its side")


def test_ligament_support_by_hand():
    """On its side the upper beam (width b up, fused f = 0.4 mm into the lower one) lies b - f
    above the bed; it needs support wherever it is not over the lower beam: its B x t face less the
    crossing (t^2 / sin of the angle between the beams)."""
    from fabkit.generators.parts import spine_ligament

    design = load_preset("tutorial")
    s = design.spine
    theta = math.asin((s.neutral_gap + s.segment_height / 2) / s.beam_length)
    area = s.beam_length * s.beam_thickness - s.beam_thickness**2 / math.sin(2 * theta)
    part = spine_ligament(design)
    assert part.support.area_mm2 == pytest.approx(area, rel=0.02)
    assert part.support.volume_mm3 == pytest.approx(area * (s.beam_width - 0.4), rel=0.06)


@pytest.mark.parametrize("maker", ["spine_disc", "spine_end_support", "spine_ligament"])
def test_each_spine_part_is_printed_the_way_that_needs_least_support_on_a_face(maker):
    """Every quarter turn of the part as written, resting on a face, needs at least as much (to
    the estimate's grid resolution, 2 %: the disc turned over is the same shape)."""
    from fabkit.generators import parts as P

    part = getattr(P, maker)(load_preset("tutorial"))
    for axis in ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0)):
        for angle in (90.0, 180.0, 270.0):
            other = P.support_of(P.on_bed(part.solid, ((axis, angle),)))
            if other.bed_area_mm2 >= P.MIN_BED_CONTACT_MM2:
                assert other.volume_mm3 >= 0.98 * part.support.volume_mm3 - 1e-6, (part.name, axis, angle)


@pytest.mark.parametrize("preset", PRESETS)
def test_plates_turn_support_on_for_the_parts_that_need_it(preset, print_bundles):
    rep = report(print_bundles[preset])
    need = {r["name"] for r in rep["parts"] if r["support"]["needed"]}
    per_part = {r["name"]: r["support"]["volume_mm3"] for r in rep["parts"]}
    assert rep["plates"]
    for plate in rep["plates"]:
        with zipfile.ZipFile(print_bundles[preset] / plate["file"]) as z:
            config = z.read("Metadata/Slic3r_PE_model.config").decode()
        from xml.etree import ElementTree

        for obj in ElementTree.fromstring(config).findall("object"):
            meta = {m.get("key"): m.get("value") for m in obj.findall("metadata")}
            assert (meta.get("support_material") == "1") == (meta["name"] in need), meta["name"]
        expected = sum(per_part[k] * n for k, n in plate["parts"].items())
        assert plate["support_volume_mm3"] == pytest.approx(expected, rel=1e-4, abs=1e-6)


def test_the_standing_spine_assembly_support_by_hand(print_bundles):
    """Standing, every gap under a disc or the distal end support is filled: the annulus
    pi (D^2 - d^2) / 4 x G_n per gap, less the ligaments in it (never more than the annulus); the
    discs' rim (out to the inner membrane less 0.5 mm) over the D_s end support below the first
    disc is carried from the bed, and the beam tips in the bore from the ligament below."""
    from fabkit.derived import derive

    design = load_preset("tutorial")
    s = design.spine
    rim = derive(design).sheath_inner_diameter_mm - 1.0
    rep = report(print_bundles["tutorial"])
    support = rep["spine_assembly"]["support"]
    g, n = s.neutral_gap, s.segment_count

    def ring(outer, inner):
        return math.pi * (outer**2 - inner**2) / 4

    annulus = (
        ring(rim, s.bore) * g * (n - 1)  # between discs
        + ring(s.segment_diameter, s.bore) * g * 2  # under the first disc and the distal support
        + ring(rim, s.segment_diameter) * (g + s.end_support)  # the first rim, from the bed
    )
    # the beam tips reach into the bore (free of the next disc): under each of the two tips of a
    # ligament a column at most one pitch high, b wide, from the tip out to the bore's edge
    tip = s.segment_diameter / 2 - math.sqrt(s.beam_length**2 - (g + s.segment_height / 2) ** 2)
    tips = 2 * s.beam_width * (s.bore / 2 - tip) * (g + s.segment_height) * 3 * (n + 1)
    assert 0.85 * annulus < support["volume_mm3"] < (annulus + tips) * 1.02
    with zipfile.ZipFile(print_bundles["tutorial"] / "print" / "spine-assembly.3mf") as z:
        config = z.read("Metadata/Slic3r_PE_model.config").decode()
    assert 'key="support_material" value="1"' in config


def test_bom_filament_is_the_plates_and_says_how_much_is_support():
    """The BOM's filament is the plates' figure (support and skirt in it: the BOM step sums the
    plates); the note says how much of it is support."""
    from fabkit.derived import derive
    from fabkit.generators.bom import bill_of_materials, label

    design = load_preset("tutorial")
    kw = dict(
        sheet_layouts=[(300.0, 200.0)],
        latex_area_mm2=1.0,
        latex_layouts=[(100.0, 100.0)],
        filament_g={design.materials.rigid.name: 100.0, design.materials.flexible.name: 10.0},
        line_mm=1000.0,
        part_counts={n: 1 for n in PARTS},
    )
    rows = bill_of_materials(design, derive(design), **kw, support_g={design.materials.flexible.name: 2.5})
    row = next(r for r in rows if r.item == label(design.materials.flexible.name, "filament"))
    assert row.quantity == pytest.approx(10.0) and "2.5 g of it support" in row.notes


@needs_slicer
def test_prusaslicer_generates_support_exactly_where_the_print_list_says(print_bundles):
    """Each part's written 3MF sliced with support off, then on (auto, 45 deg): the same filament
    for a part said to need none, more for a part said to need some."""
    from fabkit.slicing import printer_settings, slice_3mf

    design = load_preset("tutorial")
    rows = {r["name"]: r for r in report(print_bundles["tutorial"])["parts"]}
    for name in PARTS:
        data = (print_bundles["tutorial"] / "print" / f"{name}.3mf").read_bytes()
        profile = "flexible" if name == "spine-ligament" else "rigid"
        base = {**printer_settings(design.printer, profile), "skirts": "0"}
        off = slice_3mf(data, profile, {**base, "support_material": "0"}).filament_mm3[0]
        on = slice_3mf(
            data,
            profile,
            {
                **base,
                "support_material": "1",
                "support_material_auto": "1",
                "support_material_threshold": "45",
            },
        ).filament_mm3[0]
        if rows[name]["support"]["needed"]:
            assert on > off, name
        else:
            assert on == pytest.approx(off, abs=1e-6), name


@pytest.mark.parametrize("preset", PRESETS)
def test_the_link_picture_puts_the_parts_where_the_step_does(preset, tmp_path):
    """The link picture's terminations and spine, placed by the assembly's placements, have the
    bounding boxes of the same solids in link-assembly.step read back by OCCT."""
    from OCP.Bnd import Bnd_Box
    from OCP.BRepBndLib import BRepBndLib

    from fabkit.derived import derive
    from fabkit.exporters import export
    from fabkit.generators.assembly import link_assembly
    from fabkit.generators.figures import link_scene
    from fabkit.generators.mesh import mesh_of
    from fabkit.generators.parts import assembly_meshes, printable_parts, spine_assembly
    from fabkit.generators.solids import SolidModel
    from tests.step_files import named_solids

    design = load_preset(preset)
    derived = derive(design)
    parts = {p.name: p for p in printable_parts(design, derived)}
    meshes = {n: mesh_of(parts[n].solid) for n in ("termination-proximal", "termination-distal")}
    assembly = spine_assembly(design)
    scene = link_scene(design, derived, meshes, assembly, assembly_meshes(assembly))
    (tmp_path / "link.step").write_bytes(
        export(SolidModel.of_parts("link-assembly", link_assembly(design, derived)), "step")
    )
    solids = named_solids(tmp_path / "link.step")

    def box(shape):
        b = Bnd_Box()
        BRepBndLib.AddOptimal_s(shape, b, False, False)
        return np.array(b.Get())

    def extent(items):
        v = np.vstack([i.vertices for i in items])
        return np.concatenate([v.min(axis=0), v.max(axis=0)])

    proximal, distal = scene.items[0], scene.items[1]
    np.testing.assert_allclose(extent([proximal]), box(solids["termination-proximal"]), atol=0.02)
    np.testing.assert_allclose(extent([distal]), box(solids["termination-distal"]), atol=0.02)
    # the spine: every body of the pre-assembled spine, where the STEP's spine is
    np.testing.assert_allclose(extent(scene.items[2:-1]), box(solids["spine"]), atol=0.02)
    # the faces keep their orientation after the half turn (outward normals: positive volume)
    from fabkit.generators.mesh import Mesh

    assert Mesh(distal.vertices, distal.faces).volume > 0


def test_each_part_carries_the_mesh_of_its_solid_as_it_prints():
    """The mesh a part is made with (its support's, its STL's and 3MF's) is the solid as it
    stands on the bed: the same box as the solid (within the tessellation) and its volume."""
    from fabkit.derived import derive
    from fabkit.generators.parts import bounds, printable_parts

    design = load_preset("tutorial")
    for part in printable_parts(design, derive(design)):
        assert part.mesh is not None, part.name
        box = bounds(part.solid)
        lo, hi = part.mesh.vertices.min(axis=0), part.mesh.vertices.max(axis=0)
        assert np.allclose(lo, (box.xmin, box.ymin, box.zmin), atol=0.02), part.name
        assert np.allclose(hi, (box.xmax, box.ymax, box.zmax), atol=0.02), part.name
        assert part.mesh.volume == pytest.approx(part.solid.Volume(), rel=2e-3), part.name
