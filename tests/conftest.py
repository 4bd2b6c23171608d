from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

from fabkit.cli import main

FIXTURES = Path(__file__).parent / "fixtures"


@pytest.fixture
def run_cli(capsys):
    """Run `fabkit ARGS` in-process; return (exit code, stdout, stderr)."""

    def run(*args: str) -> tuple[int, str, str]:
        try:
            code = main([str(a) for a in args])
        except SystemExit as exc:
            code = exc.code
        out, err = capsys.readouterr()
        return code, out, err

    return run


def pytest_addoption(parser):
    parser.addoption(
        "--regen-golden",
        action="store_true",
        help="rewrite tests/golden/ from the current code (and PNG previews)",
    )


@pytest.fixture
def regen_golden(request) -> bool:
    return request.config.getoption("--regen-golden")


def _build_once(tmp_path_factory, preset: str, *only: str):
    target = tmp_path_factory.mktemp("bundle") / preset
    args = ["build", "--preset", preset, "-o", str(target), "-q"]
    for group in only:
        args += ["--only", group]
    assert main(args) == 0
    return target


@pytest.fixture(scope="session")
def tutorial_laser_bundle(tmp_path_factory):
    """The tutorial preset's laser files, built once by the real command."""
    return _build_once(tmp_path_factory, "tutorial", "laser")


@pytest.fixture(scope="session")
def chapter_laser_bundle(tmp_path_factory):
    return _build_once(tmp_path_factory, "chapter", "laser")


@pytest.fixture(scope="session")
def print_bundles(tmp_path_factory):
    """The printable parts of both presets, built once by the real command."""
    if not has_cad_stack():
        pytest.skip("the printed parts need the CAD stack: pip install 'fabkit-malleable[print]'")
    return {preset: _build_once(tmp_path_factory, preset, "print") for preset in ("tutorial", "chapter")}


@pytest.fixture(scope="session")
def full_bundles(tmp_path_factory):
    """The complete bundle of both presets, built once by the real command."""
    if not has_cad_stack():
        pytest.skip("the complete bundle needs the CAD stack: pip install 'fabkit-malleable[print]'")
    return {preset: _build_once(tmp_path_factory, preset) for preset in ("tutorial", "chapter")}


# --- the light install (issue 12): FABKIT_LIGHT=1 runs the suite as on `pip install fabkit-malleable` ------
LIGHT_INSTALL_DIR = Path(__file__).parent / "light_install"
LIGHT = os.environ.get("FABKIT_LIGHT") == "1"
if LIGHT:
    sys.path.insert(0, str(LIGHT_INSTALL_DIR))
    import sitecustomize as _light  # noqa: E402  (the finder that refuses the extras' packages)

    _light.install()
    os.environ["PYTHONPATH"] = os.pathsep.join(
        [str(LIGHT_INSTALL_DIR), *filter(None, [os.environ.get("PYTHONPATH")])]
    )


def missing_extra(exc: BaseException | str) -> str | None:
    """The skip reason for a test that needs a package of an extra that is not installed."""
    from tests.light_install.sitecustomize import EXTRA_OF

    text = str(exc)
    for top, extra in EXTRA_OF.items():
        if f"No module named '{top}" in text:
            return f"needs {top}: pip install 'fabkit-malleable[{extra}]'"
    return None


def has_cad_stack() -> bool:
    """True when cadquery, lib3mf and trimesh import (fabkit-malleable[print])."""
    import importlib.util

    try:
        return all(importlib.util.find_spec(m) is not None for m in ("cadquery", "lib3mf", "trimesh"))
    except ImportError:
        return False


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "cad: needs the CAD stack (cadquery, lib3mf, trimesh); skipped without it"
    )
    config.addinivalue_line(
        "markers",
        "slicer: drives PrusaSlicer (slow); -m 'not slicer' leaves these out of a quick loop",
    )


def pytest_collection_modifyitems(config, items):
    if has_cad_stack():
        return
    skip = pytest.mark.skip(reason="needs the CAD stack: pip install 'fabkit-malleable[print]'")
    for item in items:
        if "cad" in item.keywords:
            item.add_marker(skip)


@pytest.hookimpl(hookwrapper=True)
def pytest_make_collect_report(collector):
    """A test module that imports a package of a missing extra is skipped, saying which."""
    outcome = yield
    report = outcome.get_result()
    if report.failed:
        reason = missing_extra(report.longrepr)
        if reason:
            report.outcome = "skipped"
            report.longrepr = (str(collector.path), 0, f"Skipped: {reason}")
            report.result = []
