"""`fabkit build --slice`: PrusaSlicer slices the written plates and its figures reach
print/print-report.json and the guide's plate list; without PrusaSlicer the option is refused
(exit 2, nothing written). Checked against PrusaSlicer run here on the files as written."""

from __future__ import annotations

import json
import re
import subprocess

import pytest

from fabkit.slicing import executable
from tests.slicer import needs_slicer


def test_slice_without_prusaslicer_is_refused_and_writes_nothing(run_cli, tmp_path, monkeypatch):
    empty = tmp_path / "bin"
    empty.mkdir()
    monkeypatch.setenv("PATH", str(empty))  # no prusa-slicer anywhere
    target = tmp_path / "bundle"
    code, _, err = run_cli("build", "--preset", "tutorial", "--slice", "-o", target, "-q")
    assert code == 2
    assert "prusa-slicer" in err and "install PrusaSlicer" in err and "nothing written" in err
    assert [p.name for p in tmp_path.iterdir()] == ["bin"]


@pytest.fixture(scope="module")
def sliced_bundle(tmp_path_factory):
    pytest.importorskip("cadquery", reason="the plates are CAD parts (fabkit-malleable[print])")
    if executable() is None:
        pytest.skip("prusa-slicer is not on the PATH (CI installs Debian's prusa-slicer package)")
    from fabkit.cli import main

    target = tmp_path_factory.mktemp("sliced") / "tutorial"
    assert main(["build", "--preset", "tutorial", "--slice", "-o", str(target), "-q"]) == 0
    return target


def _slice_here(plate, profile, tmp_path) -> tuple[float, float]:
    """Filament (g) and normal-mode time (s) from PrusaSlicer's G-code header, sliced here."""
    out = tmp_path / "plate.gcode"
    subprocess.run(
        [executable(), "--export-gcode", "--dont-arrange", "--load", profile, "-o", out, plate],
        check=True,
        capture_output=True,
        timeout=600,
    )
    gcode = out.read_text(errors="replace")
    grams = float(re.search(r"^; filament used \[g\] = ([\d.]+)", gcode, re.M).group(1))
    stamp = re.search(r"^; estimated printing time \(normal mode\) = (.*)$", gcode, re.M).group(1)
    seconds = sum(
        int(n) * {"d": 86400, "h": 3600, "m": 60, "s": 1}[u] for n, u in re.findall(r"(\d+)([dhms])", stamp)
    )
    return grams, seconds


@needs_slicer
def test_sliced_figures_are_prusaslicers_for_the_written_plates(sliced_bundle, tmp_path):
    report = json.loads((sliced_bundle / "print" / "print-report.json").read_text())
    plates = {p["name"]: p for p in report["plates"]}
    written = sorted(p.stem for p in (sliced_bundle / "print").glob("plate-*.3mf"))
    assert sorted(plates) == written
    for p in plates.values():
        assert p["source"] == "PrusaSlicer"
        assert p["prusaslicer"] is not None and p["print_model"]["filament_g"] > 0
        assert (p["filament_g"], p["time_s"]) == (p["prusaslicer"]["filament_g"], p["prusaslicer"]["time_s"])
    # the flexible plate sliced again here, from the bundle's own plate and profile (the tutorial
    # printer is the MK3S the shipped profiles hold), gives the same figures
    grams, seconds = _slice_here(
        sliced_bundle / "print" / "plate-flexible-1.3mf",
        sliced_bundle / "print" / "prusaslicer" / "flexible.ini",
        tmp_path,
    )
    flexible = plates["plate-flexible-1"]
    assert flexible["filament_g"] == pytest.approx(grams, abs=0.01)
    assert flexible["time_s"] == pytest.approx(seconds, abs=60)


@needs_slicer
def test_guide_plate_list_says_where_its_figures_come_from(sliced_bundle):
    text = subprocess.run(
        ["pdftotext", "-layout", sliced_bundle / "assembly-guide.pdf", "-"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    report = json.loads((sliced_bundle / "print" / "print-report.json").read_text())
    assert "PrusaSlicer's own figures" in text
    for p in report["plates"]:
        row = next(line for line in text.splitlines() if f"print/{p['name']}.3mf" in line)
        assert f"{p['filament_g']:.1f} g" in row and "PrusaSlicer" in row


@needs_slicer
def test_print_model_time_is_within_reason_of_prusaslicer_per_plate(sliced_bundle):
    """The print model's time (acceleration, corners, retractions; fabkit.geometry.printmodel)
    against PrusaSlicer's on the same plates, support included (the plates turn it on for the
    parts that need it; the model extrudes the estimated support at the support speed): measured
    0.84 (rigid) and 0.74 (flexible) of it, the flexible plate's support being about 40 % more in
    PrusaSlicer than estimated; the model that ignored acceleration gave about half on the rigid
    plate."""
    report = json.loads((sliced_bundle / "print" / "print-report.json").read_text())
    for p in report["plates"]:
        ratio = p["print_model"]["time_s"] / p["prusaslicer"]["time_s"]
        assert 0.7 < ratio < 1.35, (p["name"], ratio)


@needs_slicer
def test_sliced_bill_of_materials_takes_prusaslicers_filament(sliced_bundle):
    """With --slice the BOM's filament per material is the sum of PrusaSlicer's plates (support
    included), read from the G-code figures in print-report.json, not the print model's."""
    import csv

    report = json.loads((sliced_bundle / "print" / "print-report.json").read_text())
    per_material: dict[str, float] = {}
    for p in report["plates"]:
        per_material[p["material"]] = per_material.get(p["material"], 0.0) + p["prusaslicer"]["filament_g"]
    rows = list(csv.DictReader((sliced_bundle / "bom.csv").read_text("utf-8").splitlines()))
    for material, grams in per_material.items():
        row = next(r for r in rows if r["item"].startswith(material) and r["item"].endswith("filament"))
        assert float(row["quantity"]) == pytest.approx(grams, abs=0.051)
        assert "PrusaSlicer" in row["notes"]
