"""The continuum robot's bundle (`fabkit control build`), built once and read back by independent
readers: OCCT (cadquery's STEP importer), lib3mf, PrusaSlicer where installed, pypdf; the bill of
materials against counts and lengths worked out by hand from the design."""

from __future__ import annotations

import csv
import hashlib
import itertools
import json
import math
import re
import shutil
import subprocess
import tomllib
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("cadquery")

from fabkit.derived.continuum import derive_continuum as derive  # noqa: E402
from fabkit.params import ContinuumDesign, load_design, load_preset  # noqa: E402
from tests.own_process import fabkit_in_own_process  # noqa: E402

DESIGN = load_preset("chapter-continuum", ContinuumDesign)
D = derive(DESIGN)
BED = (DESIGN.printer.build_x, DESIGN.printer.build_y)
# By hand from the preset: 12 discs of which the first is the base plate, a spine piece per spine
# and gap (4 x 11), one connector per tendon.
COUNTS = {
    "disc": DESIGN.discs.count - 1,
    "base": 1,
    "spine": DESIGN.spines.count * (DESIGN.discs.count - 1),
    "connector": DESIGN.tendons.count,
}
MATERIAL = {"disc": "PETG", "base": "PETG", "connector": "PETG", "spine": "TPU 95A"}
DENSITY = {"PETG": DESIGN.materials.rigid.density, "TPU 95A": DESIGN.materials.flexible.density}


@pytest.fixture(scope="module")
def bundle(tmp_path_factory) -> Path:
    """Built once by the real command in its own process: the build forks workers, which must not
    inherit this test session's native threads (OCCT, lib3mf) from other tests."""
    target = tmp_path_factory.mktemp("continuum") / "robot"
    fabkit_in_own_process("control", "build", "chapter-continuum", "-o", str(target), "-q", timeout=600)
    return target


def _read_3mf(path: Path):
    """(model, [(object name, material name, transform translation (3,), vertices (n, 3) turned as
    the item turns them)]) per build item, read by lib3mf."""
    import lib3mf

    wrapper = lib3mf.get_wrapper()
    model = wrapper.CreateModel()
    model.QueryReader("3mf").ReadFromFile(str(path))
    items = []
    it = model.GetBuildItems()
    while it.MoveNext():
        item = it.GetCurrent()
        obj = model.GetMeshObjectByID(item.GetObjectResource().GetResourceID())
        assert obj.IsManifoldAndOriented(), obj.GetName()
        fields = item.GetObjectTransform().Fields
        rotation = np.array([[fields[r][c] for c in range(3)] for r in range(3)])
        quarter = np.array([[0, 1, 0], [-1, 0, 0], [0, 0, 1]], float)  # (x, y) -> (-y, x), rows
        assert np.allclose(rotation, np.eye(3)) or np.allclose(rotation, quarter), "a quarter turn at most"
        offset = np.array([fields[3][c] for c in range(3)])
        verts = np.array([v.Coordinates[0:3] for v in obj.GetVertices()], float) @ rotation
        ok, resource, index = obj.GetObjectLevelProperty()
        material = model.GetBaseMaterialGroupByID(resource).GetName(index)
        items.append((obj.GetName(), material, offset, verts, obj))
    return model, items


def _mesh_volume(obj, verts: np.ndarray) -> float:
    tris = np.array([t.Indices[0:3] for t in obj.GetTriangleIndices()], int)
    v = verts[tris]
    return float(np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6.0)


def _bom(bundle: Path) -> dict[str, dict[str, str]]:
    with open(bundle / "bom.csv", newline="", encoding="utf-8") as fh:
        return {row["item"]: row for row in csv.DictReader(fh)}


def _plates(bundle: Path) -> list[Path]:
    return sorted((bundle / "print").glob("plate-*.3mf"))


