"""The two STEP assemblies read back as a CAD tool reads them (issue 9): OCCT's XCAF reader, the
one FreeCAD uses, walks the assembly tree; every named body must be there, at the place the design's
own numbers put it, with the model's volume. The repeated bodies are instances of one product each
(one disc, one beam pair per ligament angle, each end support), so the file holds each solid once.

Expected places are worked out here from the parameters: the pre-assembled spine stands on its
proximal end support (z = 0), the first gap above it, then disc, gap, disc...: disc k spans
``e + G + (k - 1) p`` to that plus ``h``, with pitch ``p = h + G`` (h segment height, G neutral gap,
e end-support height); the beam pair of gap g at angle a has its centre of mass on the gap's
mid-plane ``e + g p + G / 2``, on the radial line at azimuth ``2 pi a / L``.
"""

from __future__ import annotations

import math
import re
import subprocess

import pytest

from fabkit.params import load_preset
from tests.slicer import needs_slicer
from tests.step_files import step_tree

pytestmark = pytest.mark.cad

PRESETS = ["tutorial", "chapter"]


def volume_and_centre(shape):
    from OCP.BRepGProp import BRepGProp
    from OCP.GProp import GProp_GProps

    props = GProp_GProps()
    BRepGProp.VolumeProperties_s(shape, props)
    c = props.CentreOfMass()
    return props.Mass(), (c.X(), c.Y(), c.Z())


def box(shape):
    from OCP.Bnd import Bnd_Box
    from OCP.BRepBndLib import BRepBndLib

    b = Bnd_Box()
    BRepBndLib.AddOptimal_s(shape, b, False, False)
    return b.Get()


def sheath_inner(design) -> float:
    """The inner membrane's diameter by hand: phi - n t - 2 t_m, n = floor((h + 2L) cos(alpha) / d)."""
    f = design.flaps
    alpha = math.asin(f.strip_curvature / 360)
    n = math.floor((f.central_strip_height + 2 * f.flap_length) * math.cos(alpha) / f.slot_hole_distance)
    return f.diameter - n * f.sheet_thickness - 2 * design.membranes.thickness


def expected_spine(design, dz: float = 0.0) -> dict[str, dict]:
    """Name -> the z range (rigid bodies) or the gap's mid-plane and azimuth (beam pairs) and the
    product it repeats, the spine standing at ``dz``."""
    s = design.spine
    h, gap, e, n, per = s.segment_height, s.neutral_gap, s.end_support, s.segment_count, s.ligaments_per_gap
    p = h + gap
    out = {"end-support-proximal": {"z": (dz, dz + e), "product": "end-support-proximal"}}
    for k in range(1, n + 1):
        z0 = dz + e + gap + (k - 1) * p
        out[f"disc-{k:02d}"] = {"z": (z0, z0 + h), "product": "disc"}
    top = dz + e + n * h + (n + 1) * gap
    out["end-support-distal"] = {"z": (top, top + e), "product": "end-support-distal"}
    for j in range((n + 1) * per):
        g, a = divmod(j, per)
        out[f"ligament-{j + 1:02d}"] = {
            "mid": dz + e + g * p + gap / 2,
            "azimuth": 2 * math.pi * a / per,
            "product": f"beam-pair-{a}",
        }
    return out


def check_spine(found: dict, design, dz: float, model_volumes: dict[str, float]) -> None:
    s = design.spine
    want = expected_spine(design, dz)
    assert set(found) == set(want)
    # each solid once: two end supports, one disc, one beam pair per ligament angle
    assert len({product for _, product in found.values()}) == 3 + s.ligaments_per_gap
    for name, (shape, product) in found.items():
        w = want[name]
        assert product == w["product"], name
        vol, (cx, cy, cz) = volume_and_centre(shape)
        assert vol == pytest.approx(model_volumes[name], rel=1e-9), name
        if "z" in w:
            xmin, ymin, zmin, xmax, ymax, zmax = box(shape)
            assert (zmin, zmax) == pytest.approx(w["z"], abs=1e-6), name
            # the discs' rim reaches the inner membrane less 0.5 mm; the end supports keep D_s
            r = (sheath_inner(design) - 1.0) / 2 if product == "disc" else s.segment_diameter / 2
            assert (xmin, ymin, xmax, ymax) == pytest.approx((-r, -r, r, r), abs=1e-6), name
            assert (cx, cy) == pytest.approx((0.0, 0.0), abs=1e-6), name  # 120 deg symmetric seats
            if product == "disc":  # seats in both faces, alike turned over
                assert cz == pytest.approx(sum(w["z"]) / 2, abs=1e-6), name
        else:
            assert cz == pytest.approx(w["mid"], abs=1e-6), name
            assert math.atan2(cy, cx) % (2 * math.pi) == pytest.approx(w["azimuth"], abs=1e-6), name
    assert sum(volume_and_centre(shape)[0] for shape, _ in found.values()) == pytest.approx(
        sum(model_volumes.values()), rel=1e-9
    )


@pytest.fixture(scope="module")
def spine_volumes():
    from fabkit.generators.parts import spine_assembly

    out = {}
    for preset in PRESETS:
        assembly = spine_assembly(load_preset(preset))
        out[preset] = {b.name: volume_and_centre(b.solid.wrapped)[0] for b in assembly.bodies}
    return out


@pytest.mark.parametrize("preset", PRESETS)
def test_spine_assembly_step_has_every_body_in_place(preset, print_bundles, spine_volumes):
    found = step_tree(print_bundles[preset] / "print" / "spine-assembly.step")
    check_spine(found, load_preset(preset), 0.0, spine_volumes[preset])


