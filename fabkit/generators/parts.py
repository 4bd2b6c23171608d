"""Printable parts as cadquery solids: spine disc, ligament (beam pair), the spine assembly and the
two terminations (docs/spine.md). Nothing is written here; exporters turn solids into STEP, 3MF
and STL bytes.

Every solid is in millimetres in its print orientation, the one its STEP, 3MF, STL and plate files
carry: z up, the bed at z = 0. Each part's orientation is chosen by :func:`orient_for_print` among
the ways it can rest on a face: the one that needs the least support (:mod:`fabkit.geometry.support`).
Discs and terminations stand on an end face, a ligament lies on its side (the plane of its beams
on the bed), the end support stands on its outer face, seats up. ``Part.support`` is what the
chosen orientation still needs (docs/assembly.md, "Print orientation and support").
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import cadquery as cq
import numpy as np

from fabkit.derived import Derived, derive
from fabkit.derived.termination import GROOVE_ROOF_DEG, TerminationLayout
from fabkit.generators.mesh import Mesh, mesh_of
from fabkit.geometry.spine import Beam, SpineLayout, spine_layout
from fabkit.geometry.support import OVERHANG_DEG, SupportEstimate, support_estimate
from fabkit.params.model import LinkDesign


@dataclass
class Part:
    """One printable body (or, for an assembly, one body of it)."""

    name: str
    role: str
    material: str  # "rigid" or "flexible"
    solid: cq.Shape
    count: int = 1  # how many the link needs
    orientation: str = ""
    template: str = ""  # bodies with the same template are one solid translated by ``offset``
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    support: SupportEstimate = field(default_factory=lambda: SupportEstimate(0.0, 0.0, 0.0))
    """What the part needs in its print orientation (``solid`` as it stands)."""
    mesh: Mesh | None = None
    """The printed mesh of ``solid`` (:func:`~fabkit.generators.mesh.mesh_of`), made with the
    part, the one its support was estimated on and its STL and 3MF carry (None: mesh it)."""
    placement: np.ndarray | None = None
    """(4, 4): the rigid transform that took the part from the frame it was modelled in to its
    print orientation (``solid``), for a part that an assembly places as modelled (a robot's: its
    assembly puts ``solid`` back with the inverse); None: modelled as it prints."""
    bodies: list[Part] = field(default_factory=list)
    """An assembly within an assembly (the link's spine): its named bodies, in the frame they were
    made in; ``solid`` is their compound, located (``Shape.moved``) where the part goes."""

    def __getstate__(self) -> dict[str, Any]:
        # the bodies' solids are the children of ``solid``: pickled once, with it
        state = self.__dict__.copy()
        if self.bodies:
            state["bodies"] = [_unsolid(b) for b in self.bodies]
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        if self.bodies:
            for body, solid in zip(self.bodies, children(self.solid), strict=True):
                body.solid = solid


@dataclass
class Assembly:
    name: str
    role: str
    bodies: list[Part] = field(default_factory=list)

    def __getstate__(self) -> dict[str, Any]:
        # the bodies' solids in one compound: a B-rep the bodies share (located copies of one disc
        # or beam pair) is pickled once, and shared again when unpickled
        state = self.__dict__.copy()
        state["bodies"] = [_unsolid(b) for b in self.bodies]
        state["solids"] = cq.Compound.makeCompound([b.solid for b in self.bodies])
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        solids = children(state.pop("solids"))
        self.__dict__.update(state)
        for body, solid in zip(self.bodies, solids, strict=True):
            body.solid = solid


def _unsolid(part: Part) -> Part:
    """A shallow copy of a part without its solid (pickled elsewhere)."""
    out = copy.copy(part)
    out.solid = None  # type: ignore[assignment]
    return out


def children(compound: cq.Shape) -> list[cq.Shape]:
    """The shapes a compound was made of, in order, each with its own location (not the
    compound's)."""
    from OCP.TopoDS import TopoDS_Iterator

    out = []
    it = TopoDS_Iterator(compound.wrapped, True, False)
    while it.More():
        out.append(cq.Shape.cast(it.Value()))
        it.Next()
    return out


def beam_solid(design: LinkDesign, beam: Beam, grow: float = 0.0) -> cq.Shape:
    """A beam as a box of length B, thickness t (in its radial-axial plane) and width b
    (tangential); ``grow`` (mm) enlarges its cross-section on every side (a seat with clearance)."""
    s = design.spine
    dr, dz = beam.end_r - beam.start_r, beam.end_z - beam.start_z
    length = math.hypot(dr, dz)
    width, thick = s.beam_width + 2 * grow, s.beam_thickness + 2 * grow
    box = cq.Solid.makeBox(length, width, thick, pnt=cq.Vector(0, -width / 2, -thick / 2))
    tilt = math.degrees(math.atan2(dz, dr))  # from +r towards +z
    box = box.rotate(cq.Vector(), cq.Vector(0, 1, 0), -tilt)
    box = box.translate(cq.Vector(beam.start_r, beam.offset, beam.start_z))
    return box.rotate(cq.Vector(), cq.Vector(0, 0, 1), math.degrees(beam.angle))


def seated_beam(design: LinkDesign, beam: Beam) -> cq.Shape:
    """A beam of a ligament (:func:`beam_solid`) cut at the mid-plane of the body it is seated in,
    where it starts: the beam of the next gap starts at the same point of the same seat and runs
    the other way, and the two boxes' square ends shared a wedge (0.11 mm3 in the tutorial's
    seats, issue 23), so that two ligaments printed apart collided in their seat."""
    s = design.spine
    big = 4 * (s.beam_length + s.segment_height + s.segment_diameter)
    z0 = beam.start_z if beam.end_z > beam.start_z else beam.start_z - big
    keep = cq.Solid.makeBox(big, big, big, pnt=cq.Vector(-big / 2, -big / 2, z0))
    return common(beam_solid(design, beam), keep)


def cut(shape: cq.Shape, *tools: cq.Shape) -> cq.Shape:
    """``shape`` less ``tools``: cadquery's boolean (``Shape.cut``) run on one thread. A build
    keeps every core busy with its workers, and OCCT's parallel booleans cost 15 % more CPU there
    for the same solids (measured on the tutorial's parts)."""
    from OCP.BRepAlgoAPI import BRepAlgoAPI_Cut

    return shape._bool_op((shape,), tools, BRepAlgoAPI_Cut(), parallel=False)


def fuse(shape: cq.Shape, *others: cq.Shape) -> cq.Shape:
    """``shape`` joined with ``others`` (``Shape.fuse``), on one thread (:func:`cut`)."""
    from OCP.BRepAlgoAPI import BRepAlgoAPI_Fuse

    return shape._bool_op((shape,), others, BRepAlgoAPI_Fuse(), parallel=False)


def common(shape: cq.Shape, other: cq.Shape) -> cq.Shape:
    """What ``shape`` and ``other`` share (``Shape.intersect``), on one thread (:func:`cut`)."""
    from OCP.BRepAlgoAPI import BRepAlgoAPI_Common

    return shape._bool_op((shape,), (other,), BRepAlgoAPI_Common(), parallel=False)


def ring(outer: float, inner: float, z0: float, height: float) -> cq.Shape:
    """A tube of radii ``outer`` and ``inner`` (mm) from ``z0`` up ``height`` (mm), about z."""
    solid = cq.Solid.makeCylinder(outer, height, cq.Vector(0, 0, z0))
    return cut(solid, cq.Solid.makeCylinder(inner, height, cq.Vector(0, 0, z0)))


def _fuse(shapes: list[cq.Shape]) -> cq.Shape:
    out = shapes[0]
    if len(shapes) > 1:
        out = fuse(out, *shapes[1:]).clean()
    return out


def shifted(shape: cq.Shape, dz: float) -> cq.Shape:
    """``shape`` moved ``dz`` (mm) along z, sharing its B-rep (a located copy, as a CAD tool's
    instance of a repeated part: the STEP writes it once); ``shape`` itself when ``dz`` is 0."""
    return shape if dz == 0 else shape.moved(cq.Location(cq.Vector(0, 0, dz)))


class SpineBodies:
    """The spine's bodies at ``gap``, each modelled when first asked for: the rigid bodies (end
    supports and discs, seated) and the ligaments (beam pairs); the seats are ``clearance`` (mm)
    larger than the beams on every side (the fit clearance for parts printed apart; 0 for the
    pre-assembled multi-material print).

    Discs are identical, so one is modelled and placed again (:func:`shifted`: the copies share its
    B-rep); so is one beam pair per ligament angle. The parts printed apart ask for one disc and
    the proximal end support only."""

    def __init__(self, design: LinkDesign, gap: float, clearance: float = 0.0) -> None:
        self.design, self.gap, self.clearance = design, gap, clearance
        self.layout = spine_layout(design, gap)
        s = design.spine
        self.pitch = s.segment_height + gap
        self._first = [self.layout.beams[2 * k : 2 * k + 2] for k in range(s.ligaments_per_gap)]

    @cached_property
    def pairs(self) -> list[cq.Shape]:
        """One beam pair per ligament angle in the first gap (each beam cut at its seat's mid-plane,
        :func:`seated_beam`), clipped to the discs' cylinder."""
        s = self.design.spine
        # a beam's box, tilted, pokes past the rim with one corner: clip it to the discs' cylinder
        rim = cq.Solid.makeCylinder(
            s.segment_diameter / 2,
            4 * (s.beam_length + s.segment_height),
            cq.Vector(0, 0, -2 * (s.beam_length + s.segment_height)),
        )
        return [
            common(_fuse([seated_beam(self.design, b) for b in pair]), rim).clean() for pair in self._first
        ]

    @cached_property
    def seats(self) -> list[cq.Shape]:
        """What the first gap's beam pairs cut from the bodies beside it."""
        if self.clearance <= 0:
            return self.pairs
        return [_fuse([beam_solid(self.design, b, self.clearance) for b in pair]) for pair in self._first]

    @cached_property
    def rim_radius(self) -> float:
        """Radius of a disc's rim, which carries the inner membrane (derived: disc_rim_diameter_mm)."""
        return float(derive(self.design).disc_rim_diameter_mm) / 2

    @cached_property
    def channels(self) -> list[cq.Shape]:
        """Where the rim stands outside the seats (rim wider than D_s): each beam's seat carried on
        outwards through it, so that a seat stays open at the rim as on a disc without one."""
        s = self.design.spine
        extra = self.rim_radius - s.segment_diameter / 2
        if extra <= 0:
            return []
        out = []
        for pair in self._first:
            boxes = []
            for b in pair:
                dr, dz = b.end_r - b.start_r, b.end_z - b.start_z
                back = (extra + s.beam_thickness + 1.0) / (-dr / b.length)
                start_r, start_z = b.start_r - dr / b.length * back, b.start_z - dz / b.length * back
                outward = Beam(start_r, start_z, b.start_r, b.start_z, b.angle, b.offset)
                boxes.append(beam_solid(self.design, outward, self.clearance))
            out.append(_fuse(boxes))
        return out

    def _seated(self, z0: float, height: float, gaps: list[int], radius: float | None = None) -> cq.Shape:
        s = self.design.spine
        rim = radius is not None and radius > s.segment_diameter / 2
        body = ring(radius if rim and radius else s.segment_diameter / 2, s.bore / 2, z0, height)
        # the seats cut as translated copies (a located cutter changes the cut at rounding level)
        tools = self.seats + (self.channels if rim else [])
        cutters = [p.translate(cq.Vector(0, 0, g * self.pitch)) for g in gaps for p in tools]
        return cut(body, *cutters).clean()

    @cached_property
    def proximal(self) -> cq.Shape:
        return self._seated(-self.design.spine.end_support, self.design.spine.end_support, [0])

    @cached_property
    def disc(self) -> cq.Shape:
        """The first disc, seated for the gaps below and above it, its rim out to the inner membrane."""
        s = self.design.spine
        return self._seated(self.layout.segment_bottoms[0], s.segment_height, [0, 1], self.rim_radius)

    @cached_property
    def distal(self) -> cq.Shape:
        s = self.design.spine
        return self._seated(self.layout.distal_support[0], s.end_support, [s.segment_count])

    @property
    def rigid(self) -> list[cq.Shape]:
        """The proximal end support, every disc, the distal end support, from the bottom."""
        n = self.design.spine.segment_count
        return [self.proximal, *(shifted(self.disc, k * self.pitch) for k in range(n)), self.distal]

    @property
    def ligaments(self) -> list[cq.Shape]:
        """Every beam pair, gap by gap from the bottom, the ligament angles in order."""
        n = self.design.spine.segment_count
        return [shifted(p, g * self.pitch) for g in range(n + 1) for p in self.pairs]


def spine_bodies(
    design: LinkDesign, gap: float, clearance: float = 0.0
) -> tuple[list[cq.Shape], list[cq.Shape], SpineLayout]:
    """Rigid bodies and ligaments at ``gap`` (:class:`SpineBodies`), and the layout."""
    bodies = SpineBodies(design, gap, clearance)
    return bodies.rigid, bodies.ligaments, bodies.layout


Rotation = tuple[tuple[float, float, float], float]
"""A turn about an axis through the origin: (axis, degrees)."""

MIN_BED_CONTACT_MM2 = 5.0
"""A part must rest on a face at least this large (a line or a point does not hold it down)."""
SUPPORT_EQUAL_REL = 0.02
"""Two orientations whose support differs by less than this fraction are equal (the estimate's
0.2 mm grid: a disc turned over on its other face, the same shape, differs by 0.8 %)."""


_X, _Y = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)
RESTING_FACES: dict[str, tuple[Rotation, ...]] = {
    "as modelled, on its bottom face": (),
    "upside down, on its top face": ((_X, 180.0),),
    "on its -y side": ((_X, 90.0),),
    "on its +y side": ((_X, -90.0),),
    "on its +x side": ((_Y, 90.0),),
    "on its -x side": ((_Y, -90.0),),
}
"""The six ways a part modelled square to its axes can rest on the bed (each face of its box
down), in order of preference: the candidates of a part with no way of its own (a robot's)."""


@dataclass(frozen=True)
class Orientation:
    """One way a part can stand on the bed, and the support it needs there."""

    label: str
    turns: tuple[Rotation, ...]
    support: SupportEstimate


def on_bed(shape: cq.Shape, turns: tuple[Rotation, ...] = ()) -> cq.Shape:
    """``shape`` turned by ``turns`` (in order) and lifted so that its lowest point is at z = 0."""
    return placed_on_bed(shape, turns)[0]


def placed_on_bed(shape: cq.Shape, turns: tuple[Rotation, ...] = ()) -> tuple[cq.Shape, np.ndarray]:
    """:func:`on_bed`, and the (4, 4) rigid transform it applied (the turns, then the lift)."""
    for axis, degrees in turns:
        shape = shape.rotate(cq.Vector(), cq.Vector(*axis), degrees)
    lift = -bounds(shape).zmin
    placement = np.eye(4)
    placement[:3, :3] = _rotation(turns)
    placement[2, 3] = lift
    return shape.translate(cq.Vector(0, 0, lift)), placement


def support_of(shape: cq.Shape) -> SupportEstimate:
    """The support a solid needs as it stands (its printed mesh, :mod:`fabkit.geometry.support`)."""
    return _supported(mesh_of(shape))


def _supported(mesh: Mesh) -> SupportEstimate:
    return support_estimate(mesh.vertices, mesh.faces)


def orient_for_print(
    shape: cq.Shape, candidates: dict[str, tuple[Rotation, ...]]
) -> tuple[cq.Shape, Orientation, np.ndarray, Mesh]:
    """The candidate orientation that rests on a face (at least :data:`MIN_BED_CONTACT_MM2`) and
    needs the least support (the first of equals: candidates are listed in order of preference).

    Returns the turned solid on the bed, the chosen orientation, the (4, 4) transform that turned
    and lifted it (:func:`placed_on_bed`) and the solid's printed mesh.

    The part is tessellated once as it stands and the candidates compared on that mesh turned
    (one mesh for all: a shape turned over estimates alike); the chosen orientation's support is
    then estimated on the turned solid's own mesh, the one its files carry."""
    mesh = mesh_of(on_bed(shape))
    tried = []
    for label, turns in candidates.items():
        v = _turned(mesh.vertices, turns)
        tried.append(Orientation(label, turns, support_estimate(v, mesh.faces)))
    resting = [o for o in tried if o.support.bed_area_mm2 >= MIN_BED_CONTACT_MM2] or [
        max(tried, key=lambda o: o.support.bed_area_mm2)
    ]
    least = min(o.support.volume_mm3 for o in resting)
    best = next(o for o in resting if o.support.volume_mm3 <= least * (1 + SUPPORT_EQUAL_REL) + 1e-6)
    solid, placement = placed_on_bed(shape, best.turns)
    if best.turns:
        mesh = mesh_of(solid)
        best = Orientation(best.label, best.turns, _supported(mesh))
    return solid, best, placement, mesh


def printed_part(name: str, role: str, material: str, solid: cq.Shape, count: int = 1) -> Part:
    """A part modelled in a frame of its own (a robot's: its assembly places it so), printed on
    the face of its box that rests on the bed and needs the least support (:func:`orient_for_print`
    over :data:`RESTING_FACES`); ``Part.placement`` is the way back."""
    printed, best, placement, mesh = orient_for_print(solid, RESTING_FACES)
    return Part(
        name,
        role,
        material,
        printed,
        count,
        orientation=f"{best.label}; " + support_note(best.support, "under its overhangs"),
        support=best.support,
        mesh=mesh,
        placement=placement,
    )


def _turned(vertices: np.ndarray, turns: tuple[Rotation, ...]) -> np.ndarray:
    """Points (n, 3) mm turned as :func:`on_bed` turns a solid (the lift does not matter to the
    support estimate, which stands the mesh on its lowest point)."""
    return np.asarray(vertices, float) @ _rotation(turns).T


def _rotation(turns: tuple[Rotation, ...]) -> np.ndarray:
    """(3, 3): ``turns`` in order, each about its axis through the origin (right-handed, as
    OCCT's ``Shape.rotate``)."""
    out = np.eye(3)
    for axis, degrees in turns:
        k = np.asarray(axis, float) / np.linalg.norm(axis)
        a = math.radians(degrees)
        cross = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
        out = (np.eye(3) + math.sin(a) * cross + (1.0 - math.cos(a)) * cross @ cross) @ out
    return out


def support_note(support: SupportEstimate, where: str) -> str:
    """How the print list states a part's support."""
    if not support.needed:
        return "no supports"
    return (
        f"needs supports {where}: {support.area_mm2:.0f} mm2 overhang more than {OVERHANG_DEG:g} deg, "
        f"about {support.volume_mm3:.0f} mm3 of support each"
    )


def printed_apart(design: LinkDesign) -> SpineBodies:
    """The spine's bodies at neutral gap with the fit clearance in their seats: those printed
    apart (:func:`spine_disc`, :func:`spine_end_support`)."""
    return SpineBodies(design, design.spine.neutral_gap, design.printer.fit_clearance)


def spine_disc(design: LinkDesign, bodies: SpineBodies | None = None) -> Part:
    """One disc, printed apart: its ligament seats carry the fit clearance. It stands on an end
    face (on its rim it needs five times the support); the seats run 45 deg into both faces, so
    their ceilings overhang at the 45 deg limit and the slicer supports them. ``bodies``: the
    spine printed apart, when already at hand (:func:`printed_apart`)."""
    s = design.spine
    fit = design.printer.fit_clearance
    bodies = bodies or printed_apart(design)
    disc = bodies.disc.translate(cq.Vector(0, 0, -bodies.layout.segment_bottoms[0]))
    solid, best, _, mesh = orient_for_print(
        disc, {"flat on an end face": (), "on its rim": (((1.0, 0.0, 0.0), 90.0),)}
    )
    return Part(
        "spine-disc",
        "spine-disc",
        "rigid",
        solid,
        s.segment_count,
        f"{best.label}; seats for the ligaments at 120 deg, {fit:g} mm clearance; "
        + support_note(best.support, "in the seats' ceilings"),
        support=best.support,
        mesh=mesh,
    )


def spine_end_support(design: LinkDesign, bodies: SpineBodies | None = None) -> Part:
    """One end support, printed apart (two: the distal one is the same part turned over), with the
    first gap's ligament seats (fit clearance); it goes into the termination's socket. ``bodies``:
    the spine printed apart, when already at hand (:func:`printed_apart`)."""
    s = design.spine
    bodies = bodies or printed_apart(design)
    support = bodies.proximal.translate(cq.Vector(0, 0, s.end_support))
    solid, best, _, mesh = orient_for_print(
        support,
        {
            "on its outer face, seats up": (),
            "on its seat face, seats down": (((1.0, 0.0, 0.0), 180.0),),
            "on its rim": (((1.0, 0.0, 0.0), 90.0),),
        },
    )
    return Part(
        "spine-end-support",
        "spine-end-support",
        "rigid",
        solid,
        2,
        f"{best.label}; glued into the termination's socket; "
        + support_note(best.support, "in the seats' ceilings"),
        support=best.support,
        mesh=mesh,
    )


def spine_ligament(design: LinkDesign, derived: Derived | None = None) -> Part:
    """One beam pair at neutral gap, printed on its side (the plane of its beams on the bed: the
    chapter's strongest way, layers along the beams). Standing, it needs eight times the support;
    on its tips it rests on an edge. On its side the upper beam of the pair rests on the lower one
    only where they cross, so it needs supports under it."""
    s = design.spine
    layout = spine_layout(design, s.neutral_gap)
    pair = _fuse([seated_beam(design, b) for b in layout.beams[:2]])
    x, y = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)
    solid, best, _, mesh = orient_for_print(
        pair,
        {
            "on its side (the chapter's strongest)": ((x, 90.0),),
            "standing, as in the spine": (),
            "on its beam tips": ((x, 90.0), (y, 90.0)),
            "on its seated ends": ((x, 90.0), (y, -90.0)),
        },
    )
    bb = bounds(solid)
    solid = solid.translate(cq.Vector(-bb.xmin, -bb.ymin, 0))
    mesh = mesh.moved((-bb.xmin, -bb.ymin, 0.0))
    return Part(
        "spine-ligament",
        "spine-ligament",
        "flexible",
        solid,
        (derived or derive(design)).ligament_count,
        f"{best.label}; the upper beam rests on the lower one only where they cross: "
        + support_note(best.support, "under the upper beam"),
        support=best.support,
        mesh=mesh,
    )


