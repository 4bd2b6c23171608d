"""The printed spine section's stiffness from its CAD (issue 24, item 1).

The ring's geometry is measured on the written STEP (OCCT's section of the solid through the ring's
centre and its planar faces), then a 3-D frame of Timoshenko beam elements, assembled with
scipy.sparse and written here from the textbook element (Przemieniecki, Theory of Matrix Structural
Analysis, 1968, ch. 5), carries one whole section: four pieces clamped on the lower disc and tied to
a rigid upper disc. Its compressibility, bending and torsion stiffness are held against the derived
figures the model uses (fabkit/derived/continuum.py, a flexibility integral: another method), and
against the chapter's 0.2 mm/N that the design targets.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("cadquery")

import scipy.sparse as sp  # noqa: E402
from scipy.sparse.linalg import spsolve  # noqa: E402

from fabkit.control import TendonRobot  # noqa: E402
from fabkit.derived.continuum import derive_continuum  # noqa: E402
from fabkit.exporters import export  # noqa: E402
from fabkit.generators.continuum_parts import spine  # noqa: E402
from fabkit.generators.solids import SolidModel  # noqa: E402
from fabkit.params import ContinuumDesign, load_preset  # noqa: E402
from tests.step_files import one_shape  # noqa: E402

DESIGN = load_preset("chapter-continuum", ContinuumDesign)
D = derive_continuum(DESIGN)


@pytest.fixture(scope="module")
def measured(tmp_path_factory):
    """The ring's mean radius, wall and width, the collar tab and the gap, measured on the STEP."""
    import cadquery as cq
    from OCP.BRepAlgoAPI import BRepAlgoAPI_Section
    from OCP.gp import gp_Dir, gp_Pln, gp_Pnt

    path = tmp_path_factory.mktemp("spine") / "spine.step"
    path.write_bytes(export(SolidModel.solid("spine", spine(DESIGN)), "step"))
    shape = one_shape(path)
    solid = cq.Shape.cast(shape)
    box = solid.BoundingBox()
    # the collars' outer faces: planar faces facing -z / +z strictly between the pins' end faces
    flats = []
    for f in solid.Faces():
        if f.geomType() == "PLANE":
            z = f.Center().z
            n = f.normalAt()
            if abs(abs(n.z) - 1) < 1e-9 and box.zmin + 1e-6 < z < box.zmax - 1e-6:
                flats.append((round(z, 6), f))
    zs = sorted({z for z, _ in flats})
    gap = zs[-1] - zs[0]
    collar = [f for z, f in flats if z == zs[0]]
    cbox = cq.Compound.makeCompound(collar).BoundingBox()
    # the ring: a plane through its centre, z = gap / 2 from the lower collar face
    zc = zs[0] + gap / 2
    cut = BRepAlgoAPI_Section(shape, gp_Pln(gp_Pnt(0, 0, zc), gp_Dir(0, 0, 1)))
    cut.Build()
    edges = cq.Shape.cast(cut.Shape()).Edges()
    ys = np.array([[e.startPoint().y, e.endPoint().y] for e in edges]).ravel()
    xs = np.array([[e.startPoint().x, e.endPoint().x] for e in edges]).ravel()
    right = ys[ys > 0]
    wall = right.max() - right.min()
    return {
        "gap": gap,
        "radius": (right.max() + right.min()) / 2,
        "wall": wall,
        "width": xs.max() - xs.min(),
        "collar_width": cbox.ylen,
        "collar_depth": cbox.xlen,
        "ring_bottom": zc - (right.max() + right.min()) / 2 - wall / 2 - zs[0],
    }


def test_the_step_has_the_ring_the_design_asks_for(measured):
    s = DESIGN.spines
    assert measured["gap"] == pytest.approx(DESIGN.discs.spacing, abs=1e-6)
    assert measured["radius"] == pytest.approx(s.ring_diameter / 2, abs=1e-6)
    assert measured["wall"] == pytest.approx(s.ligament_thickness, abs=1e-6)
    assert measured["width"] == pytest.approx(s.ligament_width, abs=1e-6)
    assert measured["collar_width"] == pytest.approx(s.collar_width, abs=1e-6)
    assert measured["ring_bottom"] == pytest.approx(D.collar_length_mm, abs=1e-6)


# --- a 3-D frame of Timoshenko beams ------------------------------------------------------------


