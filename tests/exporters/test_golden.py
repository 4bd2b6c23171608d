"""Byte-reproducible DXF, SVG and PDF: two builds agree, and the tutorial matches tests/golden/.

Golden bytes hold for the library versions recorded in tests/golden/versions.json; with other
versions of ezdxf or reportlab the comparison is skipped (regenerate with --regen-golden), while
the build-twice check always runs. --regen-golden also writes PNG previews for review.
"""

from __future__ import annotations

import json
from importlib.metadata import version
from pathlib import Path

import pytest

from fabkit.cli import main

GOLDEN = Path(__file__).resolve().parents[1] / "golden" / "tutorial"
FILES = ["laser/flap-sheet-01.dxf", "laser/flap-sheet-01.svg", "laser/membranes.dxf",
         "laser/membranes.svg", "guides/sewing-route.svg", "guides/sewing-route.pdf"]
LIBRARIES = ("ezdxf", "reportlab")


def test_two_builds_give_the_same_bytes(tutorial_laser_bundle, tmp_path):
    again = tmp_path / "again"
    assert main(["build", "--preset", "tutorial", "-o", str(again), "--only", "laser", "-q"]) == 0
    for path in sorted(tutorial_laser_bundle.rglob("*")):
        if path.is_file():
            rel = path.relative_to(tutorial_laser_bundle)
            assert (again / rel).read_bytes() == path.read_bytes(), rel


def test_golden_files(tutorial_laser_bundle, regen_golden):
    versions = {lib: version(lib) for lib in LIBRARIES}
    if regen_golden:
        from fabkit.exporters.plot import drawing_png  # noqa: F401  (previews below)

        for rel in FILES:
            dest = GOLDEN / rel
            dest.parent.mkdir(parents=True, exist_ok=True)
            dest.write_bytes((tutorial_laser_bundle / rel).read_bytes())
        (GOLDEN / "versions.json").write_text(json.dumps(versions, indent=2) + "\n")
        _write_previews()
        pytest.skip("golden files regenerated")
    recorded = json.loads((GOLDEN / "versions.json").read_text())
    if recorded != versions:
        pytest.skip(f"golden files are for {recorded}, installed {versions}: "
                    "run pytest --regen-golden to compare")
    for rel in FILES:
        assert (tutorial_laser_bundle / rel).read_bytes() == (GOLDEN / rel).read_bytes(), rel


def _write_previews() -> None:
    from fabkit.derived import derive
    from fabkit.exporters.plot import drawing_png
    from fabkit.generators.laser import flap_sheets, membrane_sheets
    from fabkit.params import load_preset

    design = load_preset("tutorial")
    derived = derive(design)
    previews = GOLDEN / "previews"
    previews.mkdir(exist_ok=True)
    (previews / "flap-sheet-01.png").write_bytes(drawing_png(flap_sheets(design, derived, {})[0]))
    (previews / "membranes.png").write_bytes(drawing_png(membrane_sheets(design, derived, {})[0]))