SUPPORT_OVERHANG_DEG = OVERHANG_DEG
"""A downward-facing surface tilted less than this from facing straight down needs support on an
FDM printer (the usual 45 deg rule of thumb)."""


def support_volume(shape: cq.Shape, overhang_deg: float = SUPPORT_OVERHANG_DEG) -> float:
    """The support (mm3) a part needs in its print orientation (z up, bed at its lowest point):
    under every facet facing down more steeply than ``overhang_deg`` from the vertical and above
    the bed, a column down to the part or the bed (:func:`fabkit.geometry.support.support_estimate`)."""
    mesh = mesh_of(on_bed(shape))
    return support_estimate(mesh.vertices, mesh.faces, overhang_deg).volume_mm3


def spine_assembly(design: LinkDesign, gap: float | None = None) -> Assembly:
    """Every disc, end support and ligament in place (neutral gap by default), standing on the
    proximal end support: the multi-material, pre-assembled print."""
    s = design.spine
    gap = s.neutral_gap if gap is None else gap
    rigid, ligaments, _ = spine_bodies(design, gap)
    pitch = s.segment_height + gap
    a = Assembly("spine-assembly", "spine-assembly")
    names = (
        ["end-support-proximal"]
        + [f"disc-{k + 1:02d}" for k in range(s.segment_count)]
        + ["end-support-distal"]
    )
    templates = ["end-support-proximal"] + ["disc"] * s.segment_count + ["end-support-distal"]
    offsets = [0.0] + [k * pitch for k in range(s.segment_count)] + [0.0]
    seen: set[str] = set()

    def lifted(body: cq.Shape, template: str) -> cq.Shape:
        # the first of a template is a translated copy (the one assembly_meshes tessellates, as
        # before); the others are located copies of the modelled one, sharing its B-rep
        if template in seen:
            return shifted(body, s.end_support)
        seen.add(template)
        return body.translate(cq.Vector(0, 0, s.end_support))

    for name, body, template, dz in zip(names, rigid, templates, offsets, strict=True):
        a.bodies.append(
            Part(
                name,
                "spine-assembly",
                "rigid",
                lifted(body, template),
                template=template,
                offset=(0.0, 0.0, dz + s.end_support),
            )
        )
    per_gap = s.ligaments_per_gap
    for k, body in enumerate(ligaments):
        gap_index, angle = divmod(k, per_gap)
        a.bodies.append(
            Part(
                f"ligament-{k + 1:02d}",
                "spine-assembly",
                "flexible",
                lifted(body, f"beam-pair-{angle}"),
                template=f"beam-pair-{angle}",
                offset=(0.0, 0.0, gap_index * pitch + s.end_support),
            )
        )
    return a


