"""`fabkit sweep`: grid, random and Latin-hypercube spaces; the table read back with pyarrow and
the csv module, its numbers against the chapter's formulas and `fabkit check`, the PNGs with PIL."""

from __future__ import annotations

import csv
import math

import numpy as np
import pyarrow.parquet as pq
import pytest
from PIL import Image

from fabkit.checks.registry import rules_of
from fabkit.checks.report import check_design
from fabkit.params import load_any_design, load_preset

GRID = """
[sweep]
sample = "grid"

[flaps]
turns = {min = 14, max = 26, steps = 7}
slot_length = {min = 3.0, max = 7.0, steps = 5}
slot_hole_distance = [9.0, 9.5]

[requirements]
bend_angle = 60.0
"""


def _sweep(run_cli, tmp_path, text: str):
    space = tmp_path / "space.toml"
    space.write_text(text)
    out = tmp_path / "out"
    rc, stdout, err = run_cli("sweep", space, "-o", out, "-q")
    return rc, out, stdout, err


def test_grid_table_columns_and_numbers(run_cli, tmp_path):
    rc, out, stdout, err = _sweep(run_cli, tmp_path, GRID)
    assert rc == 0, err
    table = pq.read_table(out / "sweep.parquet").to_pydict()
    n = 7 * 5 * 2
    assert len(table["ok"]) == n
    with open(out / "sweep.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == n and list(rows[0]) == list(table)
    for col in (
        "flaps.turns",
        "flaps.slot_length",
        "flaps.slot_hole_distance",
        "bend_angle_max_deg",
        "length_min_mm",
        "friction_force_n",
        "ok",
        "failing",
        *rules_of("link"),
    ):
        assert col in table
    # every combination once
    combos = {
        (t, s, d)
        for t, s, d in zip(
            table["flaps.turns"], table["flaps.slot_length"], table["flaps.slot_hole_distance"], strict=True
        )
    }
    assert len(combos) == n
    base = load_preset("tutorial")
    for i in range(0, n, 9):
        t, s, d = table["flaps.turns"][i], table["flaps.slot_length"][i], table["flaps.slot_hole_distance"][i]
        # theta = n asin(D/phi), l_min = n (d - D/2) + h, by hand, n the junctions that slide:
        # all N - 1 unless the trimmed tube (the tutorial spine's span) cuts some (issue 23)
        free = table["free_junctions"][i]
        assert free <= t - 1 and table["anchored_loops_low"][i] == table["anchored_loops_high"][i] == 0
        assert free == t - 1 or table["cut_junctions"][i] == t - 1 - free
        assert table["bend_angle_max_deg"][i] == pytest.approx(math.degrees(free * math.asin(s / 50)))
        assert table["length_min_mm"][i] == pytest.approx(free * (d - s / 2) + 16)
        design = base.model_copy(
            update={
                "flaps": base.flaps.model_copy(
                    update={"turns": int(t), "slot_length": s, "slot_hole_distance": d}
                ),
                "requirements": base.requirements.model_copy(update={"bend_angle": 60.0}),
            }
        )
        report = check_design(design)
        assert table["ok"][i] == report.ok
        assert set(table["failing"][i].split()) == {f.code for f in report.errors}
        assert float(rows[i]["bend_angle_max_deg"]) == pytest.approx(table["bend_angle_max_deg"][i])
    assert 0 < sum(table["ok"]) < n
    for name in ("feasible.png", "tradeoff-bend-length.png", "tradeoff-force-bend.png"):
        with Image.open(out / name) as im:
            im.verify()
        with Image.open(out / name) as im:
            assert im.format == "PNG" and im.size[0] > 400
            pixels = np.asarray(im.convert("RGB")).reshape(-1, 3)
            assert len(np.unique(pixels, axis=0)) > 10  # not a blank picture
    # the Pareto points are parameter files that pass `fabkit check`
    front = sorted((out / "pareto").glob("*.toml"))
    assert front and all(run_cli("check", f)[0] == 0 for f in front)
    # their provenance notes (data in the file) name the sweep for the swept values and the space
    # file for the value it gives; the rest are the preset's
    notes = load_any_design(front[0]).meta.provenance
    for axis in ("flaps.turns", "flaps.slot_length", "flaps.slot_hole_distance"):
        assert notes[axis].startswith(f"swept by fabkit sweep {tmp_path / 'space.toml'} (row ")
    assert notes["requirements.bend_angle"] == f"given in {tmp_path / 'space.toml'}"
    assert notes["flaps.flap_length"] == base.meta.provenance["flaps.flap_length"]


@pytest.mark.parametrize("sample", ["random", "lhs"])
def test_sampled_spaces_stay_in_their_ranges(run_cli, tmp_path, sample):
    text = f"""
[sweep]
sample = "{sample}"
n = 400
seed = 3

[flaps]
turns = {{min = 10, max = 30}}
slot_length = {{min = 2.5, max = 8.0}}
flap_length = [40.0, 45.0, 50.0]
"""
    rc, out, _, err = _sweep(run_cli, tmp_path, text)
    assert rc == 0, err
    t = pq.read_table(out / "sweep.parquet").to_pydict()
    turns, slot = np.array(t["flaps.turns"]), np.array(t["flaps.slot_length"])
    assert len(turns) == 400
    assert turns.min() >= 10 and turns.max() <= 30 and np.all(turns == np.round(turns))
    assert slot.min() >= 2.5 and slot.max() <= 8.0
    assert set(t["flaps.flap_length"]) <= {40.0, 45.0, 50.0}
    if sample == "lhs":  # one sample in each of the n strata
        strata = np.floor((slot - 2.5) / 5.5 * 400).astype(int)
        assert len(set(strata.tolist())) == 400


@pytest.mark.parametrize(
    "text",
    [
        '[sweep]\nsample = "sobol"\n',
        "[flaps]\nturns = {min = 10, max = 5, steps = 3}\n",
        "[flaps]\nturns = {min = 10, max = 20}\n",  # a grid range needs steps
        "[flaps]\nnonsense = [1, 2]\n",
        '[sweep]\nsample = "random"\nn = 0\n',
    ],
)
def test_bad_space_exits_2(run_cli, tmp_path, text):
    rc, out, _, err = _sweep(run_cli, tmp_path, text)
    assert rc == 2 and "Traceback" not in err and not (out / "sweep.csv").exists()
