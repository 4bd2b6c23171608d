"""The Khronos glTF validator (npm ``gltf-validator``; .ci/run installs it) on a GLB's bytes."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

VALIDATOR_DIRS = [os.environ.get("FABKIT_GLTF_VALIDATOR_DIR", ""), "/opt/gltf-validator/node_modules"]
VALIDATE_JS = """
const fs = require('fs');
const validator = require('gltf-validator');
validator.validateBytes(new Uint8Array(fs.readFileSync(process.argv[1])))
  .then((r) => console.log(JSON.stringify(r)))
  .catch((e) => { console.error(String(e)); process.exit(2); });
"""


def validator_dir() -> str | None:
    """Where the validator's node module is, or None (no node, or the module is not installed)."""
    if shutil.which("node") is None:
        return None
    for d in VALIDATOR_DIRS:
        if d and (Path(d) / "gltf-validator").is_dir():
            return d
    return None


def assert_valid(data: bytes, tmp_path: Path, where: str) -> None:
    """The validator finds no error and no warning in ``data`` (a GLB)."""
    path = tmp_path / "checked.glb"
    path.write_bytes(data)
    run = subprocess.run(
        ["node", "-e", VALIDATE_JS, str(path)],
        capture_output=True,
        text=True,
        env={**os.environ, "NODE_PATH": where},
        timeout=120,
        check=False,
    )
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    issues = report["issues"]
    print(
        "gltf-validator",
        report["validatorVersion"],
        {k: issues[k] for k in ("numErrors", "numWarnings", "numInfos", "numHints")},
    )
    assert issues["numErrors"] == 0, [m for m in issues["messages"] if m["severity"] == 0][:5]
    assert issues["numWarnings"] == 0, [m for m in issues["messages"] if m["severity"] == 1][:5]
