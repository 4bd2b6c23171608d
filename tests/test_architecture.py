"""The layering of docs/architecture.md holds (import-linter's contracts in pyproject.toml), and a
deliberate back-edge breaks it."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LINT_IMPORTS = Path(sys.executable).with_name("lint-imports")


def lint_imports(tree: Path) -> subprocess.CompletedProcess[str]:
    env = {"PATH": str(LINT_IMPORTS.parent), "PYTHONPATH": str(tree), "HOME": str(tree)}
    return subprocess.run(
        [str(LINT_IMPORTS), "--config", str(tree / "pyproject.toml"), "--no-cache"],
        cwd=tree,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_the_contracts_hold():
    result = lint_imports(ROOT)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "0 broken" in result.stdout


def test_a_back_edge_breaks_the_build(tmp_path):
    shutil.copytree(ROOT / "fabkit", tmp_path / "fabkit", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path)
    units = tmp_path / "fabkit" / "params" / "units.py"
    units.write_text(units.read_text() + "\nimport fabkit.bundle  # a parameter reaching up\n")
    result = lint_imports(tmp_path)
    assert result.returncode != 0
    assert "fabkit.params.units -> fabkit.bundle" in result.stdout


def test_a_module_outside_the_layers_breaks_the_build(tmp_path):
    """The layers contract is exhaustive: a new module of fabkit must be given its layer."""
    shutil.copytree(ROOT / "fabkit", tmp_path / "fabkit", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path)
    (tmp_path / "fabkit" / "stray.py").write_text('"""A loose module at the top of the package."""\n')
    result = lint_imports(tmp_path)
    assert result.returncode != 0
    assert "fabkit.stray" in result.stdout and "not listed as layers" in result.stdout
