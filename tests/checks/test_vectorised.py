"""The batch model (numpy over arrays of designs) against the scalar one, finding for finding.

Two references: the scalar `check_design` loop on each design (every registered rule, so a new rule
is covered without touching this file), and the table the scalar model wrote before the formulas
were vectorised (tests/fixtures/scalar_reference.npz, made by make_scalar_reference.py).
"""

from __future__ import annotations

import numpy as np
import pytest

from fabkit.checks.batch import evaluate
from fabkit.checks.registry import rules_of
from fabkit.checks.report import check_design
from fabkit.derived import derive
from fabkit.derived.arrays import DesignArrays
from fabkit.params import design_from_dict, load_preset
from tests.checks.random_designs import random_designs
from tests.conftest import FIXTURES

N = 10_000


def _same(a, b) -> bool:
    """Equal to 1e-12 relative, NaN (undefined) equal to NaN or None."""
    a = np.nan if a is None else float(a)
    b = np.nan if b is None else float(b)
    if np.isnan(a) or np.isnan(b):
        return bool(np.isnan(a) and np.isnan(b))
    return bool(abs(a - b) <= 1e-12 * max(1.0, abs(a), abs(b)))


@pytest.fixture(scope="module")
def designs():
    return random_designs(N, seed=7, mild=0.2)


@pytest.fixture(scope="module")
def batch(designs):
    return evaluate(DesignArrays.from_designs(designs))


def test_random_designs_exercise_the_rules(batch):
    # the sample is useful only if most rules both pass and fail somewhere in it
    passed = batch.passed()
    mixed = [c for c, ok in passed.items() if 0 < ok.sum() < N]
    assert len(mixed) >= 0.8 * len(rules_of("link"))
    assert 0 < batch.ok.sum() < N


def test_vectorised_equals_scalar_finding_for_finding(designs, batch):
    by_design = {}
    for c in batch.checks:
        by_design.setdefault(c.code, []).append(c)
    mismatches = []
    for i, design in enumerate(designs):
        report = check_design(design)
        flat = [(c.code, c) for code in sorted(rules_of("link")) for c in by_design[code]]
        assert len(flat) == len(report.findings)
        for (code, c), f in zip(flat, report.findings, strict=True):
            if not (
                code == f.code
                and c.what == f.what
                and bool(c.passed[i]) == f.passed
                and _same(c.value[i], f.value)
                and _same(c.limit[i], f.limit)
            ):
                mismatches.append((i, f.code, f.what, f.value, float(c.value[i]), f.passed))
        if i == 0 or not report.ok == bool(batch.ok[i]):
            assert report.ok == bool(batch.ok[i])
    assert not mismatches, mismatches[:5]


def test_derived_batch_equals_scalar(designs, batch):
    cols = batch.derived.columns()
    for i in range(0, N, 97):
        d = derive(designs[i]).as_dict()
        for key, value in d.items():
            if key in ("envelope", "anchored_loops"):  # tables per design (envelope.py, ends.py)
                continue
            assert _same(cols[key][i], value), (i, key)


