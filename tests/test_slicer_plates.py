"""Every plate of the three presets sliced by PrusaSlicer with the profile its bundle ships
(print/prusaslicer/rigid.ini, flexible.ini), against the bundle's own figures (issues 23 and 28):
the BOM's filament per material within 10 % of PrusaSlicer's plates, and per plate the print
report's filament within 10 % and its support within 20 % of what PrusaSlicer extrudes as support
(its ``;TYPE:Support material`` and ``Support material interface``). The print model never calls
PrusaSlicer; this test is where the two meet."""

from __future__ import annotations

import csv
import json
import re
import subprocess
import tomllib
from pathlib import Path

import pytest

from fabkit.slicing import executable, parse_gcode
from tests.own_process import fabkit_in_own_process
from tests.slicer import needs_slicer

PRESETS = ["tutorial", "chapter", "chapter-continuum"]


@pytest.fixture(scope="module", params=PRESETS)
def bundle(request, tmp_path_factory) -> Path:
    """The preset's bundle, built by the real command in its own process."""
    if executable() is None:
        pytest.skip("prusa-slicer is not on the PATH (CI installs Debian's prusa-slicer package)")
    pytest.importorskip("cadquery", reason="the plates are CAD parts (fabkit-malleable[print])")
    target = tmp_path_factory.mktemp("plates") / request.param
    fabkit_in_own_process("build", "--preset", request.param, "-o", str(target), "-q")
    return target


def _profile(bundle: Path, plate: Path) -> tuple[Path, float, str]:
    """The shipped profile of a plate's material, its filament density and type."""
    kind = "flexible" if "-flexible-" in plate.name else "rigid"
    ini = bundle / "print" / "prusaslicer" / f"{kind}.ini"
    text = ini.read_text()
    density = float(re.search(r"^filament_density = ([\d.]+)$", text, re.M).group(1))
    return ini, density, re.search(r"^filament_type = (\w+)$", text, re.M).group(1)


def _sliced(bundle: Path, plate: Path, ini: Path, tmp: Path):
    out = tmp / f"{bundle.name}-{plate.stem}.gcode"
    subprocess.run(
        [executable(), "--export-gcode", "--dont-arrange", "--load", str(ini), "-o", str(out), str(plate)],
        capture_output=True,
        check=True,
        timeout=900,
    )
    return parse_gcode(out.read_text())


def _bom_filament(bundle: Path) -> dict[str, float]:
    with open(bundle / "bom.csv", newline="", encoding="utf-8") as fh:
        rows = [r for r in csv.DictReader(fh) if r["item"].endswith("filament")]
    return {r["item"].removesuffix(" filament"): float(r["quantity"]) for r in rows}


@needs_slicer
def test_every_plate_within_10_percent_of_prusaslicer_with_the_shipped_profiles(bundle, tmp_path):
    report_file = bundle / "print" / "print-report.json"
    report = json.loads(report_file.read_text()) if report_file.exists() else None
    modelled = {Path(p["file"]).stem: p for p in (report or {}).get("plates", [])}
    bom = _bom_filament(bundle)
    materials = tomllib.loads((bundle / "parameters.toml").read_text())["materials"]
    names = {kind: materials[kind]["name"] for kind in ("rigid", "flexible")}
    per_material: dict[str, float] = {}
    plates = sorted((bundle / "print").glob("plate-*.3mf"))
    assert plates
    for plate in plates:
        ini, density, filament = _profile(bundle, plate)
        result = _sliced(bundle, plate, ini, tmp_path)
        grams = sum(result.filament_g)
        support = result.support_mm3 * density / 1000
        material = names["flexible" if filament == "FLEX" else "rigid"]
        per_material[material] = per_material.get(material, 0.0) + grams
        if plate.stem in modelled:  # the link's plates: the print report's figures, plate by plate
            row = modelled[plate.stem]
            assert row["print_model"]["filament_g"] == pytest.approx(grams, rel=0.10), plate.name
            assert row["support_mass_g"] == pytest.approx(support, rel=0.20, abs=0.05), plate.name
        else:  # the continuum robot's plates turn no support on
            assert support == 0.0, plate.name
    assert set(per_material) == set(bom)
    for material, grams in per_material.items():
        assert bom[material] == pytest.approx(grams, rel=0.10), material


@needs_slicer
def test_the_shipped_profiles_carry_the_materials(bundle):
    """The chapter's rigid parts are ABS ("3D printed ABS"): its profile prints ABS at ABS's
    temperatures and density, not the PETG profile's 240/90 C and 1.27 g/cm3 (issue 23)."""
    params = (bundle / "parameters.toml").read_text()
    rigid = (bundle / "print" / "prusaslicer" / "rigid.ini").read_text()
    flexible = (bundle / "print" / "prusaslicer" / "flexible.ini").read_text()
    if bundle.name == "chapter":
        assert 'name = "ABS"' in params
        for line in (
            "filament_type = ABS",
            "filament_density = 1.04",
            "temperature = 255",
            "bed_temperature = 110",
        ):
            assert f"\n{line}\n" in rigid, line
    else:
        assert "\nfilament_type = PETG\n" in rigid and "\nfilament_density = 1.27\n" in rigid
    assert "\nfilament_type = FLEX\n" in flexible and "\nfilament_density = 1.21\n" in flexible
