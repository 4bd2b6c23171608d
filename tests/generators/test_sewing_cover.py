"""The sewing route's notes count the stitches of each piece on the route (issue 28: "24
stitches a piece" where a last piece of one loop has 12)."""

from __future__ import annotations

from fabkit.derived import derive
from fabkit.generators.sewing import sewing_guide
from fabkit.params import load_preset


def _first_note(turns: int) -> str:
    design = load_preset("tutorial")
    design = design.model_copy(update={"flaps": design.flaps.model_copy(update={"turns": turns})})
    return sewing_guide(design, derive(design), {}).notes[0]


def test_sewing_cover_counts_the_stitches_of_a_short_last_piece():
    # 21 loops, 2 a piece, 12 holes a loop: P1-P10 take 24 stitches, P11 (one loop) 12
    note = _first_note(21)
    assert "252 stitches for 21 loops on 11 pieces (P1-P11, 24 stitches a piece, P11 12)." in note


def test_sewing_cover_with_equal_pieces_names_no_exception():
    note = _first_note(20)
    assert note.endswith("(P1-P10, 24 stitches a piece).")