def test_reproduces_the_pre_vectorisation_table():
    with np.load(FIXTURES / "scalar_reference.npz") as z:
        ref = {k: z[k] for k in z.files}
    keys = [str(k) for k in ref["param_keys"]]
    base = load_preset("tutorial")
    designs = []
    for row in ref["params"]:
        data = base.model_dump(exclude_none=True)
        data["flaps"].pop("strip_curvature", None)
        for key, value in zip(keys, row, strict=True):
            section, name = key.split(".")
            if not np.isnan(value):
                info = type(getattr(base, section)).model_fields[name]
                data[section][name] = int(value) if info.annotation is int else float(value)
        designs.append(design_from_dict(data))
    # one design at a time: the very same digits as before (byte-identical outputs follow)
    # issue 10 redefined these on purpose: the pitch from the helix's arc length (an inextensible
    # wrap), the friction on the tapered flap's real area, the membranes' length from the stack-up
    # and issue 23 counts only the junctions that slide in the bend and the length range: the
    # trimmed tube (the spine's span) cuts the junctions of loops beyond it (fabkit.derived.ends)
    moved = {
        "bend_angle_max_deg",
        "length_max_mm",
        "length_min_mm",
        "min_bend_radius_mm",
        "flap_pitch_deg",
        "flap_root_gap_mm",
        "flap_taper_min_deg",
        "flap_tip_gap_mm",
        "friction_force_n",
        "hole_pitch_mm",
        "inner_membrane_height_mm",
        "outer_membrane_height_mm",
        "piece_height_mm",
        "piece_width_mm",
    }
    kept = [j for j, k in enumerate(ref["derived_keys"]) if str(k) not in moved]
    for i, design in enumerate(designs):
        d = derive(design).as_dict()
        got = np.array([np.nan if d[str(k)] is None else d[str(k)] for k in ref["derived_keys"]])
        assert np.array_equal(got[kept], ref["derived"][i][kept], equal_nan=True), i
    batch = evaluate(DesignArrays.from_designs(designs))
    cols = batch.derived.columns()
    for j, key in enumerate(ref["derived_keys"]):
        if str(key) in moved:
            continue
        for i in range(len(designs)):
            assert _same(cols[str(key)][i], ref["derived"][i, j]), (i, key)
    # issue 11 redefined two comparisons that raised false errors: LC404 turns the membrane
    # blanks as the flap pieces are turned, PR304 checks the ligament as it is printed
    # and issue 10 the terminations (mounting outside the collar) and the friction area
    # and issue 23 the bend and the length range: they count the junctions that slide
    redefined = ("LC404/", "PR304/", "LJ112/", "LJ121/", "LJ122/", "LC401/", "PR303/", "TM5")
    redefined += ("LJ101/", "LJ103/")
    old = [str(c) for c in ref["checks"] if not str(c).startswith(redefined)]
    now = {f"{c.code}/{c.what}": c for c in batch.checks}
    assert set(old) <= set(now)  # rules may be added, never lost
    # the table's designs rest on the tutorial preset of its day: a limit taken from the preset
    # (a requirement) may have moved since; the values may not, nor a verdict at the same limit
    columns = {str(c): j for j, c in enumerate(ref["checks"])}
    for cid in old:
        c, j = now[cid], columns[cid]
        for i in range(len(designs)):
            assert _same(c.value[i], ref["values"][i, j]), (cid, i)
            if _same(c.limit[i], ref["limits"][i, j]):
                assert c.passed[i] == ref["passed"][i, j], (cid, i)


def test_one_design_is_the_batch_of_shape_empty():
    design = load_preset("chapter")
    batch = evaluate(design)
    assert batch.shape == () and bool(batch.ok) == check_design(design).ok
    assert isinstance(derive(design).overlap_layers, int)
    assert isinstance(derive(design).bend_angle_max_deg, float)


def test_broadcast_grid_of_two_parameters():
    base = load_preset("tutorial")
    turns = np.arange(10, 31)
    slots = np.linspace(3.0, 8.0, 6)
    batch = evaluate(DesignArrays({"flaps.turns": turns[:, None], "flaps.slot_length": slots}, base=base))
    assert batch.shape == (21, 6)
    # theta = n asin(D / phi), by hand, n the junctions that slide: N - 1 while the tutorial spine's
    # span holds the sewn junctions, then the 19 that fit it, or 18 with the tube's middle on a
    # half pitch (the trim cuts the rest; fabkit.derived.ends)
    free = batch.derived.free_junctions
    assert np.all(free == np.where(turns[:, None] <= 20, turns[:, None] - 1, free))
    assert np.all((turns[:, None] <= 20) | ((free >= 18) & (free <= 19)))
    expected = np.degrees(free * np.arcsin(slots / base.flaps.diameter))
    np.testing.assert_allclose(batch.derived.bend_angle_max_deg, expected, rtol=1e-12)
    d = DesignArrays({"flaps.turns": turns[:, None], "flaps.slot_length": slots}, base=base)
    one = d.design((4, 2))
    assert one.flaps.turns == 14 and one.flaps.slot_length == slots[2]
    assert check_design(one).ok == bool(batch.ok[4, 2])