def _element(p1, p2, up, ea, gj, ei_y, ei_z, ga_y, ga_z):
    """Global 12 x 12 stiffness of a beam p1 -> p2; local y along ``up``; ei_y about local y."""
    d = p2 - p1
    length = np.linalg.norm(d)
    e1 = d / length
    e2 = up - np.dot(up, e1) * e1
    e2 /= np.linalg.norm(e2)
    e3 = np.cross(e1, e2)
    k = np.zeros((12, 12))
    k[np.ix_([0, 6], [0, 6])] = ea / length * np.array([[1, -1], [-1, 1]])
    k[np.ix_([3, 9], [3, 9])] = gj / length * np.array([[1, -1], [-1, 1]])
    ln = length
    # bending in the local x-y plane (v, theta_z), about z
    phi = 12 * ei_z / (ga_y * ln**2)
    c = ei_z / ((1 + phi) * ln**3)
    k[np.ix_([1, 5, 7, 11], [1, 5, 7, 11])] = c * np.array(
        [
            [12, 6 * ln, -12, 6 * ln],
            [6 * ln, (4 + phi) * ln**2, -6 * ln, (2 - phi) * ln**2],
            [-12, -6 * ln, 12, -6 * ln],
            [6 * ln, (2 - phi) * ln**2, -6 * ln, (4 + phi) * ln**2],
        ]
    )
    # bending in the local x-z plane (w, theta_y), about y
    phi = 12 * ei_y / (ga_z * ln**2)
    c = ei_y / ((1 + phi) * ln**3)
    k[np.ix_([2, 4, 8, 10], [2, 4, 8, 10])] = c * np.array(
        [
            [12, -6 * ln, -12, -6 * ln],
            [-6 * ln, (4 + phi) * ln**2, 6 * ln, (2 - phi) * ln**2],
            [-12, 6 * ln, 12, 6 * ln],
            [-6 * ln, (2 - phi) * ln**2, 6 * ln, (4 + phi) * ln**2],
        ]
    )
    lam = np.array([e1, e2, e3])
    t = np.kron(np.eye(4), lam)
    return t.T @ k @ t


def _torsion_constant(a, b):
    a, b = max(a, b), min(a, b)
    return a * b**3 * (1 / 3 - 0.21 * b / a * (1 - b**4 / (12 * a**4)))


