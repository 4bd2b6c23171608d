"""One error root: every exception class fabkit defines derives from FabkitError, and only those map
to an exit code; anything else shows as the bug it is."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from fabkit.errors import BuildError, BundleError, FabkitError, InputError

# Imports every module of the package in a fresh interpreter (a module's import may have effects on
# the process: bundle/ready.py freezes the garbage collector) and lists every exception class
# defined in fabkit. A module that needs the CAD stack is skipped only when that stack is absent.
_WALK = r"""
import importlib, importlib.util, inspect, json, pkgutil, sys
import fabkit

CAD = ("cadquery", "OCP", "lib3mf", "trimesh")
out = {"modules": [], "skipped": [], "classes": {}}
for info in pkgutil.walk_packages(fabkit.__path__, "fabkit."):
    try:
        module = importlib.import_module(info.name)
    except ModuleNotFoundError as exc:
        top = (exc.name or "").partition(".")[0]
        try:
            absent = top in CAD and importlib.util.find_spec(top) is None
        except ModuleNotFoundError:  # the light install's finder refuses it: absent
            absent = top in CAD
        if not absent:
            raise
        out["skipped"].append(info.name)
        continue
    out["modules"].append(info.name)
    for name, obj in vars(module).items():
        if inspect.isclass(obj) and issubclass(obj, BaseException) and obj.__module__.startswith("fabkit"):
            out["classes"][f"{obj.__module__}.{obj.__qualname__}"] = [
                f"{c.__module__}.{c.__qualname__}" for c in obj.__mro__
            ]
print(json.dumps(out))
"""


@pytest.fixture(scope="module")
def walked() -> dict:
    result = subprocess.run([sys.executable, "-c", _WALK], capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout.splitlines()[-1])


def test_every_module_imports(walked):
    assert {"fabkit.cli", "fabkit.cli.common", "fabkit.errors", "fabkit.kinematics.robot"} <= set(
        walked["modules"]
    )
    # a module is skipped only when the CAD stack is absent (the light install)
    try:
        import cadquery  # noqa: F401
    except ModuleNotFoundError:
        return
    assert walked["skipped"] == []


def test_every_exception_class_derives_from_fabkit_error(walked):
    classes = walked["classes"]
    # the nine that did not before, and the base's own family
    named = {
        "fabkit.control.robot.ControlInputError": ValueError,
        "fabkit.control.learn.DataError": ValueError,
        "fabkit.reconfig.workspace.WorkspaceError": ValueError,
        "fabkit.reconfig.synthesis.SynthesisError": ValueError,
        "fabkit.kinematics.link.LinkShapeError": ValueError,
        "fabkit.kinematics.robot.RobotGeometryError": ValueError,
        "fabkit.params.units.UnitError": ValueError,
        "fabkit.generators.mesh.MeshError": RuntimeError,
        "fabkit.sizing.solve.Infeasible": None,
    }
    for name, builtin in named.items():
        if name not in classes:
            continue
        mro = classes[name]
        if builtin is not None:  # callers that catch the builtin still do
            assert f"builtins.{builtin.__name__}" in mro, name
    assert set(named) - {"fabkit.generators.mesh.MeshError"} <= set(classes)
    outside = {name for name, mro in classes.items() if "fabkit.errors.FabkitError" not in mro}
    assert not outside, f"exception classes outside the error root: {sorted(outside)}"


def test_exit_codes_belong_to_the_error_classes():
    assert (FabkitError.exit_code, InputError.exit_code, BundleError.exit_code, BuildError.exit_code) == (
        1,
        2,
        3,
        4,
    )


def test_a_bare_value_error_is_a_bug_not_bad_input(monkeypatch, run_cli):
    """A ValueError from fabkit's own code is not mapped to exit 2: it escapes with its traceback."""
    import fabkit.cli.link as link

    def broken(args):
        raise ValueError("a bug")

    monkeypatch.setattr(link, "cmd_presets", broken)
    with pytest.raises(ValueError, match="a bug"):
        run_cli("presets")


def test_an_unwritable_bundle_exits_3(run_cli, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code, _, err = run_cli("check", "--preset", "tutorial", "-o", blocker / "report.txt")
    assert code == 3 and "cannot write" in err and "Traceback" not in err
