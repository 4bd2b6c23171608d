"""Input a person writes: Windows-saved files, decimal commas, a value where a table belongs,
counts with their unit, a link design given as a robot file, and what `fabkit new` writes."""

from __future__ import annotations

import json
import tomllib

import pytest

from fabkit.params import design_from_dict, load_preset
from fabkit.params.document import design_name


def test_a_file_saved_by_windows_notepad_is_read(run_cli, tmp_path):
    path = tmp_path / "notepad.toml"
    text = '[meta]\nname = "notepad"\n\n[flaps]\ndiameter = "4.8 cm"\nturns = 21\n'
    path.write_bytes(b"\xef\xbb\xbf" + text.replace("\n", "\r\n").encode("utf-8"))
    code, out, err = run_cli("check", path, "--format", "json")
    assert code in (0, 1), err
    report = json.loads(out)
    assert report["design"] == "notepad"
    # read back through the report's parameters: 4.8 cm is 48 mm, 21 loops
    design = design_from_dict(tomllib.loads(text))
    assert design.flaps.diameter == 48.0 and design.flaps.turns == 21
    assert report["params_sha256"] == run_cli_hash(run_cli, tmp_path, text)


def run_cli_hash(run_cli, tmp_path, text: str) -> str:
    plain = tmp_path / "plain.toml"
    plain.write_text(text, "utf-8")
    return json.loads(run_cli("check", plain, "--format", "json")[1])["params_sha256"]


def _error(run_cli, tmp_path, text: str) -> str:
    path = tmp_path / "bad.toml"
    path.write_text(text, "utf-8")
    code, out, err = run_cli("check", path)
    assert code == 2 and out == "", err
    return err


def test_decimal_comma_says_use_a_point(run_cli, tmp_path):
    err = _error(run_cli, tmp_path, '[flaps]\ndiameter = "40,5 mm"\n')
    assert "flaps.diameter" in err and "point, not a comma" in err and "'40.5 mm'" in err


def test_a_value_where_a_table_belongs(run_cli, tmp_path):
    err = _error(run_cli, tmp_path, "flaps = 3\n")
    assert "[flaps] is a table" in err
    assert "dictionary" not in err and "instance of" not in err  # not pydantic's words


@pytest.mark.parametrize(("written", "count"), [('"29 loops"', 29), ('"29"', 29), ("29", 29)])
def test_counts_may_carry_their_unit(written, count):
    design = design_from_dict(tomllib.loads(f"[flaps]\nturns = {written}\n"))
    assert design.flaps.turns == count and isinstance(design.flaps.turns, int)


def test_a_count_that_is_not_whole_is_refused(run_cli, tmp_path):
    err = _error(run_cli, tmp_path, '[flaps]\nturns = "29.5 loops"\n')
    assert "flaps.turns" in err and "integer" in err


def test_enum_errors_list_the_choices(run_cli, tmp_path):
    err = _error(run_cli, tmp_path, '[terminations]\nvacuum_end = "middle"\n')
    assert "'proximal' or 'distal'" in err


def test_robot_classify_on_a_link_design_says_what_a_robot_file_needs(run_cli, tmp_path):
    path = tmp_path / "link.toml"
    assert run_cli("new", path)[0] == 0
    code, out, err = run_cli("robot", "classify", path)
    assert code == 2 and out == ""
    assert "is a link design" in err and "not a robot file" in err
    for section in ("[link]", "[base]", "[distal]", "link-geometry.json"):
        assert section in err


def test_new_names_the_design_after_the_file(run_cli, tmp_path):
    for stem in ("a", "b"):
        assert run_cli("new", tmp_path / f"{stem}.toml")[0] == 0
    names = {tomllib.loads((tmp_path / f"{s}.toml").read_text())["meta"]["name"] for s in "ab"}
    assert names == {"a", "b"}
    assert design_name("my link (v2)") == "my-link-v2"
    assert design_name("---") == "custom" and len(design_name("x" * 200)) == 80


def test_new_comments_an_optional_field_whose_sibling_is_set(run_cli, tmp_path):
    path = tmp_path / "link.toml"
    assert run_cli("new", path)[0] == 0
    text = path.read_text()
    line = next(x for x in text.splitlines() if x.startswith("# inclination ="))
    assert "strip_curvature" in line and "delete" in line
    # doing what the comment says gives a valid design with that inclination
    data = tomllib.loads(text)
    del data["flaps"]["strip_curvature"]
    data["flaps"]["inclination"] = 2.0
    assert design_from_dict(data).flaps.inclination == 2.0


def test_new_lists_the_values_of_enum_fields(run_cli, tmp_path):
    path = tmp_path / "link.toml"
    assert run_cli("new", path)[0] == 0
    lines = path.read_text().splitlines()
    for key, values in (("vacuum_end", ('"proximal"', '"distal"')), ("paper", ('"A4"', '"Letter"'))):
        i = next(i for i, x in enumerate(lines) if x.startswith(f"{key} ="))
        assert all(v in lines[i - 1] for v in values), lines[i - 1]
    assert load_preset("tutorial").terminations.vacuum_end == "proximal"
