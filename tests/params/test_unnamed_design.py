"""A design without ``[meta] name`` (issue 28): it is named after its file, so that two such files
build into two folders, by `fabkit build` and by `fabkit build-many`, instead of both into
``output/custom`` (where build-many refused the second)."""

from __future__ import annotations

from fabkit.batch.many import targets
from fabkit.params import load_any_design, load_design


def _unnamed(tmp_path, stem: str, turns: int):
    path = tmp_path / f"{stem}.toml"
    path.write_text(f"[flaps]\nturns = {turns}\n")
    return path


def test_a_design_without_a_name_is_named_after_its_file(tmp_path):
    path = _unnamed(tmp_path, "my link (v2)", 20)
    assert load_design(path).meta.name == "my-link-v2"
    assert load_any_design(path).meta.name == "my-link-v2"
    named = tmp_path / "other.toml"
    named.write_text('[meta]\nname = "kept"\n')
    assert load_design(named).meta.name == "kept"  # a name the file gives is its own


def test_build_many_builds_two_unnamed_designs_into_two_folders(tmp_path):
    a, b = _unnamed(tmp_path, "a", 20), _unnamed(tmp_path, "b", 21)
    where, failed = targets([str(a), str(b)], tmp_path / "out")
    assert failed == []
    assert where == {str(a): tmp_path / "out" / "a", str(b): tmp_path / "out" / "b"}


def test_build_of_an_unnamed_design_goes_to_output_of_its_stem(run_cli, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _unnamed(tmp_path, "a", 20)
    code, _, err = run_cli("build", "a.toml", "--only", "laser", "-q")
    assert code == 0, err
    assert (tmp_path / "output" / "a" / "manifest.json").is_file()
    assert not (tmp_path / "output" / "custom").exists()
