"""The public API: every subpackage's `__all__`, the script surface (load, check, build, errors under
one base), and docs/api.md generated from the docstrings (tests/test_docs.py runs the examples of
README and docs/, the imports among them)."""

from __future__ import annotations

import importlib
import importlib.util
import pkgutil
from pathlib import Path

import pytest

import fabkit
from fabkit.errors import BuildError, FabkitError, ParameterError
from tests.conftest import FIXTURES

ROOT = Path(__file__).resolve().parents[1]


def _subpackages() -> list[str]:
    return sorted(m.name for m in pkgutil.iter_modules(fabkit.__path__, "fabkit.") if m.ispkg)


@pytest.mark.parametrize("name", _subpackages())
def test_every_subpackage_has_a_public_surface(name):
    module = importlib.import_module(name)
    assert isinstance(getattr(module, "__all__", None), list | tuple), f"{name} has no __all__"
    assert (module.__doc__ or "").strip(), f"{name} has no docstring"
    for public in module.__all__:
        if public in ("__version__",):
            continue
        try:
            getattr(module, public)
        except ImportError as exc:  # a CAD exporter on the light install
            pytest.skip(f"{name}.{public} needs {exc.name} (fabkit-malleable[print])")


def test_malleable_robot_is_public_in_kinematics():
    from fabkit.kinematics import MalleableRobot
    from fabkit.kinematics.robot import MalleableRobot as Defined

    assert MalleableRobot is Defined
    robot, _, _ = fabkit.load_robot(None)
    assert isinstance(robot, MalleableRobot)


def test_errors_have_one_root():
    for cls in (fabkit.InputError, fabkit.ParameterError, fabkit.BundleError, fabkit.BuildError):
        assert issubclass(cls, FabkitError)


def test_a_script_loads_checks_and_meets_the_command_lines_errors(tmp_path):
    design = fabkit.load_design(FIXTURES / "rules" / "LJ102.toml")
    report = fabkit.check_design(design)
    assert not report.ok and "LJ102" in {f.code for f in report.errors}
    with pytest.raises(BuildError, match="LJ102"):
        fabkit.build_bundle(design, tmp_path / "bundle")
    assert not (tmp_path / "bundle").exists()
    with pytest.raises(ParameterError, match="flaps.diameter"):
        fabkit.load_design(FIXTURES / "malformed" / "zero.toml")


def _api_docs_script():
    spec = importlib.util.spec_from_file_location("make_api_docs", ROOT / "scripts" / "make_api_docs.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_api_page_is_generated_from_the_docstrings():
    pytest.importorskip("cadquery", reason="the page documents the CAD exporters (fabkit-malleable[print])")
    script = _api_docs_script()
    assert (ROOT / "docs" / "api.md").read_text("utf-8") == script.api_markdown(), (
        "run python scripts/make_api_docs.py"
    )
    text = script.api_markdown()
    for name in ("load_design", "check_design", "build_bundle", "MalleableRobot", "FabkitError"):
        assert f"`{name}" in text or f"class {name}" in text


def test_build_bundle_in_memory_and_to_a_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    design = fabkit.load_preset("tutorial")
    files = fabkit.build_bundle(design, groups=("laser",))
    paths = {f.path for f in files}
    assert "drc.json" in paths and any(p.startswith("laser/") and p.endswith(".dxf") for p in paths)
    assert list(tmp_path.iterdir()) == []  # in memory: nothing written
    written = fabkit.build_bundle(design, tmp_path / "bundle", groups=("laser",))
    on_disk = {
        p.relative_to(tmp_path / "bundle").as_posix() for p in (tmp_path / "bundle").rglob("*") if p.is_file()
    }
    assert on_disk == {f.path for f in written} and paths <= on_disk
    for f in written:
        if f.path != "manifest.json":
            assert (tmp_path / "bundle" / f.path).read_bytes() == f.data
