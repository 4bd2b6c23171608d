"""The bill of materials as something to order: hardware listed once, sheet stock in sizes a
supplier sells (by hand: shelf-packing the layouts onto each stock size), no label repeating a
word. Read back from the written bom.csv where a bundle is at hand."""

from __future__ import annotations

import csv
import io
import re
from collections import Counter

import pytest

from fabkit.derived import derive
from fabkit.generators.bom import SHEET_STOCK_MM, bill_of_materials, hardware_rows, stock_sheets
from fabkit.params import design_from_dict, load_preset


def _repeated(label: str) -> list[str]:
    words = Counter(re.findall(r"[a-z]{3,}", label.lower()))
    return [w for w, n in words.items() if n > 1]


def _rows(design):
    return bill_of_materials(
        design,
        derive(design),
        sheet_layouts=[(335.0, 258.0)] * 5,
        latex_area_mm2=72800.0,
        latex_layouts=[(348.0, 248.0)],
        filament_g={design.materials.rigid.name: 100.0, design.materials.flexible.name: 6.0},
        line_mm=3750.0,
        part_counts={"spine-disc": 14, "spine-ligament": 45, "spine-end-support": 2},
    )


@pytest.mark.parametrize("preset", ["tutorial", "chapter"])
def test_no_label_in_the_written_bom_repeats_a_word(preset, full_bundles):
    text = (full_bundles[preset] / "bom.csv").read_text()
    items = [row["item"] for row in csv.DictReader(io.StringIO(text))]
    assert items and not {i: _repeated(i) for i in items if _repeated(i)}
    assert len(items) == len(set(items))  # nothing listed twice


def test_material_names_that_already_say_what_they_are_are_not_doubled():
    data = load_preset("tutorial").model_dump()
    data["materials"]["sheet"]["name"] = "Mylar sheet"
    data["materials"]["membrane"]["name"] = "Latex sheet"
    data["materials"]["rigid"]["name"] = "PETG filament"
    data["materials"]["flexible"]["name"] = "TPU filament"
    rows = _rows(design_from_dict(data))
    for row in rows:
        assert not _repeated(row.item), row.item
    # a sheet is listed with its thickness, a parameter (issue 28)
    assert {"PETG filament", "TPU filament", "Mylar sheet 0.2 mm"} <= {r.item for r in rows}


@pytest.mark.parametrize("mounting", ["through", "nut-trap", "insert"])
def test_hardware_is_listed_once_each(mounting):
    data = load_preset("tutorial").model_dump()
    data["terminations"]["mounting"] = mounting
    design = design_from_dict(data)
    rows = [r for r in _rows(design) if r.category == "hardware"]
    assert rows == hardware_rows(design)  # the guide's and the BOM's hardware are one list
    kinds = Counter(r.item.split()[0] for r in rows)
    n = 2 * design.terminations.bolt_count  # both terminations
    expected = {"Socket": 1, "Vacuum": 1, "Barbed": 1}
    expected |= {"through": {"Washer": 1}, "nut-trap": {"Hex": 1}, "insert": {"Heat-set": 1}}[mounting]
    assert dict(kinds) == expected
    for r in rows:
        assert r.quantity == (1 if r.item.split()[0] in ("Vacuum", "Barbed") else n), r.item
    bolt = next(r for r in rows if r.item.startswith("Socket"))
    assert f"x {design.terminations.bolt_length:g} mm" in bolt.item  # the length to order


def test_stock_sheets_by_hand():
    # five 290 x 283 mm layouts: one per A4 (no: 290 > 210), one per 12 x 12 in (304.8) or A3:
    # 5 sheets; A2 (420 x 594): one across (two need 566 > 420), two down (580 <= 594): 3 sheets;
    # 600 x 600: two across (580), two down (566): 4 a sheet, 2 sheets; A1 (594 x 841): two across
    # (580 <= 594), two down (566; three need 849 > 841): 2 sheets. Fewest: 2; smaller: 600 x 600.
    assert stock_sheets([(290.0, 283.0)] * 5) == stock_sheets([(283.0, 290.0)] * 5)
    best = stock_sheets([(290.0, 283.0)] * 5)
    assert (best.name, best.count) == ("600 x 600 mm", 2)
    # one small layout: the smallest sheet that holds it
    assert stock_sheets([(200.0, 150.0)]).name == "A4"
    # a layout larger than every stock size: its own size, one per layout
    big = stock_sheets([(900.0, 700.0)] * 2)
    assert big.name == "custom" and big.count == 2 and big.size == (900.0, 700.0)
    assert all(w <= h for w, h in SHEET_STOCK_MM.values())  # portrait, as suppliers list them
