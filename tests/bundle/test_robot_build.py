"""The whole robot (`fabkit robot build`, issue 27), built once by the real command and measured on
the files it writes: the assembly STEP read back by OCCT's XCAF reader, the BOM, the guide (pypdf),
the plates (lib3mf through PrusaSlicer where installed).

The expectations come from the robot file, the makers' sizes (Dynamixel MX-64: 40.2 x 61.1 x 41 mm,
a 28 x 3 mm horn with M2.5 threads on 22 mm; 51106: d 30, D 47, H 11 mm), the printer's fit
clearance and the robot's points from its kinematics (:func:`fabkit.api.load_robot`), never from
the numbers the parts were made from.
"""

from __future__ import annotations

import csv
import itertools
import math
import re
from pathlib import Path

import numpy as np
import pytest

from fabkit.api import load_robot
from fabkit.params import LinkDesign
from fabkit.params.load import validate
from tests.own_process import fabkit_in_own_process
from tests.print_faces import bed_area, overhangs
from tests.slicer import needs_slicer
from tests.step_files import common_volume, named_solids, volume

pytestmark = pytest.mark.cad

ROBOT, SPEC, _ = load_robot(None)
LINK = validate(LinkDesign, {}, "default design")  # the built-in robot's link takes the default design
FIT = LINK.printer.fit_clearance
SERVO = (61.1, 40.2, 41.0)  # MX-64 body: length, width, depth along the shaft (ROBOTIS e-manual)
HORN = (28.0, 3.0, 22.0)  # diameter, thickness, screw circle (HN05-N102)
BEARING = (30.0, 47.0, 11.0)  # 51106: d, D, H (ISO 104)
PRINTED = {
    "base-plate",
    "base-housing",
    "base-flange",
    "distal-housing",
    "distal-cover",
    "distal-end",
    "distal-tip",
}
BOUGHT = {"base-servo", "base-bearing", "distal-servo", "distal-bearing", "distal-tube"}
LINK_ENDS = {"proximal-termination", "distal-termination"}


@pytest.fixture(scope="module")
def bundle(tmp_path_factory) -> Path:
    """Built once by the real command in its own process (its workers must not inherit this
    session's OCCT threads)."""
    target = tmp_path_factory.mktemp("robot") / "robot"
    fabkit_in_own_process("robot", "build", "-o", str(target), "-q")
    return target


@pytest.fixture(scope="module")
def solids(bundle):
    return named_solids(bundle / "print" / "robot-assembly.step")


@pytest.fixture(scope="module")
def bom(bundle) -> list[dict]:
    with (bundle / "bom.csv").open(newline="") as f:
        return list(csv.DictReader(f))


# --- frames and shapes -------------------------------------------------------------------------


def joint_frames() -> dict[str, np.ndarray]:
    """(4, 4) base frame -> each joint's frame: z the joint's axis, origin on it. Joint 1: the base
    axis through P1. Joint 2: the axis P3 -> P4, origin at its point J nearest the link's end
    tangent line (the centre of P3 and P4), x from J away from the end effector P5."""
    p = ROBOT.points
    j1 = np.eye(4)
    z = (p[4] - p[3]) / np.linalg.norm(p[4] - p[3])
    j = (p[3] + p[4]) / 2
    x = -(p[5] - j) / np.linalg.norm(p[5] - j)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = x, np.cross(z, x), z, j
    return {"base": j1, "distal": m}


def moved(shape, m: np.ndarray):
    """``shape`` moved by the rigid transform ``m`` (4, 4)."""
    from OCP.gp import gp_Trsf
    from OCP.TopLoc import TopLoc_Location

    t = gp_Trsf()
    t.SetValues(*(float(m[i, k]) for i in range(3) for k in range(4)))
    return shape.Moved(TopLoc_Location(t))


def in_frame(shape, frame: np.ndarray):
    return moved(shape, np.linalg.inv(frame))


def shifted(shape, dx: float, dy: float, dz: float = 0.0):
    m = np.eye(4)
    m[:3, 3] = (dx, dy, dz)
    return moved(shape, m)


def box(shape) -> tuple[float, ...]:
    from OCP.Bnd import Bnd_Box
    from OCP.BRepBndLib import BRepBndLib

    b = Bnd_Box()
    BRepBndLib.AddOptimal_s(shape, b, False, False)
    return b.Get()


