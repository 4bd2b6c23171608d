"""The parts assemble with the fasteners the BOM lists (issue 24, items 3 and 4), measured on the
written STEP files against the standards' dimensions, stated here from the standards themselves:

- ISO 4032:2012 hexagon nuts: M3 s = 5.5 mm, m = 2.4 mm; M4 s = 7.0 mm, m = 3.2 mm, e_min = 7.66 mm
  (width across flats, height, width across corners).
- ISO 273:1979 clearance holes, medium series: M3 3.4 mm, M4 4.5 mm.
- ISO 4762:2004 socket head cap screws: M4 head d_k = 7.0 mm, k = 4.0 mm.
- CNC Kitchen / Ruthex M3 x 5.7 heat-set insert: 5.7 mm long, for a 4.0 mm hole (their data sheets).
- T8 lead-screw nut (the BOM's): flange 22 mm, 3.5 mm thick, four 3.5 mm holes on a 16 mm circle;
  the lead screw 8 mm. PTFE tube 2 mm OD.

Every part is read back from its STEP file by OCCT's reader; holes are its cylindrical faces.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

pytest.importorskip("cadquery")

from fabkit.exporters import export  # noqa: E402
from fabkit.generators.continuum import bill_of_materials  # noqa: E402
from fabkit.generators.continuum_parts import printed_parts  # noqa: E402
from fabkit.generators.solids import SolidModel  # noqa: E402
from fabkit.params import ContinuumDesign, load_preset  # noqa: E402

DESIGN = load_preset("chapter-continuum", ContinuumDesign)
FIT = DESIGN.printing.fit_clearance
ISO_4032 = {"M3": (5.5, 2.4), "M4": (7.0, 3.2)}
ISO_4032_E_MIN_M4 = 7.66
ISO_273_MEDIUM = {"M3": 3.4, "M4": 4.5}
ISO_4762_HEAD_M4 = (7.0, 4.0)
INSERT_M3 = (4.0, 5.7)  # hole, length
T8_FLANGE_THICKNESS = 3.5
LEAD_SCREW = 8.0
TUBE_OD = 2.0


def read_step(path):
    from OCP.IFSelect import IFSelect_RetDone
    from OCP.STEPControl import STEPControl_Reader

    reader = STEPControl_Reader()
    assert reader.ReadFile(str(path)) == IFSelect_RetDone
    reader.TransferRoots()
    return reader.OneShape()


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """Every printed part as written to STEP and read back."""
    import cadquery as cq

    folder = tmp_path_factory.mktemp("parts")
    out = {}
    for part in printed_parts(DESIGN):
        path = folder / f"{part.name}.step"
        path.write_bytes(export(SolidModel.solid(part.name, part.solid), "step"))
        out[part.name] = cq.Shape.cast(read_step(path))
    return out


def cylinders(shape):
    """Cylindrical faces: (diameter, axis direction, axis point, bounding box) each."""
    from OCP.BRepAdaptor import BRepAdaptor_Surface

    out = []
    for face in shape.Faces():
        if face.geomType() != "CYLINDER":
            continue
        cyl = BRepAdaptor_Surface(face.wrapped).Cylinder()
        ax = cyl.Axis()
        d = ax.Direction()
        p = ax.Location()
        out.append(
            (
                2 * cyl.Radius(),
                np.round(np.abs([d.X(), d.Y(), d.Z()]), 9),
                np.array([p.X(), p.Y(), p.Z()]),
                face.BoundingBox(),
            )
        )
    return out


def holes(shape, diameter, axis, tol=1e-6):
    return [c for c in cylinders(shape) if abs(c[0] - diameter) < tol and np.allclose(c[1], axis)]


def bom_rows():
    rows = bill_of_materials(
        DESIGN,
        rest_lengths_mm=np.full(4, 470.0),
        filament_g=None,
        part_counts={"disc": 11, "base": 1, "spine": 44, "connector": 4},
    )
    return {r.item: r for r in rows}


Z, X = (0.0, 0.0, 1.0), (1.0, 0.0, 0.0)


# --- the connector ------------------------------------------------------------------------------


def test_the_seat_channel_fits_an_iso_4032_m4_nut_and_stops_it_turning(written):
    con = written["connector"]
    s, m = ISO_4032["M4"]
    walls = [f for f in con.Faces() if f.geomType() == "PLANE" and abs(abs(f.normalAt().y) - 1) < 1e-9]
    inner = sorted(
        {round(f.Center().y, 6) for f in walls if abs(f.Center().y) < DESIGN.connector.width / 2 - 1e-6}
    )
    width = inner[-1] - inner[0]
    assert width == pytest.approx(s + 2 * FIT, abs=1e-6)  # slides in with the fit clearance
    assert width < ISO_4032_E_MIN_M4  # across its corners the nut is wider than the channel: no turning
    # the floor leaves room for the nut's lower corner below the bolt's axis
    (bolt,) = holes(con, ISO_273_MEDIUM["M4"], X)
    axis_z = bolt[2][2]
    floors = [
        f
        for f in con.Faces()
        if f.geomType() == "PLANE"
        and f.normalAt().z > 1 - 1e-9
        and f.Center().z < DESIGN.connector.height - 1e-6
    ]
    (floor,) = [f for f in floors if abs(f.Center().y) < 1e-6]
    e_max = s / math.cos(math.pi / 6)
    assert axis_z - floor.Center().z >= e_max / 2
    assert DESIGN.connector.height - axis_z >= e_max / 2  # open at the top: the nut drops in
    # long enough for the tensioner's travel and the nut
    fb = floor.BoundingBox()
    assert fb.xlen >= DESIGN.connector.tensioner_travel + m


def test_the_tensioner_bolt_cannot_reach_the_lead_screw(written):
    con = written["connector"]
    box = con.BoundingBox()
    (item,) = [k for k in bom_rows() if k.startswith("M4 x")]
    length = float(re.match(r"M4 x (\d+(\.\d+)?)", item).group(1))
    (bolt,) = holes(con, ISO_273_MEDIUM["M4"], X)
    assert bolt[3].xmax == pytest.approx(box.xmax)  # from the end face ...
    (bore,) = holes(con, LEAD_SCREW + 2 * FIT, Z)
    bore_edge = bore[2][0] + bore[0] / 2
    tip = box.xmax - length  # the head on the end face
    assert tip - bore_edge >= DESIGN.printing.min_wall
    assert bolt[3].xmin > bore_edge  # ... the hole stops short of the bore
    # the tip stays in the open channel (a plane face at its -x end lies beyond the tip)
    ends = [
        f.Center().x
        for f in con.Faces()
        if f.geomType() == "PLANE"
        and f.normalAt().x > 1 - 1e-9
        and bore_edge < f.Center().x < box.xmax - 1e-6
    ]
    assert min(ends) <= tip
    # at the slack end of its travel the bolt still passes through the nut
    x1 = bolt[3].xmin
    assert tip <= x1 - DESIGN.connector.tensioner_travel - ISO_4032["M4"][1]
    # the head (ISO 4762) bears on the end face
    dk, _ = ISO_4762_HEAD_M4
    assert bolt[2][2] - dk / 2 >= 0 and bolt[2][2] + dk / 2 <= box.zmax


def test_every_screw_has_a_thread_to_go_into(written):
    con = written["connector"]
    inserts = holes(con, INSERT_M3[0], Z)
    assert len(inserts) == 4
    (bore,) = holes(con, LEAD_SCREW + 2 * FIT, Z)
    (item,) = [k for k in bom_rows() if k.startswith("M3 x") and "screw" in k]
    screw = float(re.match(r"M3 x (\d+)", item).group(1))
    reach = screw - T8_FLANGE_THICKNESS
    top = con.BoundingBox().zmax
    for _, _, at, box in inserts:
        assert box.zmax == pytest.approx(top)
        depth = box.zlen
        assert INSERT_M3[1] <= reach <= depth  # through the insert, without bottoming
        assert math.hypot(at[0] - bore[2][0], at[1] - bore[2][1]) == pytest.approx(8.0)  # T8 circle
    rows = bom_rows()
    assert rows["M3 x 5.7 heat-set insert"].quantity == 4 * DESIGN.tendons.count
    assert rows["M4 hex nut (ISO 4032)"].quantity == DESIGN.tendons.count


# --- discs, spine pieces and base ---------------------------------------------------------------


def test_discs_are_held_at_their_pitch_by_the_collars(written):
    disc, piece = written["disc"], written["spine"]
    (pin_d,) = {round(c[0], 6) for c in cylinders(piece) if np.allclose(c[1], Z)}
    sockets = holes(disc, pin_d + 2 * FIT, Z)
    assert len(sockets) == DESIGN.spines.count
    # the collar tabs' outer faces, on the disc faces: the lower one facing -z, the upper +z
    box = piece.BoundingBox()
    flats = [
        f
        for f in piece.Faces()
        if f.geomType() == "PLANE" and box.zmin + 1e-6 < f.Center().z < box.zmax - 1e-6
    ]
    lower = min((f for f in flats if f.normalAt().z < -1 + 1e-9), key=lambda f: f.Center().z)
    upper = max((f for f in flats if f.normalAt().z > 1 - 1e-9), key=lambda f: f.Center().z)
    tabs = [lower, upper]
    assert upper.Center().z - lower.Center().z == pytest.approx(DESIGN.discs.spacing)  # the gap
    spans = [f.BoundingBox().ylen for f in tabs]
    assert min(spans) - (pin_d + 2 * FIT) >= 2 * DESIGN.printing.min_web
    assert disc.BoundingBox().zlen + DESIGN.discs.spacing == pytest.approx(20.0)  # the pitch
    rows = bom_rows()
    glue = [r for k, r in rows.items() if k.startswith("Cyanoacrylate")]
    assert glue and glue[0].quantity == 2 * 44  # every pin, named in the BOM (and the guide)


def test_base_sockets_fit_the_ptfe_tube_and_the_pins(written):
    base, piece = written["base"], written["spine"]
    tubes = holes(base, TUBE_OD + 2 * FIT, Z)
    assert len(tubes) == DESIGN.tendons.count
    for _, _, _, box in tubes:
        assert box.zmin == pytest.approx(0.0)  # from below, with a step to the wire's hole
    assert len(holes(base, DESIGN.discs.tendon_hole_diameter, Z)) == DESIGN.tendons.count
    (pin_d,) = {round(c[0], 6) for c in cylinders(piece) if np.allclose(c[1], Z)}
    pins = [c for c in cylinders(piece) if np.allclose(c[1], Z)]
    pin_len = min(c[3].zlen for c in pins)
    sockets = [
        c
        for c in holes(base, pin_d + 2 * FIT, Z)
        if math.hypot(*c[2][:2]) < DESIGN.base.bolt_circle_diameter / 2 - 1
    ]
    assert len(sockets) == DESIGN.spines.count  # (the mounting holes, M3 clearance, lie further out)
    for _, _, _, box in sockets:
        assert box.zlen >= pin_len
        assert box.zmax == pytest.approx(DESIGN.base.thickness)  # blind, from the top