def test_the_bundle_holds_every_file(bundle):
    files = {p.relative_to(bundle).as_posix() for p in bundle.rglob("*") if p.is_file()}
    expected = {"manifest.json", "drc.json", "parameters.toml", "bom.csv", "assembly-guide.pdf"}
    for part in COUNTS:
        expected |= {f"print/{part}.{ext}" for ext in ("step", "3mf", "stl")}
        expected.add(f"previews/{part}.png")
    expected |= {
        "print/plate-rigid-1.3mf",
        "print/plate-flexible-1.3mf",
        "previews/robot.png",
        "previews/plate-rigid-1.png",
        "previews/plate-flexible-1.png",
        "print/prusaslicer/rigid.ini",  # the link's profiles, with the design's [printer] and [materials]
        "print/prusaslicer/flexible.ini",
    }
    assert files == expected


def test_manifest_sha256_matches_every_file(bundle):
    manifest = json.loads((bundle / "manifest.json").read_text())
    assert manifest["schema"] == "fabkit.manifest" and manifest["drc_ok"] is True
    listed = {f["path"]: f for f in manifest["files"]}
    on_disk = {p.relative_to(bundle).as_posix() for p in bundle.rglob("*") if p.is_file()}
    assert set(listed) == on_disk - {"manifest.json"}
    for path, entry in listed.items():
        data = (bundle / path).read_bytes()
        assert hashlib.sha256(data).hexdigest() == entry["sha256"], path
        assert len(data) == entry["bytes"]
    assert {f["role"] for f in manifest["files"] if f["path"].startswith("print/plate")} == {"print-plate"}


def test_parameters_and_drc(bundle):
    from fabkit.params.hashing import params_sha256

    back = load_design(bundle / "parameters.toml", ContinuumDesign)
    assert params_sha256(back) == params_sha256(DESIGN)
    assert back.model_dump(exclude={"meta"}) == DESIGN.model_dump(exclude={"meta"})
    assert tomllib.loads((bundle / "parameters.toml").read_text())["discs"]["count"] == 12
    drc = json.loads((bundle / "drc.json").read_text())
    # the one drc.json schema (docs/check-json.md), with the design's kind
    assert (drc["schema"], drc["schema_version"], drc["kind"]) == ("fabkit.drc", 2, "continuum")
    assert drc["ok"] is True and drc["design"] == "chapter-continuum"
    assert drc["params_sha256"] == params_sha256(DESIGN)
    assert drc["derived"]["length_mm"] == pytest.approx(11 * 20.0)
    assert {f["code"] for f in drc["findings"]} == {f"CR5{n:02d}" for n in range(1, 14)}


def test_every_step_reads_back_in_occt_with_positive_volume(bundle):
    import cadquery as cq
    from OCP.BRepCheck import BRepCheck_Analyzer

    for part in COUNTS:
        shape = cq.importers.importStep(str(bundle / f"print/{part}.step")).val()
        assert BRepCheck_Analyzer(shape.wrapped).IsValid(), part
        assert shape.Volume() > 0, part
        _, items = _read_3mf(bundle / f"print/{part}.3mf")
        ((name, material, _, verts, obj),) = items
        assert (name, material) == (part, MATERIAL[part])
        # two readers of two formats of one part agree on its volume (tessellation: < 1 %)
        assert _mesh_volume(obj, verts) == pytest.approx(shape.Volume(), rel=0.01), part


def test_spine_piece_step_spans_a_gap_and_two_half_discs(bundle):
    import cadquery as cq

    box = cq.importers.importStep(str(bundle / "print/spine.step")).val().BoundingBox()
    assert box.zlen == pytest.approx(10.0 + 2 * 4.5)  # the 10 mm gap and a 4.5 mm pin each side
    assert box.xlen == pytest.approx(DESIGN.spines.ligament_width, abs=1e-3)
    assert box.ylen == pytest.approx(7.6 + 1.2, abs=1e-3)  # the ring across, its wall included


