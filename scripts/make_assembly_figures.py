"""Figures of docs/assembly.md, rendered from the tutorial design.

    PYTHONPATH=. python scripts/make_assembly_figures.py [--out docs/images]

- assembly-section.png: the assembled link cut along its axis at the proximal end (the STEP's
  named solids, sectioned by trimesh), with the stack-up's heights;
- termination-mounting.png: the vacuum termination cut through its hose socket and a bolt;
- spine-spring.png: the spine's spring force against the layers' holding force over the length
  range, and the coupled length-bend envelope.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from fabkit.derived import derive  # noqa: E402
from fabkit.derived.envelope import max_bend_rad  # noqa: E402
from fabkit.params import load_preset  # noqa: E402

COLOURS = {
    "termination-proximal": "#1e6ec8",
    "termination-distal": "#1e6ec8",
    "spine": "#f08c14",
    "layers": "#808080",
    "membrane-inner": "#c8a050",
    "membrane-outer": "#c8a050",
}


def section(shape, normal=(0.0, 1.0, 0.0), origin=(0.0, 0.0, 0.0)):
    """Closed polygons (x, z) of a cadquery shape cut by a plane (trimesh)."""
    import trimesh

    vertices, triangles = shape.tessellate(0.02, 0.1)
    mesh = trimesh.Trimesh(np.array([v.toTuple() for v in vertices]), np.array(triangles))
    cut = mesh.section(plane_origin=origin, plane_normal=normal)
    if cut is None:
        return []
    out = []
    for line in cut.discrete:
        out.append(np.column_stack([line[:, 0], line[:, 2]]))
    return out


def assembly_section(design, derived, out: Path) -> None:
    from fabkit.generators.assembly import link_assembly

    parts = link_assembly(design, derived)
    fig, ax = plt.subplots(figsize=(8, 6.5))
    for p in parts:
        for poly in section(p.solid):
            keep = poly[:, 1] <= 62
            if keep.any():
                ax.fill(poly[:, 0], poly[:, 1], color=COLOURS[p.name], alpha=0.85, lw=0.3, ec="k")
    lay = derived.termination
    for z, label in [
        (0.0, "mounting face"),
        (lay.flange_top, "flange top"),
        (lay.collar_top, "outer-membrane seat"),
        (lay.outer_seat_top, "layer seat (inner membrane + layers)"),
        (lay.inner_seat_top, "end-support socket floor"),
        (lay.support_top, "spine starts (first gap)"),
    ]:
        ax.axhline(z, color="k", lw=0.3, ls=":")
        ax.text(-lay.flange_radius - 2, z + 0.3, f"{label}  z = {z:g}", ha="right", fontsize=7)
    ax.set_xlim(-lay.flange_radius - 45, lay.flange_radius + 2)
    ax.set_ylim(-2, 62)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("z (mm), from the proximal mounting face")
    ax.set_title(
        f"{design.meta.name}: the assembled link cut along its axis (proximal end)\n"
        "blue terminations, orange spine, grey layers, ochre membranes",
        fontsize=9,
    )
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)


def termination_section(design, derived, out: Path) -> None:
    from fabkit.generators.parts import bolt_angles, termination

    part = termination(design, derived, design.terminations.vacuum_end)
    a = bolt_angles(design)[0]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    for ax, (normal, title) in zip(
        axes,
        [
            ((0.0, 1.0, 0.0), "cut through the hose socket (y = 0)"),
            ((-math.sin(a), math.cos(a), 0.0), f"cut through a bolt ({math.degrees(a):.0f} deg)"),
        ],
        strict=True,
    ):
        for poly in section(part.solid, normal):
            ax.fill(
                poly[:, 0] if normal[0] == 0 else np.hypot(poly[:, 0], 0) * np.sign(poly[:, 0]),
                poly[:, 1],
                color="#1e6ec8",
                alpha=0.85,
                lw=0.3,
                ec="k",
            )
        ax.set_aspect("equal")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("radius (mm)")
    axes[0].set_ylabel("z (mm), mounting face on the bed")
    fig.suptitle(
        f"{design.meta.name}: termination with the vacuum port, M3 through holes outside the collar",
        fontsize=10,
    )
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)


def spring_and_envelope(design, derived, out: Path) -> None:
    f, j = design.flaps, design.jamming
    d = derived
    lengths = np.linspace(d.length_min_mm, d.length_max_mm, 400)
    neutral = d.spine_length_neutral_mm
    spring = d.spine_axial_stiffness_n_per_mm * np.abs(lengths - neutral)
    pitch = (lengths - f.central_strip_height) / (f.turns - 1)
    span = (f.central_strip_height + 2 * f.flap_length) * math.cos(math.radians(d.inclination_deg))
    layers = np.floor(span / pitch)
    hold = j.friction_coefficient * layers * j.pressure * 1e3 * d.flap_area_mm2 * 1e-6
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    a1.plot(lengths, spring, label="spine spring-back k (l - l_n)")
    a1.step(lengths, hold, where="mid", label="layers' holding force mu n P A")
    a1.axhline(design.requirements.hand_force, color="k", ls="--", lw=0.8, label="hand-force requirement")
    a1.set_xlabel("link length (mm)")
    a1.set_ylabel("force (N)")
    a1.legend(fontsize=7)
    a1.set_title("axial: what the spine pushes back with, what the layers hold", fontsize=9)
    bend = np.degrees(
        max_bend_rad(
            lengths, f.turns - 1, f.central_strip_height, f.slot_hole_distance, f.slot_length, f.diameter
        )
    )
    a2.plot(lengths, bend)
    a2.axhline(d.bend_angle_max_deg, color="k", ls=":", lw=0.8, label="the old independent limit")
    a2.set_xlabel("link length (mm)")
    a2.set_ylabel("largest bend (deg)")
    a2.legend(fontsize=7)
    a2.set_title("the coupled length-bend envelope", fontsize=9)
    fig.suptitle(f"{design.meta.name}", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="docs/images")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    design = load_preset("tutorial")
    derived = derive(design)
    assembly_section(design, derived, out / "assembly-section.png")
    termination_section(design, derived, out / "termination-mounting.png")
    spring_and_envelope(design, derived, out / "spine-spring.png")


if __name__ == "__main__":
    main()
