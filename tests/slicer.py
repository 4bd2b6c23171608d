"""The tests that drive PrusaSlicer: marked ``slicer`` (the slow ones: ``pytest -m "not slicer"``
leaves them out of a quick loop; the default run and CI keep them) and skipped, saying why, where
it is not on the PATH."""

from __future__ import annotations

import pytest

from fabkit.slicing import executable

REASON = "prusa-slicer is not on the PATH (CI installs Debian's prusa-slicer package)"


def needs_slicer(test):
    return pytest.mark.slicer(pytest.mark.skipif(executable() is None, reason=REASON)(test))
