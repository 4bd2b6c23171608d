"""Two holding forces under one name (issue 28): `fabkit check`'s header, the guide's cover and
its vacuum-test step, and `fabkit size` each print the holding force with the length it holds at,
and never a bare "holding force N" that a reader cannot tell apart from the other."""

from __future__ import annotations

import math
import re

import pytest

from fabkit.derived import HOLDING_FORCES, derive
from fabkit.params import load_design, load_preset

NEUTRAL = "holding force at neutral length"
EXTENDED = "holding force at full extension"
#: "holding force" followed by a number, with no state between: the figure the issue found twice
BARE = re.compile(r"holding force:?\s+[0-9]")


def test_the_two_holding_forces_have_one_name_each():
    assert HOLDING_FORCES == {"friction_force_n": NEUTRAL, "friction_force_extended_n": EXTENDED}


def test_check_header_names_the_length_of_each_holding_force(run_cli):
    d = derive(load_preset("tutorial"))
    code, out, _ = run_cli("check")
    assert code == 0
    header = out.split("\n\n")[1]
    assert re.search(rf"{NEUTRAL}\s+{d.friction_force_n:.1f} N", header)
    assert re.search(rf"{EXTENDED}\s+{d.friction_force_extended_n:.1f} N", header)
    # fewer layers overlap at full extension: the two figures differ, so the names matter
    assert d.overlap_layers_extended < d.overlap_layers
    assert not BARE.search(out)


def test_sized_file_names_the_holding_force_it_reached(run_cli, tmp_path):
    out = tmp_path / "my-link.toml"
    code, _, _ = run_cli(
        "size",
        "--diameter",
        "40",
        "--bend-angle",
        "120",
        "--length-min",
        "200",
        "--length-max",
        "300",
        "-o",
        out,
    )
    assert code == 0
    design = load_design(out)
    d = derive(design)
    margins = out.read_text().split("# Margins")[1].split("\n#\n")[0]
    # the requirement is the external load the locked link holds at every length and bent: what
    # the layers' friction leaves besides the spine's spring-back and the membranes' pull (SP222)
    bent = (d.holding_moment_nm - d.load_bend_nm) * 1e3 * math.pi / design.flaps.diameter
    spare = min(d.friction_force_n - d.load_at_min_n, d.friction_force_extended_n - d.load_at_max_n, bent)
    held = design.requirements.holding_force + spare  # the loads above include the required one
    assert re.search(rf"external load held\s+{held:.4g} N\s+>=\s+100 N", margins), margins
    assert not BARE.search(margins)


@pytest.mark.cad
def test_guide_cover_and_vacuum_test_name_the_length_of_each_holding_force(full_bundles):
    from pypdf import PdfReader

    design = load_preset("tutorial")
    d = derive(design)
    pages = [
        " ".join(p.extract_text().split())
        for p in PdfReader(full_bundles["tutorial"] / "assembly-guide.pdf").pages
    ]
    cover = pages[0]
    for name, force, layers in (
        (NEUTRAL, d.friction_force_n, d.overlap_layers),
        (EXTENDED, d.friction_force_extended_n, d.overlap_layers_extended),
    ):
        assert (
            f"{name} {force:.0f} N at {design.jamming.pressure:g} kPa ({layers} layers in contact)" in cover
        )
    step9 = next(p for p in pages if re.search(r"Step \d+: Vacuum test", p))
    expected = (
        f"Expected at {design.jamming.pressure:g} kPa: {NEUTRAL} {d.friction_force_n:.0f} N; "
        f"{EXTENDED} {d.friction_force_extended_n:.0f} N."
    )
    assert expected in step9
    assert not BARE.search(cover) and not BARE.search(step9)
