"""Derived quantities of a link design, computed once, here; checks and generators read them.

Formulas and sources are in docs/design-rules.md. A quantity the model cannot evaluate for a design
(the slot as long as the tube is wide, a ligament too short to span the compressed gap) is NaN; the
design rule that guards it reports why, so nothing here raises on a valid parameter set.

Every formula is written with numpy ufuncs and evaluates a whole batch of designs at once
(:class:`~fabkit.derived.arrays.DesignArrays`); one :class:`LinkDesign` is the batch of shape ``()``
and gets plain Python numbers back.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from fabkit.derived.arrays import DesignArrays
from fabkit.derived.termination import TerminationLayout, termination_layout
from fabkit.params.model import LinkDesign, Spine

VACUUM_LIMIT_KPA = 101.325
"""A vacuum cannot press harder than one standard atmosphere."""


def _asin(x: Any) -> Any:
    """asin, NaN outside [-1, 1] (no warning). See :func:`_libm`."""
    x = np.asarray(x, dtype=float)
    if x.ndim == 0:
        return np.float64(math.asin(float(x)) if -1.0 <= x <= 1.0 else math.nan)
    return np.arcsin(np.where(np.abs(x) <= 1.0, x, np.nan))


def _libm(batch: Any, scalar: Any) -> Any:
    """An elementary function: the C library's (``math``) for one design, numpy's for a batch.

    numpy's SIMD arcsin, arctan and tan differ from the C library's by up to one unit in the last
    place on some CPUs (AVX-512), as does the C library's pow(x, 2) from x * x. One design is
    computed with the C library's digits, as it always was, so its DXF, SVG and PDF files stay
    byte for byte what they were (the golden files). A batch agrees with those numbers to that
    one unit (tests/checks/test_vectorised.py). sin, cos, sqrt, degrees and radians agree
    exactly and are numpy's for both.
    """

    def f(x: Any) -> Any:
        x = np.asarray(x, dtype=float)
        return np.float64(scalar(float(x))) if x.ndim == 0 else batch(x)

    return f


_tan = _libm(np.tan, math.tan)
_square = _libm(np.square, lambda v: v**2)  # C pow(), which is not always x * x to the last bit
_atan = _libm(np.arctan, math.atan)


def beam_tip_radius(spine: Spine | Any, gap: Any) -> Any:
    """Radius (mm) of a ligament beam's tip across a gap ``gap``: D_s/2 - sqrt(B^2 - (G + w/2)^2);
    at G = G_c this is the chapter's central gap g (ERRATA 2.2). NaN when the beam is too short to
    span the gap (B <= G + w/2). Broadcasts over arrays."""
    reach = np.asarray(_square(spine.beam_length) - _square(gap + spine.segment_height / 2.0),
                       dtype=float)
    tip = spine.segment_diameter / 2.0 - np.sqrt(np.where(reach > 0.0, reach, np.nan))
    return float(tip) if np.ndim(tip) == 0 else tip


def sector_bbox(r_in: Any, r_out: Any, span: Any) -> tuple[Any, Any]:
    """Width and height (mm) of an annular sector of angular ``span`` (rad), symmetric about +y.
    Broadcasts over arrays."""
    half = np.asarray(span, dtype=float) / 2.0
    narrow = half <= math.pi / 2
    width = np.where(narrow, 2 * r_out * np.sin(np.minimum(half, math.pi / 2)), 2 * r_out)
    low = np.where(narrow, r_in * np.cos(half), r_out * np.cos(half))
    full = half >= math.pi
    return np.where(full, 2 * r_out, width), np.where(full, 2 * r_out, r_out - low)


@dataclass(frozen=True)
class Derived:
    """Everything the rules and generators need that follows from the parameters.

    Lengths in mm, angles in degrees (suffix ``_deg``) or radians (suffix ``_rad``), force in N.
    """

    # conical development of one loop (docs/flap-pattern.md)
    inclination_deg: float
    strip_curvature_deg: float
    development_radius_mm: float
    hole_pitch_mm: float
    flap_pitch_deg: float
    flap_taper_min_deg: float
    flap_root_gap_mm: float
    flap_tip_gap_mm: float
    flap_tip_width_mm: float
    inner_flap_tip_radius_mm: float
    # sheath
    bend_angle_max_deg: float
    length_min_mm: float
    length_max_mm: float
    length_neutral_mm: float
    min_bend_radius_mm: float
    overlap_layers: int
    overlap_layers_extended: int
    friction_force_n: float
    layer_stack_mm: float
    pieces: int
    piece_width_mm: float
    piece_height_mm: float
    # spine
    spine_gaps: int
    rigid_total_mm: float
    spine_length_min_mm: float
    spine_length_neutral_mm: float
    spine_length_max_mm: float
    spine_central_gap_mm: float
    beam_neutral_gap_mm: float
    beam_max_gap_mm: float
    sheath_inner_diameter_mm: float
    # what the machines can make
    min_wall_mm: float
    laser_usable_width_mm: float
    laser_usable_height_mm: float
    # radii of the sealed stack around the spine (mm): inner membrane, layers, outer membrane
    inner_membrane_radius_mm: float
    layer_inner_radius_mm: float
    layer_outer_radius_mm: float
    ligament_count: int
    # membrane blanks: circumference + glue overlap wide, neutral length + seats long
    inner_membrane_width_mm: float
    inner_membrane_height_mm: float
    outer_membrane_width_mm: float
    outer_membrane_height_mm: float

    termination: TerminationLayout

    def as_dict(self) -> dict[str, float | int | None]:
        """The scalar quantities by name (NaN as None), as the JSON report lists them."""
        return {k: (None if isinstance(v, float) and math.isnan(v) else v)
                for k, v in asdict(self).items() if isinstance(v, int | float)}

    def columns(self) -> dict[str, np.ndarray]:
        """The quantities of a batch by name (the keys of :meth:`as_dict`), each an array."""
        return {f.name: np.asarray(getattr(self, f.name)) for f in dataclasses.fields(self)
                if f.name != "termination"}


def derive(design: LinkDesign | DesignArrays) -> Derived:
    """The derived quantities of one design (Python numbers) or of a batch (arrays of its shape).

    Parameters
    ----------
    design : LinkDesign or DesignArrays
        One design, or a batch of designs of shape ``S``.

    Returns
    -------
    Derived
        Scalars for a LinkDesign; for a DesignArrays every field (and the termination's) an array of
        shape ``S`` (float64; the counts are whole numbers stored as floats).
    """
    if isinstance(design, LinkDesign):
        return _scalar(derive_arrays(DesignArrays.of(design)))
    return derive_arrays(design)


def _scalar(d: Derived) -> Derived:
    """The batch of shape () as Python numbers: int for the count fields, float otherwise."""
    kinds = {f.name: f.type for f in dataclasses.fields(Derived)}

    def py(name: str, v: Any) -> Any:
        return int(v) if kinds.get(name) == "int" else float(v)

    t = d.termination
    layout = TerminationLayout(**{f.name: float(getattr(t, f.name))
                                  for f in dataclasses.fields(TerminationLayout)})
    return Derived(**{f.name: py(f.name, getattr(d, f.name)) for f in dataclasses.fields(Derived)
                      if f.name != "termination"}, termination=layout)


def derive_arrays(design: DesignArrays) -> Derived:
    """:func:`derive` on a batch: every field an array of ``design.shape``."""
    f, sp, j, lz = design.flaps, design.spine, design.jamming, design.laser
    radius = f.diameter / 2.0
    alpha = np.where(np.isnan(f.inclination), _asin(f.strip_curvature / 360.0),
                     np.radians(f.inclination))
    sin_a = np.sin(alpha)
    s = radius / sin_a
    delta = 2.0 * math.pi * sin_a / f.flaps_per_turn
    half_chord = np.sin(delta / 2.0)

    r_inner_root = s - f.central_strip_height / 2.0
    r_inner_tip = r_inner_root - f.flap_length
    taper_half = np.radians(f.flap_taper) / 2.0
    tip_width = f.flap_width - 2.0 * f.flap_length * _tan(taper_half)
    root_gap = 2.0 * r_inner_root * half_chord - f.flap_width
    tip_gap = 2.0 * r_inner_tip * half_chord - tip_width
    need = (f.flap_width + lz.min_web - 2.0 * r_inner_tip * half_chord) / (2.0 * f.flap_length)
    taper_min = 2.0 * np.degrees(_atan(np.maximum(need, 0.0)))

    loops = f.turns - 1
    per_loop = _asin(f.slot_length / f.diameter)
    bend = loops * per_loop
    l_min = loops * (f.slot_hole_distance - f.slot_length / 2.0) + f.central_strip_height
    l_max = loops * (f.slot_hole_distance + f.slot_length / 2.0) + f.central_strip_height
    l_neutral = loops * f.slot_hole_distance + f.central_strip_height

    axial_span = (f.central_strip_height + 2.0 * f.flap_length) * np.cos(alpha)
    overlap = np.floor(axial_span / f.slot_hole_distance)
    overlap_ext = np.floor(axial_span / (f.slot_hole_distance + f.slot_length / 2.0))
    force = (j.friction_coefficient * overlap * j.pressure * 1e3
             * (f.flap_width * 1e-3) * (f.flap_length * 1e-3))
    stack = overlap * f.sheet_thickness

    span = f.turns_per_piece * 2.0 * math.pi * sin_a
    r_out = s + f.central_strip_height / 2.0 + f.flap_length
    piece_w, piece_h = sector_bbox(np.maximum(r_inner_tip, 0.0), r_out, span)

    gaps = sp.segment_count + 1
    rigid = sp.segment_count * sp.segment_height + 2.0 * sp.end_support
    half_w = sp.segment_height / 2.0
    central_gap = beam_tip_radius(sp, sp.compressed_gap)
    min_wall = design.printer.min_wall_lines * design.printer.nozzle

    return Derived(
        inclination_deg=np.degrees(alpha),
        strip_curvature_deg=360.0 * sin_a,
        development_radius_mm=s,
        hole_pitch_mm=math.pi * f.diameter / f.flaps_per_turn,
        flap_pitch_deg=np.degrees(delta),
        flap_taper_min_deg=taper_min,
        flap_root_gap_mm=root_gap,
        flap_tip_gap_mm=tip_gap,
        flap_tip_width_mm=tip_width,
        inner_flap_tip_radius_mm=r_inner_tip,
        bend_angle_max_deg=np.degrees(bend),
        length_min_mm=l_min,
        length_max_mm=l_max,
        length_neutral_mm=l_neutral,
        min_bend_radius_mm=l_neutral / np.where(bend > 0, bend, np.nan),
        overlap_layers=overlap,
        overlap_layers_extended=overlap_ext,
        friction_force_n=force,
        layer_stack_mm=stack,
        pieces=np.ceil(f.turns / f.turns_per_piece),
        piece_width_mm=piece_w,
        piece_height_mm=piece_h,
        spine_gaps=gaps,
        rigid_total_mm=rigid,
        spine_length_min_mm=rigid + gaps * sp.compressed_gap,
        spine_length_neutral_mm=rigid + gaps * sp.neutral_gap,
        spine_length_max_mm=rigid + gaps * sp.extended_gap,
        spine_central_gap_mm=central_gap,
        beam_neutral_gap_mm=sp.beam_length * np.sin(np.radians(sp.neutral_angle)) - half_w,
        beam_max_gap_mm=sp.beam_length - half_w,
        sheath_inner_diameter_mm=f.diameter - stack - 2.0 * design.membranes.thickness,
        min_wall_mm=min_wall,
        laser_usable_width_mm=lz.bed_width - 2.0 * lz.margin,
        laser_usable_height_mm=lz.bed_height - 2.0 * lz.margin - lz.label_strip,
        inner_membrane_radius_mm=radius - stack / 2.0 - design.membranes.thickness,
        layer_inner_radius_mm=radius - stack / 2.0,
        layer_outer_radius_mm=radius + stack / 2.0,
        ligament_count=gaps * sp.ligaments_per_gap,
        # the inner membrane lies inside the layer stack, the outer outside it; the outer one is
        # seated a seat length further down each termination (chapter)
        inner_membrane_width_mm=math.pi * (f.diameter - stack - design.membranes.thickness)
        + design.membranes.glue_overlap,
        inner_membrane_height_mm=l_neutral + 2 * design.terminations.seat_length,
        outer_membrane_width_mm=math.pi * (f.diameter + stack + design.membranes.thickness)
        + design.membranes.glue_overlap,
        outer_membrane_height_mm=l_neutral + 4 * design.terminations.seat_length,
        termination=termination_layout(design, radius, stack, min_wall),
    )