def assembly_meshes(assembly: Assembly) -> dict[str, Mesh]:
    """A mesh of every body, by name: each template is tessellated once and its copies moved."""
    base: dict[str, Mesh] = {}
    out: dict[str, Mesh] = {}
    for body in assembly.bodies:
        key = body.template or body.name
        if key not in base:
            base[key] = mesh_of(body.solid).moved(-np.asarray(body.offset))
        out[body.name] = base[key].moved(body.offset)
    return out


def termination(design: LinkDesign, derived: Derived, end: str, body: cq.Shape | None = None) -> Part:
    """A termination standing on its flange (the mounting face on the bed): the flange with its
    mounting (through holes, nut traps or insert bores, outside the collar), the collar, the
    outer-membrane seat, the layer and inner-membrane seat, the ring that holds the spine's end
    support in a socket with the fit clearance, the central bore and, on the vacuum end, the hose
    socket on the collar's side with the channel inside the inner seat's wall up to the groove
    round the layer seat, between the glued bands (docs/assembly.md). ``body``:
    :func:`termination_body`, when already at hand (both ends are the same body but for the
    port)."""
    t = design.terminations
    lay = derived.termination
    # a copy each: the two ends share no B-rep (nor the tessellation that meshing one attaches)
    body = (termination_body(design, derived) if body is None else body).copy()
    if end == t.vacuum_end:
        for cutter in port_cutters(design, derived):
            body = cut(body, cutter)
    body = body.clean()
    port = "with the vacuum port" if end == t.vacuum_end else "without port"
    # its only face large enough to hold it is the mounting face; the pocket's 50 deg roof and the
    # collar's steps need no support there, the hose socket's roof (a horizontal hole) does
    mesh = mesh_of(body)
    support = _supported(mesh)
    where = f"in the hose socket's roof (a {lay.hose_socket_diameter:g} mm horizontal hole)"
    return Part(
        f"termination-{end}",
        f"termination-{end}",
        "rigid",
        body,
        1,
        f"standing on its flange, mounting face on the bed ({port}); {support_note(support, where)}",
        support=support,
        mesh=mesh,
    )


