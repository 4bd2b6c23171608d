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
