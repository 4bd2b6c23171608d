"""Golden files that never skip: every DXF, SVG, PDF, STEP and 3MF of both presets' bundles is
compared with tests/golden/ as a structural summary read by an independent reader (entities,
layers and coordinates to 1e-6 mm; elements; pages and text; solids, faces, volume and box;
objects and triangles); the laser and guide files are also compared byte for byte with the writer
libraries the test extra pins. ``pytest --regen-golden`` rewrites them (and the PNG previews, for a
reviewer) and then compares as usual."""

from __future__ import annotations

import json
from importlib.metadata import version
from pathlib import Path

import pytest

from fabkit.cli import main
from tests.summaries import READERS

GOLDEN = Path(__file__).resolve().parents[1] / "golden"
PRESETS = ("tutorial", "chapter")
WRITERS = ("ezdxf", "reportlab")  # pinned in pyproject.toml's test extra


def byte_files(bundle: Path) -> list[str]:
    """The files whose bytes are golden: the laser sheets and the sewing guide."""
    return sorted(
        str(p.relative_to(bundle))
        for p in bundle.rglob("*")
        if p.is_file() and p.parts[-2] in ("laser", "guides")
    )


def summaries(bundle: Path) -> dict:
    return {
        str(p.relative_to(bundle)): READERS[p.suffix](p.read_bytes())
        for p in sorted(bundle.rglob("*"))
        if p.is_file() and p.suffix in READERS
    }


def _regenerate(preset: str, bundle: Path) -> None:
    golden = GOLDEN / preset
    if golden.exists():
        for old in sorted(golden.rglob("*"), reverse=True):
            old.unlink() if old.is_file() else old.rmdir()
    for rel in byte_files(bundle):
        (golden / rel).parent.mkdir(parents=True, exist_ok=True)
        (golden / rel).write_bytes((bundle / rel).read_bytes())
    for png in sorted((bundle / "previews").glob("*.png")):
        (golden / "previews").mkdir(parents=True, exist_ok=True)
        (golden / "previews" / png.name).write_bytes(png.read_bytes())
    (golden / "summaries.json").write_text(json.dumps(summaries(bundle), indent=1) + "\n")
    (golden / "versions.json").write_text(json.dumps({lib: version(lib) for lib in WRITERS}, indent=2) + "\n")


@pytest.fixture(scope="module")
def goldens(full_bundles, request):
    if request.config.getoption("--regen-golden"):
        for preset in PRESETS:
            _regenerate(preset, full_bundles[preset])
    return full_bundles


@pytest.mark.parametrize("preset", PRESETS)
def test_every_file_matches_its_golden_summary(goldens, preset):
    expected = json.loads((GOLDEN / preset / "summaries.json").read_text())
    found = summaries(goldens[preset])
    assert sorted(found) == sorted(expected), "files added or missing: regenerate the goldens"
    for rel in expected:
        assert found[rel] == expected[rel], rel


@pytest.mark.parametrize("preset", PRESETS)
def test_laser_and_guide_bytes_match(goldens, preset):
    recorded = json.loads((GOLDEN / preset / "versions.json").read_text())
    installed = {lib: version(lib) for lib in WRITERS}
    assert installed == recorded, (
        f"the test extra pins {recorded}; installed {installed} (the summaries still compare)"
    )
    bundle = goldens[preset]
    assert byte_files(bundle) == sorted(
        str(p.relative_to(GOLDEN / preset))
        for p in (GOLDEN / preset).rglob("*")
        if p.is_file() and p.parts[-2] in ("laser", "guides")
    )
    for rel in byte_files(bundle):
        assert (bundle / rel).read_bytes() == (GOLDEN / preset / rel).read_bytes(), rel


@pytest.mark.parametrize("preset", PRESETS)
def test_no_orphaned_goldens(goldens, preset):
    bundle = goldens[preset]
    wanted = set(byte_files(bundle)) | {"summaries.json", "versions.json"}
    wanted |= {f"previews/{p.name}" for p in (bundle / "previews").glob("*.png")}
    present = {str(p.relative_to(GOLDEN / preset)) for p in (GOLDEN / preset).rglob("*") if p.is_file()}
    assert present <= wanted, f"orphaned golden files: {sorted(present - wanted)}"
    assert {p.name for p in GOLDEN.iterdir()} <= set(PRESETS)


def test_two_builds_give_the_same_bytes(tutorial_laser_bundle, tmp_path):
    again = tmp_path / "again"
    assert main(["build", "--preset", "tutorial", "-o", str(again), "--only", "laser", "-q"]) == 0
    for path in sorted(tutorial_laser_bundle.rglob("*")):
        if path.is_file():
            rel = path.relative_to(tutorial_laser_bundle)
            assert (again / rel).read_bytes() == path.read_bytes(), rel
