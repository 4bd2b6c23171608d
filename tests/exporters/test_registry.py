"""One table of exporters: every file a bundle writes (but its own JSON, TOML and profile text)
is made by ``export(artefact, fmt)`` from an (artefact type, format) pair of ``EXPORTERS``, and the
steps call no writer by name."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

import fabkit.exporters as exporters
from fabkit.exporters import EXPORTERS, export

ROOT = Path(__file__).resolve().parents[2]
STEP_MODULES = ("fabkit/bundle/steps.py", "fabkit/bundle/continuum_steps.py", "fabkit/bundle/robot_steps.py")
TEXT = {".json", ".toml", ".ini"}  # written by the bundle itself: data, not a file format's writer


@pytest.mark.parametrize("module", STEP_MODULES)
def test_the_steps_import_no_writer_by_name(module):
    tree = ast.parse((ROOT / module).read_text("utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("fabkit.exporters"):
            names = [a.name for a in node.names]
            assert node.module == "fabkit.exporters" and names == ["export"], (module, node.lineno, names)
        if isinstance(node, ast.Import):
            assert not any(a.name.startswith("fabkit.exporters") for a in node.names), (module, node.lineno)


def test_one_writer_per_format():
    """Each format has one writer function, whatever the artefact type (a new format: one module
    and one line)."""
    writers: dict[str, set[str]] = {}
    for (_, fmt), writer in EXPORTERS.items():
        writers.setdefault(fmt, set()).add(writer.__module__)
    for fmt, modules in writers.items():
        assert len(modules) == 1, (fmt, modules)
    assert {"step", "3mf", "stl", "ply", "glb"} <= set(writers)


def test_an_unknown_pair_names_what_the_artefact_exports_to():
    from fabkit.meshes import Mesh

    with pytest.raises(KeyError, match="no dxf exporter for Mesh .it exports to glb, ply, stl."):
        export(Mesh(np.zeros((0, 3)), np.zeros((0, 3), int)), "dxf")


def _recorded(monkeypatch) -> list[tuple[type, str, bytes]]:
    calls: list[tuple[type, str, bytes]] = []

    def recording(artefact, fmt, **options):
        data = export(artefact, fmt, **options)
        kind = type(artefact[0]) if isinstance(artefact, list) and artefact else type(artefact)
        calls.append((kind, fmt, data))
        return data

    monkeypatch.setattr(exporters, "export", recording)
    return calls


def _check_every_file_came_from_the_table(products, calls) -> None:
    made = {data for _, _, data in calls}
    formats = {fmt for _, fmt in EXPORTERS}
    for kind, fmt, _ in calls:
        assert any(issubclass(kind, k) and fmt == f for k, f in EXPORTERS), (kind, fmt)
    files = [p for p in products if Path(p.path).suffix not in TEXT]
    assert files
    for p in files:
        assert Path(p.path).suffix[1:] in formats, p.path
        assert p.data in made, f"{p.path}: not written by export()"


@pytest.mark.cad
def test_every_file_of_the_link_bundle_comes_from_the_table(monkeypatch):
    from fabkit.bundle import make_products
    from fabkit.params import load_preset

    calls = _recorded(monkeypatch)
    products = make_products(load_preset("tutorial"), "test", workers=1)
    _check_every_file_came_from_the_table(products, calls)
    used = {(k.__name__, f) for k, f, _ in calls}
    for pair in (("SolidModel", "step"), ("PrintProject", "3mf"), ("Mesh", "stl"), ("MeshScene", "glb")):
        assert pair in used


@pytest.mark.cad
def test_every_file_of_the_continuum_bundle_comes_from_the_table(monkeypatch):
    from fabkit.bundle import make_products
    from fabkit.params import ContinuumDesign, load_preset

    calls = _recorded(monkeypatch)
    products = make_products(load_preset("chapter-continuum", ContinuumDesign), "test", workers=1)
    _check_every_file_came_from_the_table(products, calls)