def section_compliance_by_frame(geo, elements_per_half=72):
    """6 x 6 compliance of the upper disc (rigid, at the axis on its lower face) on the lower one
    (the collars clamped in it), the pieces as measured."""
    s = DESIGN.spines
    e = s.modulus
    g = e / (2 * (1 + s.poisson_ratio))
    kappa = 5 / 6
    gap, r, t, b = geo["gap"], geo["radius"], geo["wall"], geo["width"]
    cw = geo["collar_width"]
    nodes: list[np.ndarray] = []
    elems = []  # (i, j, up, props)
    ring = (
        e * b * t,
        g * _torsion_constant(b, t),
        e * b * t**3 / 12,
        e * t * b**3 / 12,
        kappa * g * b * t,
        kappa * g * b * t,
    )
    tab = (
        e * b * cw,
        g * _torsion_constant(b, cw),
        e * b * cw**3 / 12,
        e * cw * b**3 / 12,
        kappa * g * b * cw,
        kappa * g * b * cw,
    )
    bottoms, tops = [], []
    for k in range(s.count):
        a = math.radians(s.angle_offset) + 2 * math.pi * k / s.count
        radial = np.array([math.cos(a), math.sin(a), 0.0])
        tangent = np.array([-math.sin(a), math.cos(a), 0.0])
        at = s.radius * radial

        def add(p, at=at, radial=radial, tangent=tangent):
            nodes.append(at + p[0] * radial + p[1] * tangent + np.array([0, 0, p[2]]))
            return len(nodes) - 1

        n0 = add((0, 0, 0))
        n1 = add((0, 0, gap / 2 - r))  # the ring's centre line at its bottom
        n2 = add((0, 0, gap / 2 + r))
        n3 = add((0, 0, gap))
        bottoms.append(n0)
        tops.append(n3)
        # the collar tab up to the ring's centre line (through half its wall); local y along the
        # robot's radial direction
        elems += [(n0, n1, radial, tab), (n2, n3, radial, tab)]
        for side in (1, -1):
            prev = n1
            for i in range(1, elements_per_half + 1):
                phi = -math.pi / 2 + math.pi * i / elements_per_half
                if i == elements_per_half:
                    cur = n2
                else:
                    cur = add((0, side * r * math.cos(phi), gap / 2 + r * math.sin(phi)))
                elems.append((prev, cur, radial, ring))
                prev = cur
    n = len(nodes)
    rows, cols, vals = [], [], []
    for i, j, up, (ea, gj, ei_y, ei_z, ga_y, ga_z) in elems:
        # local y along the radial direction (across the ring): ei_y is the in-plane bending
        k = _element(nodes[i], nodes[j], up, ea, gj, ei_y, ei_z, ga_y, ga_z)
        dofs = np.r_[6 * i : 6 * i + 6, 6 * j : 6 * j + 6]
        rr, cc = np.meshgrid(dofs, dofs, indexing="ij")
        rows.append(rr.ravel())
        cols.append(cc.ravel())
        vals.append(k.ravel())
    kg = sp.csr_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(6 * n, 6 * n)
    )
    # reduce: the bottoms clamped; the tops follow the rigid upper disc's twist at (0, 0, gap)
    free = [i for i in range(n) if i not in bottoms and i not in tops]
    index = {node: 6 + 6 * m for m, node in enumerate(free)}
    nred = 6 + 6 * len(free)
    g_rows, g_cols, g_vals = [], [], []
    for node, col in index.items():
        g_rows += list(range(6 * node, 6 * node + 6))
        g_cols += list(range(col, col + 6))
        g_vals += [1.0] * 6
    master = np.array([0.0, 0.0, gap])
    for node in tops:
        arm = nodes[node] - master
        link = np.eye(6)
        link[:3, 3:] = -np.array([[0, -arm[2], arm[1]], [arm[2], 0, -arm[0]], [-arm[1], arm[0], 0]])
        for a in range(6):
            for c in range(6):
                if link[a, c] != 0:
                    g_rows.append(6 * node + a)
                    g_cols.append(c)
                    g_vals.append(link[a, c])
    gmat = sp.csr_matrix((g_vals, (g_rows, g_cols)), shape=(6 * n, nred))
    kred = (gmat.T @ kg @ gmat).tocsc()
    loads = np.zeros((nred, 6))
    loads[:6, :6] = np.eye(6)
    x = spsolve(kred, loads)
    return np.asarray(x)[:6, :6]


@pytest.fixture(scope="module")
def frame(measured):
    return section_compliance_by_frame(measured)


def test_section_stiffness_from_the_cad_matches_the_model(frame):
    pitch = D.pitch_mm
    c = frame[2, 2]
    ei = pitch / frame[3, 3]
    gj = pitch / frame[5, 5]
    assert frame[3, 3] == pytest.approx(frame[4, 4], rel=1e-9)  # four pieces: isotropic in bending
    assert c == pytest.approx(D.section_compressibility_mm_per_n, rel=0.02)
    assert ei == pytest.approx(D.section_bending_stiffness_nmm2, rel=0.02)
    assert gj == pytest.approx(D.section_torsion_stiffness_nmm2, rel=0.02)
    m = TendonRobot(DESIGN).model
    assert (m.compressibility, m.ei, m.gj) == (
        D.section_compressibility_mm_per_n,
        D.section_bending_stiffness_nmm2,
        D.section_torsion_stiffness_nmm2,
    )


def test_the_printed_section_meets_the_chapters_target(frame):
    # the chapter's 0.2 mm/N per section, within the design's tolerance (CR511 checks the derived)
    tol = DESIGN.spines.compressibility_tolerance / 100
    assert frame[2, 2] == pytest.approx(DESIGN.spines.target_compressibility, rel=tol)


def test_robot_shortening_under_20_n_from_the_cad_and_the_model(frame):
    force = 20.0
    from_cad = D.sections * frame[2, 2] * force
    robot = TendonRobot(DESIGN).with_model(line_load=np.zeros(3))
    res = robot.solve_tensions([force / 4] * 4)
    from_model = D.length_mm - res.tip_mm[2]
    assert from_model == pytest.approx(from_cad, rel=0.02)
    assert 40 < from_cad < 50  # about the chapter's 11 x 0.2 mm/N x 20 N = 44 mm