def test_plates_copy_counts_materials_footprints_and_bed(bundle):
    from shapely.geometry import MultiPoint, box

    bom = _bom(bundle)
    bom_counts = {
        "disc": bom["Spine disc"],
        "base": bom["Base plate"],
        "spine": bom["Compressible spine piece"],
        "connector": bom["Tendon connector with cable tensioner"],
    }
    assert {k: int(v["quantity"]) for k, v in bom_counts.items()} == COUNTS
    copies: dict[str, int] = {}
    bed = box(0, 0, *BED)
    plates = _plates(bundle)
    assert [p.name for p in plates] == ["plate-flexible-1.3mf", "plate-rigid-1.3mf"]
    for plate in plates:
        _, items = _read_3mf(plate)
        assert len({material for _, material, *_ in items}) == 1, "one material per plate"
        feet = []
        for name, material, offset, verts, _ in items:
            assert material == MATERIAL[name]
            placed = verts + offset
            assert placed[:, 2].min() == pytest.approx(0, abs=1e-4), "on the bed"
            foot = MultiPoint(placed[:, :2]).convex_hull
            assert bed.contains(foot), f"{plate.name}: {name} leaves the bed"
            feet.append((name, foot))
            copies[name] = copies.get(name, 0) + 1
        for (a, fa), (b, fb) in itertools.combinations(feet, 2):
            assert fa.intersection(fb).area == 0, f"{plate.name}: {a} overlaps {b}"
    assert copies == COUNTS


def test_spines_lie_along_the_bed(bundle):
    _, items = _read_3mf(bundle / "print/plate-flexible-1.3mf")
    for _, _, _, verts, _ in items:
        size = verts.max(axis=0) - verts.min(axis=0)
        assert size[0] == pytest.approx(19.0) and size[2] == pytest.approx(3.2, abs=1e-3)


def test_the_link_packer_uses_as_many_beds_as_needed():
    """11 discs of 40 mm on a 100 mm bed (90 mm usable, 5 mm gaps): 2 x 2 a plate, so 3 plates,
    named as the link's (``plate-rigid-1`` ...)."""
    from shapely.geometry import box

    from fabkit.generators.mesh import Mesh
    from fabkit.generators.parts import Part
    from fabkit.generators.plates import mesh_footprints, plan_plates

    square = np.array([[0, 0, 0], [40, 0, 0], [40, 40, 0], [0, 40, 0], [20, 20, 5]], float)
    mesh = Mesh(square, np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]]))
    disc = Part("disc", "disc", "rigid", None, 11)
    plates = plan_plates(mesh_footprints([disc], {"disc": mesh}), (100.0, 100.0), spacing=5.0)
    assert [len(p.items) for p in plates] == [4, 4, 3]
    assert [p.name for p in plates] == ["plate-rigid-1", "plate-rigid-2", "plate-rigid-3"]
    for p in plates:
        feet = [box(i.dx, i.dy, i.dx + 40, i.dy + 40) for i in p.items]
        assert all(f.bounds[0] >= 5 and f.bounds[2] <= 95 for f in feet)
        assert all(i.angle == 0 for i in p.items), "a square bed turns nothing"
        assert all(a.intersection(b).area == 0 for a, b in itertools.combinations(feet, 2))
    with pytest.raises(ValueError, match=r"disc \(40.0 x 40.0 mm\) does not fit"):
        plan_plates(mesh_footprints([disc], {"disc": mesh}), (45.0, 45.0))


@pytest.mark.slicer
def test_prusaslicer_reads_every_plate(bundle):
    exe = shutil.which("prusa-slicer")
    if exe is None:
        pytest.skip("PrusaSlicer is not installed (prusa-slicer not on PATH)")
    for plate in _plates(bundle):
        _, items = _read_3mf(plate)
        out = subprocess.run(
            [exe, "--info", str(plate)], capture_output=True, text=True, timeout=300, check=True
        ).stdout
        # a PrusaSlicer project, as the link's plates: one object per part, a build item per copy
        blocks = out.split(f"[{plate.name}]")[1:]
        assert len(blocks) == len({name for name, *_ in items}), plate.name
        for block in blocks:
            info = dict(re.findall(r"^(\w+) = (.+)$", block, re.M))
            assert info["manifold"].strip() == "yes"
            assert float(info["size_x"]) <= max(BED) and float(info["size_y"]) <= max(BED)
            assert float(info["min_z"]) == pytest.approx(0, abs=1e-3)