def block(lo, hi):
    """A box from corner ``lo`` to corner ``hi`` (3,), mm."""
    from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox
    from OCP.gp import gp_Pnt

    return BRepPrimAPI_MakeBox(gp_Pnt(*map(float, lo)), gp_Pnt(*map(float, hi))).Shape()


def common(a, b):
    from OCP.BRepAlgoAPI import BRepAlgoAPI_Common

    op = BRepAlgoAPI_Common(a, b)
    op.Build()
    return op.Shape()


def cylinder(base, direction, radius: float, length: float):
    """A solid cylinder from ``base`` (3,) along the unit ``direction`` (3,), mm."""
    from OCP.BRepPrimAPI import BRepPrimAPI_MakeCylinder
    from OCP.gp import gp_Ax2, gp_Dir, gp_Pnt

    ax = gp_Ax2(gp_Pnt(*map(float, base)), gp_Dir(*map(float, direction)))
    return BRepPrimAPI_MakeCylinder(ax, radius, length).Shape()


def cylinder_axes(shape, radius: float, tol: float = 1e-3) -> list[tuple[np.ndarray, np.ndarray]]:
    """(point, unit direction) of every cylindrical face of ``shape`` of ``radius``."""
    from OCP.BRepAdaptor import BRepAdaptor_Surface
    from OCP.GeomAbs import GeomAbs_Cylinder
    from OCP.TopAbs import TopAbs_FACE
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS

    out = []
    exp = TopExp_Explorer(shape, TopAbs_FACE)
    while exp.More():
        surf = BRepAdaptor_Surface(TopoDS.Face_s(exp.Current()))
        if surf.GetType() == GeomAbs_Cylinder and abs(surf.Cylinder().Radius() - radius) < tol:
            ax = surf.Cylinder().Axis()
            loc, d = ax.Location(), ax.Direction()
            out.append((np.array([loc.X(), loc.Y(), loc.Z()]), np.array([d.X(), d.Y(), d.Z()])))
        exp.Next()
    return out


def line_distance(point, direction, p0, p1) -> tuple[float, float]:
    """(distance of ``point`` from the line p0 p1, angle of ``direction`` to it in rad)."""
    u = (p1 - p0) / np.linalg.norm(p1 - p0)
    off = point - p0
    dist = float(np.linalg.norm(off - (off @ u) * u))
    return dist, math.acos(min(1.0, abs(float(direction @ u))))


def hits(solids, tool, but=()) -> dict[str, float]:
    """The solids (except ``but``) that ``tool`` shares volume with, and how much (mm3)."""
    out = {}
    for name, s in solids.items():
        if name in but:
            continue
        v = common_volume(s, tool)
        if v > 1e-4:
            out[name] = v
    return out


# --- the files ---------------------------------------------------------------------------------


def test_every_part_is_written_in_every_format(bundle):
    for name in PRINTED:
        for ext in ("step", "3mf", "stl"):
            assert (bundle / "print" / f"{name}.{ext}").stat().st_size > 0, (name, ext)
    assert list((bundle / "print").glob("plate-rigid-*.3mf"))
    for f in ("bom.csv", "assembly-guide.pdf", "drc.json", "manifest.json", "print/robot-assembly.glb"):
        assert (bundle / f).stat().st_size > 0, f
    assert (bundle / "previews" / "robot.png").stat().st_size > 0


def test_the_chapter_robot_passes_every_robot_rule(bundle):
    import json

    drc = json.loads((bundle / "drc.json").read_text())
    codes = {f["code"] for f in drc["findings"]}
    assert codes == {f"RB60{n}" for n in range(1, 8)}
    assert all(f["passed"] for f in drc["findings"])


# --- the assembly, read back -------------------------------------------------------------------


def test_assembly_holds_every_named_solid_valid(solids):
    from OCP.BRepCheck import BRepCheck_Analyzer

    assert set(solids) == PRINTED | BOUGHT | LINK_ENDS
    for name, s in solids.items():
        assert BRepCheck_Analyzer(s).IsValid(), name
        assert volume(s) > 0, name


def test_no_two_solids_share_volume(solids):
    names = sorted(solids)
    boxes = {n: box(solids[n]) for n in names}
    for a, b in itertools.combinations(names, 2):
        ba, bb = boxes[a], boxes[b]
        if any(ba[i + 3] < bb[i] or bb[i + 3] < ba[i] for i in range(3)):
            continue
        assert common_volume(solids[a], solids[b]) < 1e-3, (a, b)


