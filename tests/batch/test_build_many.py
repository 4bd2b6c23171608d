"""`fabkit build-many` on a real Dask cluster: one bundle per design, failures reported per design
without stopping the rest, nothing half-written, a summary table."""

from __future__ import annotations

import json

import pytest
from distributed import LocalCluster

from fabkit.params import load_design, load_preset
from fabkit.params.document import parameter_file
from tests.conftest import FIXTURES


@pytest.fixture
def designs(tmp_path):
    files = []
    for preset in ("tutorial", "chapter"):
        path = tmp_path / f"{preset}.toml"
        path.write_text(parameter_file(load_preset(preset)))
        files.append(path)
    bad = FIXTURES / "rules" / "LJ103.toml"  # fails a rule: no bundle
    missing = tmp_path / "missing.toml"  # cannot be read
    return files, bad, missing


def _assert_bundles(out, files):
    for path in files:
        design = load_design(path)
        folder = out / design.meta.name
        manifest = json.loads((folder / "manifest.json").read_text())
        assert manifest  # the bundle's own index
        drc = json.loads((folder / "drc.json").read_text())
        assert drc["ok"] and drc["design"] == design.meta.name
        assert load_design(folder / "parameters.toml") == design  # the design, read back
    # no temporary folder left behind, and only the bundles that were asked for
    assert sorted(p.name for p in out.iterdir()) == sorted(load_design(f).meta.name for f in files)


def test_local_cluster_builds_the_good_and_reports_the_bad(run_cli, tmp_path, designs):
    files, bad, missing = designs
    out = tmp_path / "bundles"
    rc, stdout, err = run_cli(
        "build-many", *files, bad, missing, "-o", out, "--only", "core", "--workers", "2"
    )
    assert rc == 1, err
    _assert_bundles(out, files)
    lines = stdout.splitlines()
    assert lines[0].split()[:2] == ["design", "status"]
    status = {line.split()[0]: line.split()[1] for line in lines[1:5]}
    # LJ103.toml gives no [meta] name: it is named after its file (issue 28)
    assert status == {"tutorial": "ok", "chapter": "ok", "LJ103": "FAILED", "missing": "FAILED"}
    assert "LJ103" in stdout and "cannot read" in stdout
    assert "2 of 4 designs built, 2 failed" in stdout


def test_scheduler_address_of_a_cluster_started_here(run_cli, tmp_path, designs):
    files, _, _ = designs
    out = tmp_path / "bundles"
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        rc, stdout, err = run_cli(
            "build-many", *files, "-o", out, "--only", "core", "--scheduler", cluster.scheduler_address, "-q"
        )
    assert rc == 0, err
    _assert_bundles(out, files)
    assert "2 of 2 designs built, 0 failed" in stdout


def test_same_name_twice_is_refused_for_the_second(run_cli, tmp_path, designs):
    files, _, _ = designs
    twin = tmp_path / "twin.toml"
    twin.write_text(files[0].read_text())
    out = tmp_path / "bundles"
    rc, stdout, _ = run_cli("build-many", files[0], twin, "-o", out, "--only", "core", "--workers", "1", "-q")
    assert rc == 1 and "also the name of" in stdout
    assert (out / "tutorial" / "manifest.json").exists()


def test_sweep_chunks_on_a_cluster_give_the_same_table(run_cli, tmp_path, monkeypatch):
    import pyarrow.parquet as pq

    import fabkit.sizing.sweep as sweep

    monkeypatch.setattr(sweep, "CHUNK", 50)  # several chunks, several tasks
    space = tmp_path / "space.toml"
    space.write_text(
        '[sweep]\nsample = "lhs"\nn = 230\n\n[flaps]\nturns = {min = 12, max = 28}\n'
        "slot_length = {min = 3.0, max = 7.0}\n"
    )
    assert run_cli("sweep", space, "-o", tmp_path / "here", "-q")[0] == 0
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        rc, _, err = run_cli(
            "sweep", space, "-o", tmp_path / "there", "-q", "--scheduler", cluster.scheduler_address
        )
    assert rc == 0, err
    here = pq.read_table(tmp_path / "here" / "sweep.parquet")
    there = pq.read_table(tmp_path / "there" / "sweep.parquet")
    assert here.equals(there) and here.num_rows == 230