def termination_body(design: LinkDesign, derived: Derived) -> cq.Shape:
    """What both terminations are (:func:`termination`, before the vacuum end's port): the flange
    and its mounting, the collar, the seats, the socket, the bore and the hollow inside the seats."""
    lay = derived.termination
    body: cq.Shape = cq.Solid.makeCylinder(lay.flange_radius, lay.flange_top)
    steps = [
        (lay.collar_radius, lay.flange_top, lay.collar_top),
        (lay.outer_seat_radius, lay.collar_top, lay.outer_seat_top),
        (lay.inner_seat_radius, lay.outer_seat_top, lay.inner_seat_top),
        (lay.support_radius, lay.inner_seat_top, lay.support_top),
    ]
    for radius, z0, z1 in steps:
        body = fuse(body, cq.Solid.makeCylinder(radius, z1 - z0, cq.Vector(0, 0, z0)))
    body = cut(body, cq.Solid.makeCylinder(lay.bore / 2, lay.support_top))
    body = cut(
        body,
        cq.Solid.makeCylinder(
            lay.support_socket_radius,
            lay.support_top - lay.inner_seat_top,
            cq.Vector(0, 0, lay.inner_seat_top),
        ),
    )
    if lay.pocket_radius > lay.bore / 2:  # hollow the body inside the seats
        # a conical roof 50 deg from the horizontal, so that the part prints on its mounting face
        # without supports (steeper than the 45 deg rule, with a margin for facetting)
        roof = (lay.pocket_radius - lay.bore / 2) * math.tan(math.radians(50.0))
        wall_top = max(lay.pocket_top - roof, 0.0)
        body = cut(body, cq.Solid.makeCylinder(lay.pocket_radius, wall_top))
        body = cut(
            body,
            cq.Solid.makeCone(
                lay.pocket_radius, lay.bore / 2, lay.pocket_top - wall_top, cq.Vector(0, 0, wall_top)
            ),
        )
    for cutter in mounting_cutters(design, derived):
        body = cut(body, cutter)
    return body