@pytest.mark.parametrize("joint", ["base", "distal"])
def test_servo_is_the_makers_body_and_slides_in_its_pocket_with_the_fit_clearance(solids, joint):
    frame = joint_frames()[joint]
    servo = in_frame(solids[f"{joint}-servo"], frame)
    housing = in_frame(solids[f"{joint}-housing"], frame)
    b = box(servo)
    assert b[5] - b[2] == pytest.approx(SERVO[2] + HORN[1], abs=1e-3)
    body = box(
        common(servo, block((b[0] - 1, b[1] - 1, b[2] - 1), (b[3] + 1, b[4] + 1, b[2] + SERVO[2] - 1)))
    )
    assert sorted([body[3] - body[0], body[4] - body[1]], reverse=True) == pytest.approx(SERVO[:2], abs=1e-3)
    for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1)):
        assert common_volume(shifted(servo, (FIT - 0.02) * dx, (FIT - 0.02) * dy), housing) < 1e-4
        assert common_volume(shifted(servo, (FIT + 0.05) * dx, (FIT + 0.05) * dy), housing) > 1e-3


@pytest.mark.parametrize("joint", ["base", "distal"])
def test_bearing_fits_its_seat_and_the_spigot_its_bore(solids, joint):
    frame = joint_frames()[joint]
    bearing = in_frame(solids[f"{joint}-bearing"], frame)
    housing = in_frame(solids[f"{joint}-housing"], frame)
    output = in_frame(solids["base-flange" if joint == "base" else "distal-end"], frame)
    b = box(bearing)
    assert (b[3] - b[0], b[4] - b[1], b[5] - b[2]) == pytest.approx(
        (BEARING[1], BEARING[1], BEARING[2]), abs=1e-3
    )
    assert [r for r in (BEARING[0] / 2,) if cylinder_axes(bearing, r)]  # its bore, as the catalogue
    for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1)):
        # the seat holds it radially with the fit clearance, the spigot turns in its bore
        assert common_volume(shifted(bearing, (FIT - 0.02) * dx, (FIT - 0.02) * dy), housing) < 1e-4
        assert common_volume(shifted(bearing, (FIT + 0.05) * dx, (FIT + 0.05) * dy), housing) > 1e-3
        assert common_volume(shifted(output, (FIT - 0.02) * dx, (FIT - 0.02) * dy), bearing) < 1e-4
        assert common_volume(shifted(output, (FIT + 0.05) * dx, (FIT + 0.05) * dy), bearing) > 1e-3
    # the bearing carries the output: it rests on the seat and the output rests on it
    assert common_volume(shifted(bearing, 0, 0, -0.05), housing) > 1e-3
    assert common_volume(shifted(output, 0, 0, -0.05), bearing) > 1e-3


def _screw_length(bom, pattern: str) -> float:
    row = next(r for r in bom if re.search(pattern, r["item"]))
    return float(re.search(r" x (\d+(?:\.\d+)?) mm", row["item"]).group(1))


@pytest.mark.parametrize("joint", ["base", "distal"])
def test_horn_screws_pass_the_print_and_engage_the_horns_threads(solids, bom, joint):
    """Each M2.5 screw (the BOM's length) from the horn's face, where its tip is at the bottom
    of the horn's 3 mm threads, passes the printed part without touching it, its head has room
    and its thread is in the horn over the horn's thickness."""
    frame = joint_frames()[joint]
    length = _screw_length(bom, r"M2\.5")
    servo = in_frame(solids[f"{joint}-servo"], frame)
    horn_top = box(servo)[5]
    local = {n: in_frame(s, frame) for n, s in solids.items()}
    r = HORN[2] / 2
    for k in range(4):
        a = math.pi / 4 + k * math.pi / 2
        tip = np.array([r * math.cos(a), r * math.sin(a), horn_top - HORN[1]])
        screw = cylinder(tip, (0, 0, 1), 1.25, length)
        found = hits(local, screw)
        assert set(found) == {f"{joint}-servo"}, found
        assert found[f"{joint}-servo"] == pytest.approx(math.pi * 1.25**2 * HORN[1], rel=0.02)
        head = cylinder(tip + [0, 0, length], (0, 0, 1), 4.5 / 2, 2.5)  # ISO 4762 M2.5 head
        assert hits(local, head) == {}


