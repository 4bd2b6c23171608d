"""What `fabkit build` says about its own work agrees with what it did (issue 28): the progress
line counts the files the table lists (the manifest too), and a folder that is not a bundle is
refused before any work."""

from __future__ import annotations

import json
import re
import subprocess
import sys


def test_progress_counts_the_files_the_table_lists(run_cli, tmp_path):
    out = tmp_path / "b"
    code, stdout, stderr = run_cli("build", "--only", "laser", "-o", out)
    assert code == 0, stderr
    (said,) = re.findall(r"write (\d+) files", stderr)
    (listed,) = re.findall(r"^(\d+) files in ", stdout, re.M)
    on_disk = sum(1 for p in out.rglob("*") if p.is_file())
    manifest = json.loads((out / "manifest.json").read_text())["files"]
    assert int(said) == int(listed) == on_disk == len(manifest) + 1  # the manifest lists the rest


def test_refusing_a_folder_that_is_not_a_bundle_comes_before_any_work(tmp_path):
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "notes.txt").write_text("my own file\n")
    # in a fresh interpreter: the refusal must come before the workers' server starts and before
    # the design-rule check runs (the work that made it take seconds)
    probe = (
        "import sys\n"
        "from fabkit.cli import main\n"
        f"code = main(['build', '-o', {str(folder)!r}])\n"
        "print(code, sorted(m for m in ('fabkit.bundle.workers', 'fabkit.checks.report', 'cadquery') "
        "if m in sys.modules))\n"
    )
    run = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert run.stdout.split("\n")[0] == "3 []", run.stdout + run.stderr
    assert "is not a fabkit bundle" in run.stderr
    assert sorted(p.name for p in folder.iterdir()) == ["notes.txt"]
