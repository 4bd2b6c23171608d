from __future__ import annotations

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
    parser.addoption("--regen-golden", action="store_true",
                     help="rewrite tests/golden/ from the current code (and PNG previews)")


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
    return {preset: _build_once(tmp_path_factory, preset, "print")
            for preset in ("tutorial", "chapter")}


@pytest.fixture(scope="session")
def full_bundles(tmp_path_factory):
    """The complete bundle of both presets, built once by the real command."""
    return {preset: _build_once(tmp_path_factory, preset) for preset in ("tutorial", "chapter")}