def test_termination_bolts_pass_into_the_joints(solids):
    """The link's bolts (its BOM's M3 x terminations.bolt_length) along the axes of the
    terminations' own bolt holes, read back from the file, from the top of each termination's
    flange towards the joint: nothing in their way, the head's seat free."""
    t = LINK.terminations
    for end in ("proximal", "distal"):
        term = solids[f"{end}-termination"]
        axes = cylinder_axes(term, t.bolt_diameter / 2)
        assert len({tuple(np.round(p - (p @ d) * d, 3)) for p, d in axes}) >= t.bolt_count
        seen = set()
        for p, d in axes:
            key = tuple(np.round(p - (p @ d) * d, 3))
            if key in seen:
                continue
            seen.add(key)
            # the flange's top: the termination's mounting face (on the joint) plus its thickness
            face = _mounting_face_point(solids, end, p, d)
            down = _towards_joint(end)
            head = face - down * t.flange_thickness
            bolt = cylinder(head, down, t.bolt_thread / 2, t.bolt_length)
            assert hits(solids, bolt) == {}, (end, key)


def _towards_joint(end: str) -> np.ndarray:
    """From a termination into its joint: down the base axis, or from the link's end towards
    joint 2's axis (the link's end tangent)."""
    if end == "proximal":
        return np.array([0.0, 0.0, -1.0])
    return -joint_frames()["distal"][:3, 0]