def bolt_angles(design: LinkDesign) -> list[float]:
    """Azimuths (rad) of the mounting bolts: between the axes, clear of the hose at azimuth 0."""
    n = design.terminations.bolt_count
    return [math.pi / n * (2 * k + 1) for k in range(n)]


def mounting_cutters(design: LinkDesign, derived: Derived) -> list[cq.Shape]:
    """What the mounting removes from the flange, per bolt: a clearance hole through the flange
    (through, nut-trap), a hexagonal nut pocket in the flange top (nut-trap) or an insert bore from
    the mounting face (insert)."""
    t, lay, fit = design.terminations, derived.termination, design.printer.fit_clearance
    out: list[cq.Shape] = []
    for a in bolt_angles(design):
        c = cq.Vector(lay.bolt_radius * math.cos(a), lay.bolt_radius * math.sin(a), 0)
        if t.mounting == "insert":
            depth = min(t.insert_length + 0.5, lay.flange_top)
            out.append(cq.Solid.makeCylinder(t.insert_diameter / 2, depth, c))
            out.append(cq.Solid.makeCylinder(t.bolt_diameter / 2, lay.flange_top, c))
            continue
        out.append(cq.Solid.makeCylinder(t.bolt_diameter / 2, lay.flange_top, c))
        if t.mounting == "nut-trap":
            depth = min(t.nut_thickness + fit, lay.flange_top)
            hexagon = (
                cq.Workplane("XY")
                .polygon(6, 2 * (t.nut_width / 2 + fit) / math.cos(math.pi / 6))
                .extrude(depth)
                .findSolid()
            )
            out.append(
                hexagon.rotate(cq.Vector(), cq.Vector(0, 0, 1), math.degrees(a)).translate(
                    c + cq.Vector(0, 0, lay.flange_top - depth)
                )
            )
    return out