def test_bom_against_the_design_by_hand(bundle):
    bom = _bom(bundle)
    n = DESIGN.tendons.count
    # The wire runs from the tip disc's top face down the stack (11 pitches of 20 mm above the
    # base plate's top face) into the base plate to its tube's end (the socket is 60 % of the
    # 8 mm plate from below), through the 250 mm tube and into the connector, with a crimp stop at
    # each end (test_fasteners.py measures the path on the parts).
    path = DESIGN.tendons.conduit_length + 11 * 20.0 + 0.4 * DESIGN.base.thickness
    wire_m = float(bom["Steel wire 0.5 mm"]["quantity"])
    assert wire_m >= n * (path + 2 * DESIGN.tendons.ferrule_length) / 1000
    assert wire_m <= n * (path + 60.0) / 1000
    assert float(bom["PTFE (Teflon) tube 2 mm OD x 1 mm ID"]["quantity"]) == pytest.approx(n * 0.25)
    hardware = {
        "NEMA 17 stepper motor with T8 lead screw": n,
        "T8 lead-screw nut (flanged)": n,
        "M3 x 10 socket head cap screw (ISO 4762)": 4 * n,
        "M3 x 5.7 heat-set insert": 4 * n,
        "M4 x 25 socket head cap screw (ISO 4762)": n,
        "M4 hex nut (ISO 4032)": n,
        "Wire rope stop (crimp ferrule) for 0.5 mm wire": 2 * n,  # at the tip and at the seat
        "Steel guide rod 3 mm": n,
        "M3 x 16 socket head cap screw (ISO 4762) and M3 nut (ISO 4032)": DESIGN.base.bolt_count,
        "M3 x 6 socket head cap screw (ISO 4762)": 4 * n,  # 4 per NEMA 17
    }
    for item, count in hardware.items():
        assert int(bom[item]["quantity"]) == count, item


def test_filament_is_the_print_model_below_the_solids(bundle):
    """Filament per material: the print model of the plates (issue 28: the BOM took the solids'
    254 g of PETG where PrusaSlicer lays 110 g at 15 % infill; tests/test_slicer_plates.py holds
    it to PrusaSlicer's), so below the written 3MF meshes' volumes x the copies x the density
    where there is infill to save: the discs, base and connectors; the thin spine pieces are
    walls through and through. The spine pieces' solid by a closed form: the ring, two pins, two
    collar tabs."""
    grams: dict[str, float] = {}
    for part, count in COUNTS.items():
        _, ((_, material, _, verts, obj),) = _read_3mf(bundle / f"print/{part}.3mf")
        grams[material] = grams.get(material, 0) + _mesh_volume(obj, verts) * count * DENSITY[material] / 1000
    bom = _bom(bundle)
    rigid, flexible = (float(bom[f"{m} filament"]["quantity"]) for m in ("PETG", "TPU 95A"))
    assert 0.3 * grams["PETG"] < rigid < 0.7 * grams["PETG"]
    assert 0.9 * grams["TPU 95A"] < flexible < 1.1 * grams["TPU 95A"]  # and the skirt
    s = DESIGN.spines
    ring = math.pi * s.ring_diameter * s.ligament_thickness * s.ligament_width
    pins = 2 * math.pi / 4 * s.section_diameter**2 * 4.5
    tabs = 2 * s.ligament_width * s.collar_width * (10.0 - s.ring_diameter - s.ligament_thickness) / 2
    assert grams["TPU 95A"] == pytest.approx(44 * (ring + pins + tabs) * 1.21 / 1000, rel=0.03)