def _mounting_face_point(solids, end: str, p: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Where the hole's axis meets the joint's mounting face: joint 1's flange top at
    base.height; joint 2's plate distal.joint_offset from its axis along the link's end tangent."""
    frames = joint_frames()
    if end == "proximal":
        z = SPEC.base.height
        return p + d * (z - p[2]) / d[2]
    m = frames["distal"]
    x_axis, origin = m[:3, 0], m[:3, 3]
    s = (SPEC.distal.joint_offset - (p - origin) @ x_axis) / (d @ x_axis)
    return p + d * s


def test_closing_bolts_pass_plate_and_cover_into_the_housings(solids, bom):
    """The M3 bolts (the BOM's length) up through the base plate and the cover from their heads'
    counterbores into the housings' inserts: nothing in their way."""
    length = _screw_length(bom, r"bolt M3 x")
    for joint, plate in (("base", "base-plate"), ("distal", "distal-cover")):
        frame = joint_frames()[joint]
        local = {n: in_frame(s, frame) for n, s in solids.items()}
        housing_axes = cylinder_axes(local[f"{joint}-housing"], 2.0)  # the M3 x 5.7 inserts' bores
        bottom = box(local[plate])[2]
        heads = {tuple(np.round(p[:2], 3)) for p, d in housing_axes if abs(abs(d[2]) - 1) < 1e-9}
        assert len(heads) == 4
        for x, y in heads:
            # the head in its counterbore: the plate's lower face less the counterbore's depth
            seat = _counterbore_top(local[plate], x, y, bottom)
            bolt = cylinder((x, y, seat), (0, 0, 1), 1.5, length)
            assert hits(local, bolt) == {}, (joint, x, y)


def _counterbore_top(plate, x: float, y: float, bottom: float) -> float:
    """The counterbore's top (the head's seat) under (x, y): probed upwards in 0.1 mm steps."""
    z = bottom
    while common_volume(plate, cylinder((x, y, z), (0, 0, 1), 2.9, 0.1)) < 1e-4:
        z += 0.1
    return z


def test_joint_axes_and_reach_are_the_robot_files(solids):
    """On the file: joint 1's spigot turns about the base axis P1 P2 and its flange face is at
    base.height; joint 2's spigot about P3 P4, its mounting plate distal.joint_offset from that
    axis; the tip's outer face centre is P5, distal.reach from the axis; all within 0.1 mm."""
    p = ROBOT.points
    spigot = BEARING[0] / 2 - FIT
    (pt, d), *_ = cylinder_axes(solids["base-flange"], spigot)
    dist, angle = line_distance(pt, d, p[1], p[2])
    assert dist < 0.1 and angle < 1e-4
    assert box(solids["base-flange"])[5] == pytest.approx(SPEC.base.height, abs=0.1)
    assert box(solids["proximal-termination"])[2] == pytest.approx(SPEC.base.height, abs=0.1)
    (pt, d), *_ = cylinder_axes(solids["distal-end"], spigot)
    dist, angle = line_distance(pt, d, p[3], p[4])
    assert dist < 0.1 and angle < 1e-4
    frame = joint_frames()["distal"]
    housing = box(in_frame(solids["distal-housing"], frame))
    assert housing[3] == pytest.approx(SPEC.distal.joint_offset, abs=0.1)
    assert box(in_frame(solids["distal-termination"], frame))[0] == pytest.approx(
        SPEC.distal.joint_offset, abs=0.1
    )
    tip = box(in_frame(solids["distal-tip"], frame))
    face = np.array([tip[0], (tip[1] + tip[4]) / 2, (tip[2] + tip[5]) / 2, 1.0])
    world = frame @ face
    assert np.linalg.norm(world[:3] - p[5]) < 0.1
    assert line_distance(world[:3], np.array([1.0, 0, 0]), p[3], p[4])[0] == pytest.approx(
        SPEC.distal.reach, abs=0.1
    )


def test_tube_in_the_bom_is_the_tube_in_the_assembly(solids, bom):
    row = next(r for r in bom if "tube" in r["item"])
    frame = joint_frames()["distal"]
    b = box(in_frame(solids["distal-tube"], frame))
    assert float(row["quantity"]) == pytest.approx(b[3] - b[0], abs=0.05)
    assert (b[4] - b[1], b[5] - b[2]) == pytest.approx((SPEC.parts.tube_diameter,) * 2, abs=1e-3)


# --- the other files ---------------------------------------------------------------------------


def test_guide_has_every_step_with_figures(bundle):
    from pypdf import PdfReader

    reader = PdfReader(bundle / "assembly-guide.pdf")
    text = "\n".join(page.extract_text() for page in reader.pages)
    for k in range(1, 6):
        assert f"Step {k}:" in text
    assert "MX-64" in text and "51106" in text
    images = sum(len(page.images) for page in reader.pages)
    assert images >= 5


@needs_slicer
def test_prusaslicer_slices_every_plate_and_agrees_with_the_bom(bundle, bom):
    from fabkit.slicing import slice_3mf

    total = 0.0
    for plate in sorted((bundle / "print").glob("plate-rigid-*.3mf")):
        result = slice_3mf(plate.read_bytes(), "rigid")
        assert result.layers > 0 and sum(result.filament_g) > 0, plate.name
        total += sum(result.filament_g)
    row = next(r for r in bom if r["category"] == "printed")
    assert total == pytest.approx(float(row["quantity"]), rel=0.10)


# --- bad input -----------------------------------------------------------------------------------


def test_bad_robot_file_exits_2_and_writes_nothing(run_cli, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[parts]\nservo_width = -1\n")
    out = tmp_path / "out"
    rc, _, err = run_cli("robot", "build", bad, "-o", out)
    assert rc == 2 and "parts.servo_width" in err and "Traceback" not in err
    assert not out.exists()


def test_robot_failing_its_rules_exits_1_and_writes_nothing(run_cli, tmp_path):
    low = tmp_path / "low.toml"
    low.write_text("[base]\nheight = 50.0\n")
    out = tmp_path / "out"
    rc, _, err = run_cli("robot", "build", low, "-o", out)
    assert rc == 1 and "RB603" in err and "Traceback" not in err
    assert not out.exists()


# --- the robot description with the built parts --------------------------------------------------

RIGID_KG_MM3 = LINK.materials.rigid.density * 1e-6


def test_robot_description_weighs_the_built_parts(bundle, solids):
    """The bundle's URDF (read by yourdfpy) and MJCF (MuJoCo): the base and the distal link weigh
    what their solids in the assembly STEP weigh, by OCCT's volumes: printed parts at the rigid
    material's density, the servo at the maker's 135 g, the bearing a steel ring, the tube
    polypropylene; tool0 is P5 at the configured joint angles."""
    mujoco = pytest.importorskip("mujoco")
    yourdfpy = pytest.importorskip("yourdfpy")

    steel, pp = 7.85e-6, SPEC.parts.tube_density * 1e-6

    def printed(*names):
        return sum(volume(solids[n]) for n in names) * RIGID_KG_MM3

    base = printed("base-plate", "base-housing") + 0.135 + volume(solids["base-bearing"]) * steel
    distal = printed("distal-end", "distal-tip") + volume(solids["distal-tube"]) * pp
    ring = math.pi / 4 * (BEARING[1] ** 2 - BEARING[0] ** 2) * BEARING[2] * steel
    assert volume(solids["base-bearing"]) * steel == pytest.approx(ring, rel=1e-6)

    urdf = yourdfpy.URDF.load(str(bundle / "description" / "chapter-robot.urdf"))
    masses = {name: link.inertial.mass for name, link in urdf.link_map.items() if link.inertial is not None}
    assert masses["base_link"] == pytest.approx(base, rel=0.01)
    assert masses["distal_link"] == pytest.approx(distal, rel=0.01)
    moving = printed("base-flange", "distal-housing", "distal-cover") + 0.135 + ring
    assert masses["malleable_link"] > moving
    urdf.update_cfg(np.array(ROBOT.joint_angles()))
    tool = urdf.get_transform("tool0", "base_link")[:3, 3] * 1e3
    assert np.linalg.norm(tool - ROBOT.points[5]) < 0.1

    model = mujoco.MjModel.from_xml_path(str(bundle / "description" / "chapter-robot.xml"))
    by_name = {model.body(i).name: float(model.body_mass[i]) for i in range(model.nbody)}
    assert by_name["distal_link"] == pytest.approx(masses["distal_link"], rel=1e-9)
    assert by_name["malleable_link"] == pytest.approx(masses["malleable_link"], rel=1e-9)


def test_every_printed_part_stands_on_a_flat_face(bundle):
    """Each part's 3MF, read back by trimesh, rests on a face of at least 1 cm2 (a first layer a
    printer holds): the faces at its lowest height that face the bed."""
    import trimesh

    for path in sorted((bundle / "print").glob("*.3mf")):
        if path.name.startswith("plate-") or path.name.startswith("robot-"):
            continue
        area = bed_area(trimesh.load(path, force="mesh"))
        assert area >= 100.0, f"{path.name} rests on {area:.1f} mm2"


BED_LAYER = 0.01
"""Facets whose centroid is this close to the bed are on it: no support under them."""


def _resting_support(mesh) -> tuple[float, float]:
    """(mm2 on the bed, mm3 of support) of a mesh as it stands (:mod:`tests.print_faces`)."""
    return bed_area(mesh), overhangs(mesh, BED_LAYER)[1]


def test_every_printed_part_rests_on_the_face_that_needs_the_least_support(bundle):
    """Each part's 3MF as written, against the same mesh on each other face of its box (turned
    by trimesh): none that rests on 1 cm2 needs less support (2 %: a part turned over onto the
    same face)."""
    import trimesh

    turns = [((1, 0, 0), 90), ((1, 0, 0), 180), ((1, 0, 0), 270), ((0, 1, 0), 90), ((0, 1, 0), 270)]
    for name in sorted(PRINTED):
        mesh = trimesh.load(bundle / "print" / f"{name}.3mf", force="mesh")
        _, written = _resting_support(mesh)
        for axis, degrees in turns:
            other = mesh.copy().apply_transform(
                trimesh.transformations.rotation_matrix(math.radians(degrees), axis)
            )
            bed, support = _resting_support(other)
            if bed >= 100.0:
                assert written <= 1.02 * support + 1.0, (name, axis, degrees, written, support)


def test_the_plates_turn_the_slicers_support_on_for_the_parts_that_need_it(bundle):
    """The parts whose overhangs (measured here) need support have PrusaSlicer's support on in
    their plate, the others not, and the print list says which."""
    import zipfile
    from xml.etree import ElementTree

    import trimesh
    from pypdf import PdfReader

    need = {
        name
        for name in PRINTED
        if _resting_support(trimesh.load(bundle / "print" / f"{name}.3mf", force="mesh"))[1] > 100.0
    }
    assert need and need != PRINTED
    seen = set()
    for plate in sorted((bundle / "print").glob("plate-*.3mf")):
        with zipfile.ZipFile(plate) as z:
            config = z.read("Metadata/Slic3r_PE_model.config").decode()
        for obj in ElementTree.fromstring(config).findall("object"):
            meta = {m.get("key"): m.get("value") for m in obj.findall("metadata")}
            assert (meta.get("support_material") == "1") == (meta["name"] in need), meta["name"]
            seen.add(meta["name"])
    assert seen == PRINTED
    text = " ".join(
        " ".join(page.extract_text().split()) for page in PdfReader(bundle / "assembly-guide.pdf").pages
    )
    assert text.count("needs supports") >= len(need) and "no support" in text