def port_cutters(design: LinkDesign, derived: Derived) -> list[cq.Shape]:
    """The hose socket, radial into the collar's side at azimuth 0; the vertical channel from its
    inner end up inside the inner seat's wall; the radial opening into the groove round the inner
    seat, between the passive layers' glued band below and the inner membrane's above, so that
    the air reaches the layers past the glue (issue 23, docs/assembly.md)."""
    lay = derived.termination
    x = cq.Vector(1, 0, 0)
    socket = cq.Solid.makeCylinder(
        lay.hose_socket_diameter / 2,
        lay.flange_radius - lay.hose_socket_inner_radius,
        cq.Vector(lay.hose_socket_inner_radius, 0, lay.hose_socket_z),
        x,
    )
    channel = cq.Solid.makeCylinder(
        lay.channel_diameter / 2,
        lay.opening_z - lay.hose_socket_z,
        cq.Vector(lay.channel_radius, 0, lay.hose_socket_z),
    )
    opening = cq.Solid.makeCylinder(
        lay.channel_diameter / 2,
        lay.inner_seat_radius - lay.channel_radius,
        cq.Vector(lay.channel_radius, 0, lay.opening_z),
        x,
    )
    top = cq.Solid.makeSphere(lay.channel_diameter / 2, angleDegrees1=-90, angleDegrees2=90)
    return [
        socket,
        channel,
        opening,
        top.translate(cq.Vector(lay.channel_radius, 0, lay.opening_z)),
        groove(lay),
    ]


