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


@pytest.fixture(scope="session")
def tutorial_laser_bundle(tmp_path_factory):
    """The tutorial preset's laser files, built once by the real command."""
    target = tmp_path_factory.mktemp("laser") / "tutorial"
    assert main(["build", "--preset", "tutorial", "-o", str(target), "--only", "laser",
                 "-q"]) == 0
    return target


@pytest.fixture(scope="session")
def chapter_laser_bundle(tmp_path_factory):
    target = tmp_path_factory.mktemp("laser") / "chapter"
    assert main(["build", "--preset", "chapter", "-o", str(target), "--only", "laser",
                 "-q"]) == 0
    return target


@pytest.fixture(scope="session")
def print_bundles(tmp_path_factory):
    """The printable parts of both presets, built once by the real command."""
    out = {}
    for preset in ("tutorial", "chapter"):
        target = tmp_path_factory.mktemp("print") / preset
        assert main(["build", "--preset", preset, "-o", str(target), "--only", "print",
                     "-q"]) == 0
        out[preset] = target
    return out


@pytest.fixture(scope="session")
def full_bundles(tmp_path_factory):
    """The complete bundle of both presets, built once by the real command."""
    out = {}
    for preset in ("tutorial", "chapter"):
        target = tmp_path_factory.mktemp("full") / preset
        assert main(["build", "--preset", preset, "-o", str(target), "-q"]) == 0
        out[preset] = target
    return out