@pytest.mark.parametrize("preset", PRESETS)
def test_link_assembly_step_has_the_spine_bodies_in_place(preset, print_bundles, spine_volumes):
    """The link's spine is a sub-assembly of the same instances, standing on the proximal
    termination's socket floor: ``terminations.length`` up, less the end support in the socket."""
    design = load_preset(preset)
    tree = step_tree(print_bundles[preset] / "print" / "link-assembly.step")
    top = {k for k in tree if "/" not in k}
    assert top == {
        "termination-proximal",
        "termination-distal",
        "spine",
        "layers",
        "membrane-inner",
        "membrane-outer",
    }
    spine = {k.removeprefix("spine/"): v for k, v in tree.items() if k.startswith("spine/")}
    dz = design.terminations.length - design.spine.end_support
    check_spine(spine, design, dz, spine_volumes[preset])


def test_the_repeated_bodies_are_written_once(print_bundles):
    """The file holds one B-rep per product: the tutorial's 61 bodies are 6 solids (the file was
    6.5 MB with every body written out)."""
    design = load_preset("tutorial")
    s = design.spine
    data = (print_bundles["tutorial"] / "print" / "spine-assembly.step").read_text()
    solids = len(re.findall(r"=\s*MANIFOLD_SOLID_BREP\(", data))
    assert solids == 3 + s.ligaments_per_gap
    bodies = s.segment_count + 2 + (s.segment_count + 1) * s.ligaments_per_gap
    assert len(re.findall(r"=\s*NEXT_ASSEMBLY_USAGE_OCCURRENCE\(", data)) == bodies


@needs_slicer
def test_prusaslicer_imports_the_spine_assembly_step(print_bundles, spine_volumes):
    """PrusaSlicer reads the instanced STEP as one object with every body a part, standing on the
    proximal end support, as tall as the spine and with its volume (a mesh: within 0.1 %)."""
    s = load_preset("tutorial").spine
    run = subprocess.run(
        ["prusa-slicer", "--info", str(print_bundles["tutorial"] / "print" / "spine-assembly.step")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    info = dict(re.findall(r"^(\w+) = +(\S+)$", run.stdout, re.M))
    assert int(info["number_of_parts"]) == s.segment_count + 2 + (s.segment_count + 1) * s.ligaments_per_gap
    assert info["manifold"] == "yes"
    height = 2 * s.end_support + s.segment_count * s.segment_height + (s.segment_count + 1) * s.neutral_gap
    assert float(info["min_z"]) == pytest.approx(0.0, abs=1e-4)
    assert float(info["size_z"]) == pytest.approx(height, abs=1e-4)
    assert float(info["volume"]) == pytest.approx(sum(spine_volumes["tutorial"].values()), rel=1e-3)


def test_the_spine_pickles_its_repeated_bodies_once():
    """Between the build's workers the spine travels pickled: every body comes back at its place
    with its volume, the repeated ones still sharing one B-rep (so written once in the STEP)."""
    import pickle

    from fabkit.derived import derive
    from fabkit.generators.assembly import link_assembly
    from fabkit.generators.parts import spine_assembly

    design = load_preset("tutorial")
    assembly = spine_assembly(design)
    back = pickle.loads(pickle.dumps(assembly))
    assert [b.name for b in back.bodies] == [b.name for b in assembly.bodies]
    for old, new in zip(assembly.bodies, back.bodies, strict=True):
        assert box(new.solid.wrapped) == pytest.approx(box(old.solid.wrapped), abs=1e-9), old.name
        assert volume_and_centre(new.solid.wrapped)[0] == pytest.approx(
            volume_and_centre(old.solid.wrapped)[0]
        )
    discs = [b.solid.wrapped for b in back.bodies if b.template == "disc"][1:]
    assert all(d.IsPartner(discs[0]) for d in discs)
    spine = next(p for p in link_assembly(design, derive(design), None, back) if p.name == "spine")
    again = pickle.loads(pickle.dumps(spine))
    assert [b.name for b in again.bodies] == [b.name for b in back.bodies]
    for old, new in zip(back.bodies, again.bodies, strict=True):
        assert box(new.solid.wrapped) == pytest.approx(box(old.solid.wrapped), abs=1e-9), old.name


@pytest.mark.parametrize("preset", PRESETS)
def test_discs_carry_the_inner_membrane(print_bundles, preset):
    """Issue 23, item 4: in the written link assembly every disc's rim comes within 1 mm of the
    inner membrane and does not touch it; the clearance is the one the design rule reports
    (SP215), and the inner membrane's radius the one the layer stack gives, phi/2 - n t/2 - t_m."""
    from OCP.BRepExtrema import BRepExtrema_DistShapeShape

    from fabkit.derived import derive

    design = load_preset(preset)
    d = derive(design)
    membrane_r = sheath_inner(design) / 2
    tree = step_tree(print_bundles[preset] / "print" / "link-assembly.step")
    membrane = tree["membrane-inner"][0]
    discs = [shape for name, (shape, _) in tree.items() if re.fullmatch(r"spine/disc-\d\d", name)]
    assert len(discs) == design.spine.segment_count
    for disc in discs:
        x0, y0, _, x1, y1, _ = box(disc)
        rim = max(x1 - x0, y1 - y0) / 2
        gap = BRepExtrema_DistShapeShape(disc, membrane).Value()
        assert 0.0 < gap <= 1.0
        assert gap == pytest.approx(membrane_r - rim, abs=0.02)
        assert gap == pytest.approx(d.sheath_support_clearance_mm, abs=0.02)