def groove(lay: TerminationLayout) -> cq.Shape:
    """The groove round the inner seat: a flat floor at its bottom, ``groove_depth`` deep, and a
    roof rising outwards at GROOVE_ROOF_DEG from the horizontal (it prints without support) to
    meet the seat at its top; cut 1 mm past the seat, where the termination has no material."""
    inner = lay.inner_seat_radius - lay.groove_depth
    outer = lay.inner_seat_radius + 1.0
    height = (outer - inner) * math.tan(math.radians(GROOVE_ROOF_DEG))
    base = cq.Vector(0, 0, lay.groove_bottom)
    ring = cq.Solid.makeCylinder(outer, height, base)
    return ring.cut(cq.Solid.makeCone(inner, outer, height, base))


def printable_parts(design: LinkDesign, derived: Derived) -> list[Part]:
    """The parts printed apart: the spine's (:func:`spine_parts`), then the terminations
    (:func:`terminations`)."""
    return [*spine_parts(design, derived), *terminations(design, derived)]


def spine_parts(design: LinkDesign, derived: Derived) -> list[Part]:
    """The disc, the end support and the ligament, printed apart; the disc and the end support
    from one model of the spine (fit clearance in the seats)."""
    apart = printed_apart(design)
    return [spine_disc(design, apart), spine_end_support(design, apart), spine_ligament(design, derived)]


