"""Regenerate the pictures in docs/images from the current code: python scripts/make_doc_figures.py

Everything is rendered from the presets' own geometry; the PDF page snapshots need pdftoppm
(poppler-utils) and are skipped without it.
"""

from __future__ import annotations

import math
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
IMAGES = ROOT / "docs" / "images"


def development_diagram(path: Path) -> None:
    """The flat development of the tutorial pattern near the apex side, annotated."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from fabkit.derived import derive
    from fabkit.geometry.contour import polyline_points
    from fabkit.geometry.flap_pattern import FlapPattern
    from fabkit.params import load_preset

    design = load_preset("chapter")  # a strongly curved strip shows the construction best
    d = derive(design)
    pat = FlapPattern(design, d)
    f = design.flaps
    fig, ax = plt.subplots(figsize=(9, 7.5), dpi=100)
    pts = polyline_points(pat.outline(), max_step_deg=0.5)
    ax.plot(*np.vstack([pts, pts[:1]]).T, color="#c03030", lw=0.8, label="piece outline")
    for h in pat.holes:
        ax.add_patch(plt.Circle(h.centre, h.diameter / 2, fill=False, color="#2040c0", lw=0.6))
    for s in pat.slots:
        sp = polyline_points(pat.slot_outline(s), max_step_deg=5)
        ax.plot(*np.vstack([sp, sp[:1]]).T, color="#2040c0", lw=0.6)
    psi = np.linspace(0, pat.span, 400)
    ax.plot(pat.s * np.cos(psi), pat.s * np.sin(psi), "k--", lw=0.6, label="strip centre line, r = s")
    for j in (0, 1, 2):
        a = pat.flap_angle(j)
        ax.plot(
            [0, (pat.r_out + f.flap_length) * math.cos(a)],
            [0, (pat.r_out + f.flap_length) * math.sin(a)],
            color="#888888",
            lw=0.5,
        )
    ax.plot(0, 0, "ko")
    ax.annotate(
        "apex O of the developed cone",
        (0, 0),
        (-60, 20),
        fontsize=9,
        arrowprops={"arrowstyle": "-", "lw": 0.5},
    )
    a0 = pat.flap_angle(0)
    ax.annotate(
        f"s = R / sin(alpha) = {pat.s:.0f} mm",
        (pat.s * math.cos(a0 / 2), pat.s * math.sin(a0 / 2)),
        (60, -40),
        fontsize=9,
        arrowprops={"arrowstyle": "->", "lw": 0.5},
    )
    ax.annotate(
        f"flap pitch delta = {d.flap_pitch_deg:.2f} deg\n(flap centre lines meet at O)",
        (0.5 * pat.r_in * math.cos(pat.flap_angle(1)), 0.5 * pat.r_in * math.sin(pat.flap_angle(1))),
        (-20, 80),
        fontsize=9,
        arrowprops={"arrowstyle": "-", "lw": 0.5},
    )
    h = pat.holes[f.flaps_per_turn + 4]
    ax.annotate(
        "guide hole (next loop)",
        h.centre,
        (h.centre[0] - 120, h.centre[1] + 40),
        fontsize=9,
        arrowprops={"arrowstyle": "->", "lw": 0.5},
    )
    s0 = pat.slots[1]
    ax.annotate(
        f"guide slot, d / cos(alpha) = {pat.hole_slot_distance:.2f} mm above the holes",
        s0.centre,
        (s0.centre[0] + 20, s0.centre[1] + 70),
        fontsize=9,
        arrowprops={"arrowstyle": "->", "lw": 0.5},
    )
    ax.set_aspect("equal")
    ax.set_xlabel("mm")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(
        "Flat development of one cut piece (chapter preset)\n"
        f"alpha = {d.inclination_deg:.2f} deg, strip curvature Psi = "
        f"{d.strip_curvature_deg:.1f} deg per turn, taper {f.flap_taper:g} deg (minimum "
        f"{d.flap_taper_min_deg:.2f} deg), {f.turns_per_piece} turns per piece",
        fontsize=10,
    )
    fig.savefig(path, metadata={"Software": None}, bbox_inches="tight")
    plt.close(fig)


def bundle_figures(bundle: Path) -> None:
    for name, target in (
        ("link.png", "link-tutorial.png"),
        ("spine-assembly.png", "spine-assembly.png"),
        ("termination-proximal.png", "termination-proximal.png"),
    ):
        shutil.copy(bundle / "previews" / name, IMAGES / target)
    if shutil.which("pdftoppm"):
        guide = bundle / "assembly-guide.pdf"
        for heading, target in (
            ("Bill of materials", "assembly-guide-bom.png"),
            ("Step 4: Trim the end flaps", "assembly-guide-page.png"),
        ):
            _pdf_page(guide, _page_of(guide, heading), IMAGES / target)
        _pdf_page(bundle / "guides" / "sewing-route.pdf", 2, IMAGES / "sewing-route-tile.png")


def _page_of(pdf: Path, heading: str) -> int:
    """The number (1-based) of the first page of ``pdf`` that begins with ``heading``: the
    pictures follow the guide's pages when steps are added or moved."""
    from pypdf import PdfReader

    pages = PdfReader(pdf).pages
    return next(i + 1 for i, page in enumerate(pages) if page.extract_text().lstrip().startswith(heading))


def _pdf_page(pdf: Path, page: int, target: Path) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(
            [
                "pdftoppm",
                "-r",
                "45",
                "-f",
                str(page),
                "-l",
                str(page),
                "-png",
                str(pdf),
                str(Path(tmp) / "p"),
            ],
            check=True,
        )
        shutil.copy(next(Path(tmp).glob("p-*.png")), target)


def main() -> None:
    from fabkit.api import load_robot
    from fabkit.cli import main as fabkit
    from fabkit.derived import derive
    from fabkit.exporters.plot import drawing_png, workspace_png
    from fabkit.generators.laser import flap_sheets
    from fabkit.params import load_preset

    IMAGES.mkdir(parents=True, exist_ok=True)
    development_diagram(IMAGES / "flap-development.png")
    for preset, dpi in (("tutorial", 60), ("chapter", 40)):
        design = load_preset(preset)
        sheet = flap_sheets(design, derive(design), {})[0]
        (IMAGES / f"flap-sheet-{preset}.png").write_bytes(drawing_png(sheet, dpi=dpi))
    from fabkit.exporters.plot import scene_png
    from fabkit.generators.figures import spine_detail_scene
    from fabkit.generators.parts import assembly_meshes, spine_assembly

    tutorial = load_preset("tutorial")
    assembly = spine_assembly(tutorial)
    (IMAGES / "spine-detail.png").write_bytes(
        scene_png(spine_detail_scene(tutorial, assembly, assembly_meshes(assembly)))
    )
    robot, _, _ = load_robot(None)
    vertices, faces = robot.workspace_grid(48, 48)
    (IMAGES / "workspace-chapter-robot.png").write_bytes(
        workspace_png(vertices, faces, robot.points, f"workspace ({robot.topology_class()})")
    )
    with tempfile.TemporaryDirectory() as tmp:
        bundle = Path(tmp) / "tutorial"
        assert fabkit(["build", "--preset", "tutorial", "-o", str(bundle), "-q"]) == 0
        bundle_figures(bundle)
    print(f"wrote {IMAGES}")


if __name__ == "__main__":
    main()