def test_assembly_guide_pdf(bundle):
    from pypdf import PdfReader

    reader = PdfReader(bundle / "assembly-guide.pdf")
    pages = [p.extract_text() for p in reader.pages]
    assert len(pages) >= 6
    assert "Parts list" in pages[1] and "Print list" in pages[1]
    assert "print/plate-rigid-1.3mf" in pages[1] and "print/plate-flexible-1.3mf" in pages[1]
    headings = [
        "Step 1: Print the parts",
        "Step 2: Assemble the discs on the spines",
        "Step 3: Thread the tendons",
        "Step 4: Mount the connectors and tension the tendons",
    ]
    for heading in headings:
        where = [k for k, text in enumerate(pages) if heading in text]
        assert len(where) == 1, heading
        assert len(reader.pages[where[0]].images) >= 1, f"{heading}: no figure on its page"
    assert "Design-rule report" in pages[-1]
    assert len(reader.pages[0].images) >= 1
    assert reader.metadata.get("/Title", "").startswith("fabkit assembly guide")


def test_previews_are_pictures(bundle):
    from PIL import Image

    for png in (bundle / "previews").glob("*.png"):
        with Image.open(png) as image:
            assert image.size == (700, 700)
            assert len(np.unique(np.asarray(image.convert("L")))) > 10, png.name  # not blank


def test_bad_input_exits_2_and_writes_nothing(tmp_path, run_cli):
    bad = tmp_path / "bad.toml"
    bad.write_text('[discs]\ndiameter = "-4 mm"\n')
    target = tmp_path / "out"
    code, _, err = run_cli("control", "build", bad, "-o", target, "-q")
    assert code == 2
    assert "discs.diameter" in err and "-4" in err
    assert not target.exists() and list(tmp_path.iterdir()) == [bad]


def test_rule_errors_exit_1_and_a_foreign_folder_exits_3(tmp_path, run_cli):
    failing = tmp_path / "fails.toml"
    failing.write_text("[tendons]\nradius = 19.0\n")  # CR501: no web outside the tendon holes
    code, _, err = run_cli("control", "build", failing, "-o", tmp_path / "out", "-q")
    assert code == 1 and "CR501" in err and not (tmp_path / "out").exists()
    foreign = tmp_path / "notes"
    foreign.mkdir()
    (foreign / "keep.txt").write_text("mine")
    code, _, err = run_cli("control", "build", "chapter-continuum", "-o", foreign, "-q", "--only", "core")
    assert code == 3 and "not a fabkit bundle" in err
    assert [p.name for p in foreign.iterdir()] == ["keep.txt"]


def test_the_guide_gives_the_robots_length_by_its_model(bundle):
    """The guide's lengths are the printed stack's and the model's (audit 24, finding 5: it said
    the robot "keeps its 220 mm" under tension). By hand: each of the 11 sections shortens by
    c_spine times the force through it, the weight above it (w g (L - s), summed: (c / pitch) w g
    L^2 / 2) and, tensioned, the tendons' pull (4 x pretension through every section)."""
    import cadquery as cq
    from pypdf import PdfReader

    text = " ".join(p.extract_text() for p in PdfReader(bundle / "assembly-guide.pdf").pages)
    text = re.sub(r"\s+", " ", text)
    disc = cq.importers.importStep(str(bundle / "print" / "disc.step")).val().BoundingBox().zlen
    stack = (DESIGN.discs.count - 1) * (disc + DESIGN.discs.spacing)  # base top face to tip top face
    assert re.search(rf"The stack as printed is {stack:.0f} mm from the base plate's top face", text)
    c = D.section_compressibility_mm_per_n
    w_n_per_mm = D.line_density_g_per_mm * 1e-3 * DESIGN.solver.gravity
    sag = c / D.pitch_mm * w_n_per_mm * stack**2 / 2
    free = float(re.search(r"under its own weight the model gives (\d+\.\d) mm", text).group(1))
    assert free == pytest.approx(stack - sag, abs=0.1)
    pull = DESIGN.tendons.count * DESIGN.tendons.pretension
    taut = float(re.search(r"by the model, shortens to (\d+\.\d) mm", text).group(1))
    assert taut == pytest.approx(stack - sag - D.sections * c * pull, abs=0.1)
    assert "keep its" not in text
