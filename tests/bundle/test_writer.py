"""The one writer's artefacts as a script sees them, and its stop after Ctrl-C in a process that
builds in other threads (`fabkit app`'s pages): nothing is written after it, and a build running
in another thread ends at its next step with no trace in its folder."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import pytest

from fabkit.bundle import writer
from fabkit.bundle.writer import Product, Provenance
from fabkit.errors import Interrupted


def test_printing_a_product_shows_its_size_not_its_bytes():
    product = Product("flap-sheet", "laser/flap-sheet-01.dxf", b"0\nSECTION\n" * 100_000, "laser")
    text = repr(product)
    assert len(text) < 120
    assert "laser/flap-sheet-01.dxf" in text and "1000000 bytes" in text and "SECTION" not in text


@pytest.fixture
def fresh_writer(monkeypatch):
    """The writer as in a process that has not been interrupted (the stop is for good: a
    process stops once)."""
    monkeypatch.setattr(writer, "_WRITES", writer._Writes())


def _everything(folder: Path) -> list[str]:
    return sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*"))


def test_nothing_is_written_after_the_stop(tmp_path, fresh_writer):
    writer.write_file(tmp_path / "before.txt", b"written before\n")
    assert writer.stop_writing() == []  # nothing was running
    provenance = Provenance("tutorial", "test", "0" * 64, True)
    attempts = {
        "write_file": lambda: writer.write_file(tmp_path / "new" / "a.txt", b"x", parents=True),
        "write_file over a file": lambda: writer.write_file(tmp_path / "before.txt", b"replaced"),
        "write_folder": lambda: writer.write_folder(tmp_path / "model", {"model.json": b"{}"}),
        "make_folder": lambda: writer.make_folder(tmp_path / "folder"),
        "write_bundle": lambda: writer.write_bundle(
            tmp_path / "bundle", provenance, [Product("bom", "bom.csv", b"a,b\n", "core")]
        ),
    }
    for what, attempt in attempts.items():
        with pytest.raises(Interrupted, match="interrupted; nothing written"):
            attempt()
        assert _everything(tmp_path) == ["before.txt"], what  # no partial, hidden or not
    assert (tmp_path / "before.txt").read_bytes() == b"written before\n"
    writer.make_folder(tmp_path)  # a folder that is there is no write


def test_a_build_in_another_thread_stops_at_its_next_step_and_leaves_nothing(tmp_path, fresh_writer):
    """As a Design-page Build in a callback thread of `fabkit app` when Ctrl-C comes: the steps
    run in that thread (one worker: the light steps of core and laser, a second or more here)."""
    from fabkit.bundle import build
    from fabkit.bundle.graph import plan
    from fabkit.params import load_preset

    target = tmp_path / "bundles" / "tutorial-001"
    steps: list[str] = []
    outcome: list[BaseException | None] = []

    def run() -> None:
        try:
            build(
                load_preset("tutorial"),
                "test",
                target,
                groups=("core", "laser"),
                workers=1,
                progress=steps.append,
            )
            outcome.append(None)
        except BaseException as exc:
            outcome.append(exc)

    thread = threading.Thread(target=run)
    thread.start()
    deadline = time.monotonic() + 120
    while len(steps) < 2 and time.monotonic() < deadline:  # in its steps, not yet writing
        time.sleep(0.005)
    assert len(steps) >= 2 and thread.is_alive(), steps
    stopped = writer.stop_writing()  # returns once the build has ended
    thread.join(30)
    assert not thread.is_alive()
    assert stopped == [str(target)]
    assert len(outcome) == 1 and isinstance(outcome[0], Interrupted), outcome
    assert len(steps) < len(plan(("core", "laser"), "link")), steps  # it did not go on to the end
    assert _everything(tmp_path) == []  # not even the bundles folder: it is made when writing