def terminations(design: LinkDesign, derived: Derived) -> list[Part]:
    """The proximal and the distal termination, from one body."""
    ends = termination_body(design, derived)
    return [termination(design, derived, "proximal", ends), termination(design, derived, "distal", ends)]


def measured_central_gap(design: LinkDesign) -> float:
    """The central gap measured on the modelled ligaments at full compression: the smallest radius
    of a beam's tip face centre (mm)."""
    layout = spine_layout(design, design.spine.compressed_gap)
    radii = []
    for beam in layout.beams[: 2 * design.spine.ligaments_per_gap]:
        solid = beam_solid(design, beam)
        dr, dz = beam.end_r - beam.start_r, beam.end_z - beam.start_z
        d = cq.Vector(dr * math.cos(beam.angle), dr * math.sin(beam.angle), dz).normalized()
        tip = max(solid.Faces(), key=lambda f: f.Center().dot(d))
        radii.append(_radial(tip.Center(), beam))
    return min(radii)


def _radial(c: cq.Vector, beam: Beam) -> float:
    """Radius of a point in its ligament's radial-axial plane (the beam's tangential offset
    removed)."""
    ux, uy = math.cos(beam.angle), math.sin(beam.angle)
    return c.x * ux + c.y * uy


@dataclass(frozen=True)
class Bounds:
    xmin: float
    ymin: float
    zmin: float
    xmax: float
    ymax: float
    zmax: float

    @property
    def size(self) -> tuple[float, float, float]:
        return (self.xmax - self.xmin, self.ymax - self.ymin, self.zmax - self.zmin)


def bounds(shape: cq.Shape) -> Bounds:
    """The tight axis-aligned box of a shape (OCCT's optimal box, no tolerance padding)."""
    from OCP.Bnd import Bnd_Box
    from OCP.BRepBndLib import BRepBndLib

    box = Bnd_Box()
    BRepBndLib.AddOptimal_s(shape.wrapped, box, False, False)
    return Bounds(*box.Get())
