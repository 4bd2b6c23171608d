"""Derived quantities of a continuum-robot design, computed once, here: its rules (CR5xx), its
Cosserat model (:mod:`fabkit.control.rod`), its parts and its guide read them and never compute them
again. The link's are in :mod:`fabkit.derived.quantities`."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from fabkit.params.continuum import ContinuumDesign


@dataclass(frozen=True)
class ContinuumDerived:
    """Quantities computed once from a continuum design (mm, N, MPa, g)."""

    pitch_mm: float
    """Disc thickness plus gap: the length of one compressible section."""
    sections: int
    """Compressible sections (discs - 1)."""
    length_mm: float
    """Rod length from the base disc's centre to the tip disc's centre."""
    spine_area_mm2: float
    """Cross-section area of all spines together."""
    second_moment_mm4: float
    """Second moment of area I_xx = I_yy of the spine group about the robot axis."""
    polar_moment_mm4: float
    """J = I_xx + I_yy (ERRATA 2.6)."""
    shear_modulus_mpa: float
    """G = E / (2 (1 + nu))."""
    disc_mass_g: float
    """Mass of one disc."""
    spine_mass_g: float
    """Mass of one spine over the rod length."""
    line_density_g_per_mm: float
    """Mass per mm of rod: discs and spines smeared along the length."""
    max_section_compression_mm: float
    """c_spine times the compression limit."""
    narrowest_hole_web_mm: float
    """Smallest wall between any two holes of a disc (tendon holes and spine sockets)."""

    def as_dict(self) -> dict[str, object]:
        """Every quantity by name, as the JSON report lists them."""
        return asdict(self)


def printed_counts(design: ContinuumDesign) -> dict[str, int]:
    """Copies of each printed part the robot needs: the discs above the base, one base plate, the
    spines, a connector per tendon."""
    return {
        "disc": design.discs.count - 1,
        "base": 1,
        "spine": design.spines.count,
        "connector": design.tendons.count,
    }


def hole_centres(design: ContinuumDesign) -> list[tuple[float, float, float]]:
    """(x, y, radius) of every tendon hole and spine socket of a disc, mm: tendon 1 at +x, the
    spines from ``spines.angle_offset``, both counter-clockwise seen from the tip."""
    t, s, d = design.tendons, design.spines, design.discs
    out = []
    for k in range(t.count):
        a = 2 * math.pi * k / t.count
        out.append((t.radius * math.cos(a), t.radius * math.sin(a), d.tendon_hole_diameter / 2))
    for k in range(s.count):
        a = math.radians(s.angle_offset) + 2 * math.pi * k / s.count
        out.append((s.radius * math.cos(a), s.radius * math.sin(a), d.socket_diameter / 2))
    return out


def narrowest_web_between_holes(design: ContinuumDesign) -> float:
    """Smallest wall between any two holes of a disc (tendon holes and spine sockets), mm."""
    holes = hole_centres(design)
    best = math.inf
    for i, (x1, y1, r1) in enumerate(holes):
        for x2, y2, r2 in holes[i + 1 :]:
            best = min(best, math.hypot(x1 - x2, y1 - y2) - r1 - r2)
    return best


def derive_continuum(design: ContinuumDesign) -> ContinuumDerived:
    """The derived quantities of a continuum design.

    The spine group's second moment is the parallel-axis sum over the spines at ``spines.radius``
    (each a round section of ``spines.section_diameter``); the masses are solid PETG discs less
    their holes and solid TPU rods."""
    d, s = design.discs, design.spines
    pitch = d.thickness + d.spacing
    sections = d.count - 1
    a_one = math.pi * s.section_diameter**2 / 4
    i_own = math.pi * s.section_diameter**4 / 64
    angles = [math.radians(s.angle_offset) + 2 * math.pi * k / s.count for k in range(s.count)]
    i_xx = sum(i_own + a_one * (s.radius * math.sin(a)) ** 2 for a in angles)
    i_yy = sum(i_own + a_one * (s.radius * math.cos(a)) ** 2 for a in angles)
    holes = design.tendons.count * d.tendon_hole_diameter**2 + s.count * d.socket_diameter**2 + d.bore**2
    disc_volume = math.pi / 4 * (d.diameter**2 - holes) * d.thickness
    disc_mass = disc_volume * d.density / 1000.0
    length = sections * pitch
    spine_mass = a_one * length * s.density / 1000.0
    line = (d.count * disc_mass + s.count * spine_mass) / length
    return ContinuumDerived(
        pitch_mm=pitch,
        sections=sections,
        length_mm=length,
        spine_area_mm2=s.count * a_one,
        second_moment_mm4=0.5 * (i_xx + i_yy),
        polar_moment_mm4=i_xx + i_yy,
        shear_modulus_mpa=s.modulus / (2 * (1 + s.poisson_ratio)),
        disc_mass_g=disc_mass,
        spine_mass_g=spine_mass,
        line_density_g_per_mm=line,
        max_section_compression_mm=s.compressibility * s.compression_limit,
        narrowest_hole_web_mm=narrowest_web_between_holes(design),
    )
