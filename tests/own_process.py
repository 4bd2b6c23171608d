"""`python -m fabkit ...` in a process of its own: for the tests whose build forks workers, which
must not inherit this test session's native threads (OCCT, lib3mf) from other tests."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def fabkit_in_own_process(*args: str, timeout: float = 900) -> None:
    """Run `fabkit ARGS` with this checkout first on the path; fail the test with its stderr unless
    it succeeds."""
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    done = subprocess.run(
        [sys.executable, "-m", "fabkit", *args], capture_output=True, text=True, env=env, timeout=timeout
    )
    assert done.returncode == 0, done.stderr
