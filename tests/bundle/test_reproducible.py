"""A bundle is a function of its parameters and fabkit's version: built again, in one process or
in workers, it is the same byte for byte (no time stamps, no random UUIDs, no counters that run
on from what the process wrote before, no mesh that depends on which steps shared a process)."""

from __future__ import annotations

import pytest

from fabkit.cli import main


def _files(folder):
    return {
        p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()
    }


def test_the_tutorial_built_again_inline_is_the_same_bundle(full_bundles, tmp_path, monkeypatch):
    """The session's tutorial bundle was built by workers; this one in this process, one step
    after another (FABKIT_WORKERS=1), after the test run has written many STEP files here."""
    monkeypatch.setenv("FABKIT_WORKERS", "1")
    again = tmp_path / "again"
    assert main(["build", "--preset", "tutorial", "-o", str(again), "-q"]) == 0
    first, second = _files(full_bundles["tutorial"]), _files(again)
    assert first.keys() == second.keys()
    assert [path for path in first if first[path] != second[path]] == []


@pytest.mark.cad
def test_step_files_carry_source_date_epoch_or_the_epoch(monkeypatch):
    import cadquery as cq

    from fabkit.exporters import export
    from fabkit.generators.solids import SolidModel

    box = SolidModel.solid("box", cq.Solid.makeBox(10, 10, 10))
    assert b"'1970-01-01T00:00:00'" in export(box, "step")
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    data = export(box, "step")
    assert b"'2023-11-14T22:13:20'" in data and b"PRODUCT('box'" in data
