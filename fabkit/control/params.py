"""The parameter model of the tendon-driven continuum robot (chapter, "Autonomous Reconfiguration").

One TOML file describes the printable robot (discs, compressible spines, tendons, base, motor
connector) and the numbers its Cosserat model needs. Lengths are in mm, forces in N, moduli in MPa
(N/mm2), densities in g/cm3, angles in degrees. As for the link (:mod:`fabkit.params.model`), the
bounds here refuse absurd values; whether a design works is for the rules in
:mod:`fabkit.control.rules`.

Reading of the chapter's geometry (ERRATA 4): "12 discs with 0.01 m space between them" and "0.22 m
overall" agree as 11 pitches of 20 mm, a 10 mm disc plus a 10 mm gap. The rod of the model runs from
the centre of the base disc (s = 0) to the centre of the tip disc (s = 220 mm); each of the 11 pitches
is one compressible section.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, model_validator

from fabkit.params.load import ParameterError, read_toml, validate
from fabkit.params.units import UnitError, parse_quantity

# Units fabkit.params.units does not know: their value in a unit it does know.
_VIA = {"MPa": ("kPa", 1e-3), "g": ("g", 1.0), "mm/N": ("mm/N", 1.0)}


def _reader(unit: str):
    base, factor = _VIA.get(unit, (unit, 1.0))

    def read(value: Any) -> Any:
        if isinstance(value, bool):
            raise ValueError("a number is required, not true/false")
        if isinstance(value, str):
            try:
                value = parse_quantity(value, base) * factor
            except UnitError as exc:
                raise ValueError(str(exc).replace(base, unit) if base != unit else str(exc)) from None
        if isinstance(value, float) and not math.isfinite(value):
            raise ValueError(f"{value} is not a finite number (NaN and infinity are refused)")
        return value

    return read


_MM = BeforeValidator(_reader("mm"))
_N = BeforeValidator(_reader("N"))
_MPA = BeforeValidator(_reader("MPa"))
_DEG = BeforeValidator(_reader("deg"))
_DENSITY = BeforeValidator(_reader("g/cm3"))
_MM_PER_N = BeforeValidator(_reader("mm/N"))
_G = BeforeValidator(_reader("g"))


def _f(unit: str, **bounds: Any) -> Any:
    return Field(allow_inf_nan=False, json_schema_extra={"unit": unit}, **bounds)


def _i(unit: str, **bounds: Any) -> Any:
    return Field(strict=True, json_schema_extra={"unit": unit}, **bounds)


class Model(BaseModel):
    model_config = ConfigDict(
        extra="forbid", frozen=True, use_attribute_docstrings=True, validate_default=True
    )


class Discs(Model):
    """The rigid PETG discs that carry the spines and guide the tendons."""

    count: Annotated[int, _i("discs", ge=2, le=200)] = 12
    """Number of discs, base disc and tip disc included (chapter: 12)."""
    thickness: Annotated[float, _MM, _f("mm", gt=0, le=100)] = 10.0
    """Axial thickness of one disc."""
    spacing: Annotated[float, _MM, _f("mm", gt=0, le=200)] = 10.0
    """Free gap between neighbouring discs in the relaxed state (chapter: 0.01 m)."""
    diameter: Annotated[float, _MM, _f("mm", gt=5, le=500)] = 40.0
    """Outer diameter of a disc."""
    bore: Annotated[float, _MM, _f("mm", ge=0, le=400)] = 12.0
    """Diameter of the central bore that lets cables pass through the robot (0: none)."""
    tendon_hole_diameter: Annotated[float, _MM, _f("mm", gt=0, le=20)] = 1.5
    """Diameter of the holes the tendons run through (at tendons.radius)."""
    socket_diameter: Annotated[float, _MM, _f("mm", gt=0, le=50)] = 3.3
    """Diameter of the sockets the spines are pushed through (at spines.radius)."""
    density: Annotated[float, _DENSITY, _f("g/cm3", gt=0, le=25)] = 1.27
    """Density of the printed discs (PETG, solid)."""


class Spines(Model):
    """The four compressible TPU spines and their measured compressibility."""

    count: Annotated[int, _i("spines", ge=3, le=12)] = 4
    """Number of spines, spaced equally around the disc (chapter: 4)."""
    radius: Annotated[float, _MM, _f("mm", gt=0, le=250)] = 10.0
    """Radius of the circle the spine centres lie on."""
    angle_offset: Annotated[float, _DEG, _f("deg", ge=-180, le=180)] = 45.0
    """Angle of the first spine from +x (the first tendon's direction), counter-clockwise seen from
    the tip."""
    section_diameter: Annotated[float, _MM, _f("mm", gt=0, le=50)] = 3.0
    """Diameter of the round cross-section of one spine."""
    modulus: Annotated[float, _MPA, _f("MPa", gt=0, le=1e6)] = 26.0
    """Young's modulus E of the spine material (TPU 95A)."""
    modulus_source: str = Field(
        default="Ultimaker TPU 95A technical data sheet: tensile modulus 26 MPa (ISO 527)", max_length=300
    )
    """Where the modulus comes from (a data sheet, a test, a calibration)."""
    poisson_ratio: Annotated[float, _f("1", ge=0, lt=0.5)] = 0.45
    """Poisson's ratio nu of the spine material; G = E / (2 (1 + nu))."""
    density: Annotated[float, _DENSITY, _f("g/cm3", gt=0, le=25)] = 1.21
    """Density of the spine material."""
    compressibility: Annotated[float, _MM_PER_N, _f("mm/N", ge=0, le=100)] = 0.2
    """c_spine: shortening of one compressible section per newton of axial compression (chapter:
    0.2 mm/N, measured)."""
    compression_limit: Annotated[float, _N, _f("N", gt=0, le=10000)] = 20.0
    """Largest compression force the linear law holds to (chapter: 20 N); beyond it a section
    shortens no further (c_spine times the limit) except by the spines' own EA."""


class Tendons(Model):
    """The steel tendons, their routing and the Teflon conduits to the motors."""

    count: Annotated[int, _i("tendons", ge=1, le=12)] = 4
    """Number of tendons, spaced equally; tendon 1 at +x, numbered counter-clockwise seen from the
    tip (chapter: 4)."""
    radius: Annotated[float, _MM, _f("mm", gt=0, le=250)] = 15.0
    """Radius of the circle the tendon holes lie on (r_i of the tendon model)."""
    routing: Literal["straight"] = "straight"
    """Tendon path through the discs: "straight" (parallel to the spine, r_i constant)."""
    diameter: Annotated[float, _MM, _f("mm", gt=0, le=10)] = 0.5
    """Diameter of the steel wire."""
    modulus: Annotated[float, _MPA, _f("MPa", gt=0, le=1e6)] = 200000.0
    """Young's modulus of the wire (steel: 200 GPa); the tendons' stretch keeps four taut tendons
    statically determinate (ERRATA 4)."""
    conduit_length: Annotated[float, _MM, _f("mm", ge=0, le=10000)] = 250.0
    """l^q: fixed length of tendon in the incompressible Teflon tube from the base plate to the motor;
    a tendon's length l_i is l^q plus its path through the spine, l^B."""
    max_tension: Annotated[float, _N, _f("N", gt=0, le=10000)] = 40.0
    """Largest tension a motor may apply; a solve that needs more is reported as not converged."""
    tube_outer_diameter: Annotated[float, _MM, _f("mm", gt=0, le=20)] = 2.0
    """Outer diameter of the Teflon (PTFE) tube that guides a tendon to its motor."""


class Base(Model):
    """The base plate the spine stands on and that holds the Teflon tubes, and its mounting."""

    diameter: Annotated[float, _MM, _f("mm", gt=5, le=1000)] = 60.0
    """Outer diameter of the base plate."""
    thickness: Annotated[float, _MM, _f("mm", gt=0, le=100)] = 8.0
    """Thickness of the base plate."""
    bolt_circle_diameter: Annotated[float, _MM, _f("mm", gt=0, le=1000)] = 50.0
    """Bolt circle of the mounting holes."""
    bolt_diameter: Annotated[float, _MM, _f("mm", gt=0, le=30)] = 3.4
    """Clearance hole of the mounting bolts (M3: 3.4 mm)."""
    bolt_count: Annotated[int, _i("bolts", ge=2, le=24)] = 4
    """Mounting bolts on the bolt circle."""
    orientation: Literal["upright", "hanging", "horizontal"] = "upright"
    """How the robot is mounted: "upright" (gravity along -z), "hanging" (gravity along +z) or
    "horizontal" (gravity along -x)."""
    tip_mass: Annotated[float, _G, _f("g", ge=0, le=100000)] = 0.0
    """Mass carried at the tip (an end effector or a marker), in grams."""


class Connector(Model):
    """The printed connector that joins a tendon to its motor's lead screw, with its cable
    tensioner (an M4 bolt pushing a cable seat)."""

    lead_screw_diameter: Annotated[float, _MM, _f("mm", gt=0, le=50)] = 8.0
    """Diameter of the lead screw nut's bore (T8: 8 mm)."""
    nut_flange_diameter: Annotated[float, _MM, _f("mm", gt=0, le=100)] = 22.0
    """Flange diameter of the lead-screw nut."""
    nut_bolt_circle: Annotated[float, _MM, _f("mm", gt=0, le=100)] = 16.0
    """Bolt circle of the nut flange's M3 screws."""
    tensioner_bolt: Annotated[float, _MM, _f("mm", gt=0, le=20)] = 4.0
    """Nominal diameter of the tensioner bolt (chapter: M4)."""
    tensioner_travel: Annotated[float, _MM, _f("mm", gt=0, le=100)] = 12.0
    """Travel of the cable seat, the most the tensioner can shorten a tendon by."""
    width: Annotated[float, _MM, _f("mm", gt=0, le=200)] = 30.0
    """Outer width of the connector block."""
    length: Annotated[float, _MM, _f("mm", gt=0, le=300)] = 40.0
    """Outer length of the connector block, along the tendon."""
    height: Annotated[float, _MM, _f("mm", gt=0, le=200)] = 14.0
    """Outer height of the connector block."""


class Printing(Model):
    """What the printer can make."""

    min_wall: Annotated[float, _MM, _f("mm", gt=0, le=20)] = 1.2
    """Thinnest wall that prints reliably (three 0.4 mm perimeters)."""
    min_web: Annotated[float, _MM, _f("mm", gt=0, le=20)] = 0.8
    """Thinnest web left between a hole and an edge or another hole (two perimeters)."""
    nozzle_diameter: Annotated[float, _MM, _f("mm", gt=0, le=5)] = 0.4
    """Nozzle diameter."""
    bed_size: Annotated[float, _MM, _f("mm", gt=10, le=2000)] = 250.0
    """Side of the (square) print bed, for the plates."""


class Solver(Model):
    """Numerical settings of the Cosserat model."""

    steps_per_section: Annotated[int, _i("steps", ge=1, le=200)] = 2
    """Fixed RK4 steps per compressible section (tests/control/test_rod.py measures convergence)."""
    tolerance: Annotated[float, _f("1", gt=0, le=1)] = 1e-9
    """Shooting tolerance on the scaled residual (force / (EI/L), moment / (EI/L) * L, mm / L)."""
    max_iterations: Annotated[int, _i("iterations", ge=1, le=500)] = 40
    """Newton iterations before a solve is reported as not converged."""
    gravity: Annotated[float, _f("m/s2", ge=0, le=100)] = 9.81
    """Gravitational acceleration (0: no gravity)."""
    smoothing: Annotated[float, _N, _f("N", ge=0, le=100)] = 0.02
    """Width over which the corners of the compression law (at 0 N and at the limit) are rounded, so
    that the shooting stays smooth."""


class Meta(Model):
    """Name, description and provenance (not used by any computation)."""

    name: str = Field(default="continuum", min_length=1, max_length=80, pattern=r"^[A-Za-z0-9_.-]+$")
    """Design name, used for output file names."""
    description: str = Field(default="", max_length=500)
    """One line describing the design."""
    provenance: dict[str, str] = Field(default_factory=dict, max_length=500)
    """Where each value comes from: field name -> source."""


class ContinuumDesign(Model):
    """A tendon-driven continuum robot with a compressible flexible spine."""

    meta: Meta = Meta()
    discs: Discs = Discs()
    spines: Spines = Spines()
    tendons: Tendons = Tendons()
    base: Base = Base()
    connector: Connector = Connector()
    printing: Printing = Printing()
    solver: Solver = Solver()

    @model_validator(mode="after")
    def _fits(self) -> ContinuumDesign:
        d = self.discs
        if d.bore >= d.diameter:
            raise ValueError(
                f"discs.bore: {d.bore:g} mm must be smaller than discs.diameter ({d.diameter:g} mm)"
            )
        for name, r in (("tendons.radius", self.tendons.radius), ("spines.radius", self.spines.radius)):
            if r >= d.diameter / 2:
                raise ValueError(
                    f"{name}: {r:g} mm must be smaller than the disc radius "
                    f"(discs.diameter / 2 = {d.diameter / 2:g} mm)"
                )
        return self


@dataclass(frozen=True)
class Derived:
    """Quantities computed once from a design; the rules, the model and the parts read them here."""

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


def derive(design: ContinuumDesign) -> Derived:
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
    return Derived(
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
    )


# ---------------------------------------------------------------------------------------------
# loading


def design_from_dict(data: dict, source: str = "") -> ContinuumDesign:
    """A validated design from plain data; every problem in one :class:`ParameterError`."""
    return validate(ContinuumDesign, data, source)


def load_design(path: str | Path) -> ContinuumDesign:
    """Read and validate a continuum-robot parameter file (TOML)."""
    return design_from_dict(read_toml(path), str(path))


def preset_names() -> list[str]:
    folder = resources.files("fabkit.control") / "presets"
    return sorted(p.name.removesuffix(".toml") for p in folder.iterdir() if p.name.endswith(".toml"))


def load_preset(name: str) -> ContinuumDesign:
    """A built-in continuum-robot preset by name (``"chapter-continuum"``)."""
    import difflib

    if name not in preset_names():
        close = difflib.get_close_matches(name, preset_names(), n=1)
        hint = f"; did you mean '{close[0]}'?" if close else ""
        raise ParameterError(
            [f"preset: unknown continuum preset {name!r}{hint} (known: {', '.join(preset_names())})"], name
        )
    text = (resources.files("fabkit.control") / "presets" / f"{name}.toml").read_text("utf-8")
    return design_from_dict(tomllib.loads(text), f"preset:{name}")


def load_robot_spec(spec: str | Path) -> tuple[ContinuumDesign, str]:
    """A design from a preset name or a file path; (design, source)."""
    text = str(spec)
    if text.startswith("preset:"):
        text = text.removeprefix("preset:")
        return load_preset(text), f"preset:{text}"
    if not text.endswith(".toml") and not Path(text).exists() and text in preset_names():
        return load_preset(text), f"preset:{text}"
    return load_design(text), text


DEFAULT_PRESET = "chapter-continuum"


# ---------------------------------------------------------------------------------------------
# writing


def printed_counts(design: ContinuumDesign) -> dict[str, int]:
    """Copies of each printed part the robot needs: the discs above the base, one base plate, the
    spines, a connector per tendon."""
    return {
        "disc": design.discs.count - 1,
        "base": 1,
        "spine": design.spines.count,
        "connector": design.tendons.count,
    }


def params_sha256(design: ContinuumDesign) -> str:
    """A stable hash of the parameters that decide the outputs (everything but [meta])."""
    import hashlib
    import json

    text = json.dumps(design.model_dump(mode="json", exclude={"meta"}), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _toml_value(value: Any) -> str:
    import json

    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return repr(value)
    return json.dumps(str(value), ensure_ascii=False)  # a TOML basic string is a JSON string


def parameter_file(design: ContinuumDesign) -> str:
    """The resolved design as a TOML parameter file that :func:`load_design` reads back to the same
    design: every field, each preceded by its description and unit as a comment."""
    lines = [f"# fabkit continuum parameter file: {design.meta.name} (every value resolved)", ""]
    for section, model in design:
        lines.append(f"[{section}]")
        provenance: dict[str, str] = {}
        for name, info in type(model).model_fields.items():
            value = getattr(model, name)
            if isinstance(value, dict):
                provenance = value
                continue
            unit = (
                (info.json_schema_extra or {}).get("unit", "")
                if isinstance(info.json_schema_extra, dict)
                else ""
            )
            doc = " ".join((info.description or "").split())
            comment = f"{doc} [{unit}]" if unit and unit != "1" else doc
            if comment:
                lines.append(f"# {comment}")
            lines.append(f"{name} = {_toml_value(value)}")
        if provenance:
            lines += ["", f"[{section}.provenance]"]
            lines += [f"{_toml_value(k)} = {_toml_value(v)}" for k, v in provenance.items()]
        lines.append("")
    return "\n".join(lines)
