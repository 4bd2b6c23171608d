"""Tables to bytes: the bill of materials as CSV."""

from __future__ import annotations

import csv
import io

from fabkit.generators.bom import BomRow


def bom_csv(rows: list[BomRow]) -> bytes:
    """The bill of materials as CSV (UTF-8): category, item, quantity, unit, notes."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(["category", "item", "quantity", "unit", "notes"])
    for r in rows:
        writer.writerow([r.category, r.item, r.quantity_text(), r.unit, r.notes])
    return buf.getvalue().encode("utf-8")
