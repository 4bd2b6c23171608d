"""Shared workspaces (built once per session: a build takes about a second per region)."""

from __future__ import annotations

import pytest

from fabkit.reconfig import ReconfigurableWorkspace


@pytest.fixture(scope="session")
def chapter_ws() -> ReconfigurableWorkspace:
    """The chapter's values, the link starting at P1, no joint offset (the chapter's curves)."""
    return ReconfigurableWorkspace.chapter()


@pytest.fixture(scope="session")
def robot_ws() -> ReconfigurableWorkspace:
    """The chapter's values on the default robot file's dimensions (base 60 mm, joint offset 40 mm)."""
    return ReconfigurableWorkspace.chapter(base_height=60.0, joint_offset=40.0)
