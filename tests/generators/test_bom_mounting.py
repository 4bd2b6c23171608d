"""Bolts with their length, and nuts or inserts, in the bill of materials (issue 10, item 3)."""

from __future__ import annotations

import pytest

from fabkit.generators.bom import mounting_rows
from fabkit.params import design_from_dict, load_preset


@pytest.mark.parametrize(
    ("mounting", "extra"),
    [("through", None), ("nut-trap", "Hex nut M3"), ("insert", "Heat-set insert M3 x 5.7 mm")],
)
def test_mounting_hardware(mounting, extra):
    data = load_preset("tutorial").model_dump()
    data["terminations"].update(mounting=mounting, bolt_length=16.0)
    rows = mounting_rows(design_from_dict(data))
    bolts = rows[0]
    assert bolts.item == "Socket head bolt M3 x 16 mm (ISO 4762)"
    assert bolts.quantity == 8  # 4 per termination, two terminations
    if extra is None:
        assert len(rows) == 1
    else:
        assert len(rows) == 2 and rows[1].item.startswith(extra) and rows[1].quantity == 8
