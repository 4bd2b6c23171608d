"""`fabkit app` in a real browser: the distribution's Chromium (/usr/bin/chromium, `apt-get install
chromium`; .ci/run installs it) driven by Playwright for Python through its ``executable_path``
(Playwright's own browser download is not used).

Reconfigure: the end effector moved by the GUI to a pose of the robot's own (reachable: its link
reaches it) turns green, one beyond any link's reach turns red with that reason; Synthesize, step
to the second candidate, Save: the robot file loads in `fabkit robot fk`, which puts the end
effector at the target at the page's joint angles. Design: a value that breaks a design rule shows
the rule's finding beside its field, an out-of-bounds value the command line's message; Build gives
a zip whose every member is the byte-for-byte file of `fabkit build` on the same parameter file.
Tendon robot, started with a trained model folder: a tension slider dragged moves the tip in the
readout (tendon 1 at +x: towards +x); a target typed in gets the policy's tendon lengths, whose
independent solve puts the tip where the readout says, near the target.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import zipfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest

from tests.app.conftest import ROOT, app_running

CHROMIUM = Path("/usr/bin/chromium")

pytestmark = [pytest.mark.browser, pytest.mark.slow]

# WebGL in software: the page's three.js scene needs a GL context and CI has no GPU
ARGS = ["--no-sandbox", "--use-gl=swiftshader", "--enable-unsafe-swiftshader"]
TIMEOUT_MS = 120_000


@contextmanager
def browser_on(app) -> Iterator:
    """A Chromium page on the app, its first page's scene shown."""
    sync_api = pytest.importorskip(
        "playwright.sync_api", reason="the browser tests need playwright (fabkit[test])"
    )
    if not CHROMIUM.exists():
        if os.environ.get("CI"):
            pytest.fail(f"{CHROMIUM} is missing in CI: .ci/run installs it (apt-get install chromium)")
        pytest.skip(f"{CHROMIUM} is not installed (apt-get install chromium; .ci/run installs it)")
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        context = browser.new_context(viewport={"width": 1000, "height": 700}, accept_downloads=True)
        pg = context.new_page()
        pg.set_default_timeout(TIMEOUT_MS)
        pg.goto(app.url)
        pg.wait_for_selector('[data-testid="verdict"]')
        # the translucent reachable regions cost a software renderer a second a frame (tens of
        # frames a second without them), and every action waits for a frame: hidden, by their
        # checkboxes
        for label in ("Reachable: distal joint", "Reachable: end effector"):
            pg.get_by_label(label).uncheck(force=True)
        yield pg
        browser.close()


@pytest.fixture
def page(running_app):
    with browser_on(running_app) as pg:
        yield pg


def _vector(page, label: str):
    return page.locator(f'xpath=//label[text()="{label}"]/ancestor::div[.//input][1]').locator("input")


def _type_vector(page, label: str, values) -> None:
    inputs = _vector(page, label)
    for k, value in enumerate(values):
        inputs.nth(k).fill(f"{value:.6f}")
        inputs.nth(k).press("Enter")


def _wait_text(page, testid: str, pattern: str) -> str:
    """Wait until the element's text matches ``pattern``; its text."""
    page.wait_for_function(
        "([id, p]) => { const e = document.querySelector(`[data-testid='${id}']`);"
        " return e && new RegExp(p).test(e.innerText); }",
        arg=[testid, pattern],
    )
    return page.inner_text(f'[data-testid="{testid}"]')


def _files(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def _choose(page, label: str, option: str) -> None:
    """Pick ``option`` of the dropdown ``label`` (a Mantine Select: a combobox and its listbox)."""
    page.get_by_label(label, exact=True).click()
    page.get_by_role("option", name=option, exact=True).click()


def _colour(page, testid: str) -> str:
    return page.get_attribute(f'[data-testid="{testid}"]', "data-colour") or ""


def _fabkit(cwd: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "fabkit", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        timeout=600,
    )


def test_reconfigure_in_the_browser(page, running_app):
    from fabkit.api import load_robot

    robot, _, _ = load_robot(None)
    # a pose the robot takes with its own link: reachable by construction
    phi1, phi2 = (a + d for a, d in zip(robot.joint_angles(), (0.6, -0.3), strict=True))
    pts = robot.fk_points(phi1, phi2)
    p5 = pts[5]
    p6 = p5 + 100.0 * (0.5 * (pts[3] + pts[4]) - p5) / np.linalg.norm(0.5 * (pts[3] + pts[4]) - p5)
    _type_vector(page, "P5 (mm)", p5)
    _type_vector(page, "P6 (mm)", p6)
    text = _wait_text(page, "verdict", "^green: reachable")
    assert _colour(page, "verdict") == "green", text

    # beyond reach: farther from the base than the longest link plus the distal link
    far = np.array([3000.0, 0.0, 500.0])
    _type_vector(page, "P5 (mm)", far)
    text = _wait_text(page, "verdict", "^red: ")
    assert _colour(page, "verdict") == "red"
    assert "beyond reach" in text

    _type_vector(page, "P5 (mm)", p5)
    _wait_text(page, "verdict", "^green")
    page.get_by_role("button", name="Synthesize").click()
    first = _wait_text(page, "chosen", r"^candidate 1 of \d+")
    total = int(re.search(r"candidate 1 of (\d+)", first).group(1))
    assert total >= 2
    page.get_by_role("button", name="Next candidate").click()
    second = _wait_text(page, "chosen", r"^candidate 2 of ")
    angles = [float(x) for x in re.findall(r"phi[12] (-?[\d.]+) deg", second)]
    assert len(angles) == 2

    with page.expect_download() as download:
        page.get_by_role("button", name="Save robot file + GLB").click()
    saved = Path(download.value.path())
    status = _wait_text(page, "reconfigure-status", "^saved ")
    folder = Path(re.search(r"saved (\S+)/robot.toml", status).group(1))
    assert folder.parent == Path("out")
    robot_file = running_app.cwd / folder / "robot.toml"
    assert saved.read_bytes() == robot_file.read_bytes()  # the download is the file written
    glb = (running_app.cwd / folder / "scene.glb").read_bytes()
    assert glb[:4] == b"glTF"

    run = _fabkit(
        running_app.cwd, "robot", "fk", str(robot_file), "--phi1", str(angles[0]), "--phi2", str(angles[1])
    )
    assert run.returncode == 0, run.stderr
    reached = np.array(json.loads(run.stdout)["end_effector_mm"])
    # the page shows the angles to 1e-4 deg: at 1.2 m from the axes that is 2e-3 mm
    assert np.linalg.norm(reached - p5) < 0.01, (reached, p5)


def test_design_in_the_browser(page, running_app, tmp_path):
    _choose(page, "Page", "Design")
    page.wait_for_selector('[data-testid="design-summary"]')
    _wait_text(page, "design-summary", "every design rule passes")

    # the design as it stands, before any build: its laser sheets (a picture per sheet the
    # cutter gets, and the sewing route), then the assembled link in the scene
    status = _wait_text(page, "preview-status", "laser sheet picture")
    pictures = int(re.match(r"(\d+) laser sheet", status).group(1))
    page.get_by_text("Laser sheets", exact=True).first.click()
    first = page.locator('xpath=//*[text()="flap-sheet-01"]/following::img[1]')
    first.wait_for()
    page.wait_for_function("([i]) => i.complete && i.naturalWidth > 100", arg=[first.element_handle()])
    before = first.get_attribute("src")
    for stem in ("flap-sheet-01", "sewing-route"):
        assert page.get_by_text(stem, exact=True).count() == 1, stem
    _wait_text(page, "preview-status", "and the assembled link")

    section = page.get_by_text("flaps", exact=True).first
    section.click()
    width = page.get_by_label("flap_width (mm)")
    # 13 mm flaps: 12 of them no longer fit round the 50 mm tube with a web between their roots
    # (the roots' chord 2 r sin(pi / 12) = 12.94 mm < 13 mm + 0.8 mm): LJ121
    chord = 2 * 25.0 * math.sin(math.pi / 12)
    assert chord < 13.0 + 0.8
    width.fill("13")
    width.press("Enter")
    finding = _wait_text(page, "finding-flaps.flap_width", "LJ121")
    assert "error" in finding
    assert _colour(page, "design-summary") == "red"
    # flaps that overlap at their roots cannot be laid out: the page says so, with the rule
    _wait_text(page, "preview-status", "could not be drawn \\(the design fails LJ121\\)")

    width.fill("600")
    width.press("Enter")
    message = _wait_text(page, "finding-flaps.flap_width", "must be at most")
    assert "flaps.flap_width: 600.0 mm must be at most 500 mm" in message

    width.fill("12")
    width.press("Enter")
    _wait_text(page, "design-summary", "every design rule passes")
    # longer flaps: every rule still passes, and the pictures follow the edit
    length = page.get_by_label("flap_length (mm)")
    length.fill("47")
    length.press("Enter")
    page.wait_for_function(
        "([before]) => { const i = document.evaluate('//*[text()=\"flap-sheet-01\"]/following::img[1]',"
        " document, null, XPathResult.FIRST_ORDERED_NODE_TYPE, null).singleNodeValue;"
        " return i && i.src !== before; }",
        arg=[before],
    )
    status = _wait_text(page, "preview-status", "laser sheet picture")
    assert int(re.match(r"(\d+) laser sheet", status).group(1)) >= pictures
    _wait_text(page, "design-summary", "every design rule passes")

    _choose(page, "Build files", "laser")
    with page.expect_download(timeout=600_000) as download:
        page.get_by_role("button", name="Build zip").click()
    archive = zipfile.ZipFile(io.BytesIO(Path(download.value.path()).read_bytes()))
    status = _wait_text(page, "build-status", "^built ")
    parameter_file = re.search(r"fabkit build (\S+) --only laser", status).group(1)
    assert parameter_file.startswith("out/designs/")

    # the same parameter file through the command line, from the same folder
    reference = running_app.cwd / "reference"
    run = _fabkit(running_app.cwd, "build", parameter_file, "--only", "laser", "-o", "reference", "--quiet")
    assert run.returncode == 0, run.stderr
    expected = {
        p.relative_to(reference).as_posix(): p.read_bytes() for p in reference.rglob("*") if p.is_file()
    }
    assert sorted(archive.namelist()) == sorted(expected)
    for name, data in expected.items():
        assert archive.read(name) == data, name
    shutil.rmtree(reference)


def _wait_readout(page, ready, timeout_s: float = TIMEOUT_MS / 1000) -> str:
    """Poll the tendon page's readout until ``ready(text)``; its text."""
    deadline = time.monotonic() + timeout_s
    text = ""
    while time.monotonic() < deadline:
        text = page.inner_text('[data-testid="tendon-readout"]')
        if ready(text):
            return text
        time.sleep(0.2)
    raise AssertionError(f"the readout never got there: {text}")


def _numbers(text: str, before: str) -> np.ndarray | None:
    found = re.search(rf"{before} \[([^\]]*)\]", text)
    return None if found is None else np.array([float(x) for x in found.group(1).split(",")])


def test_tendon_robot_in_the_browser(tmp_path, trained_model):
    from fabkit.control.learn import E_C_MM
    from fabkit.control.robot import TendonRobot

    robot = TendonRobot.from_file(trained_model.robot_file)  # the one the model was trained on
    with app_running(tmp_path, "--model", str(trained_model.folder)) as app, browser_on(app) as page:
        _choose(page, "Page", "Tendon robot")
        rest = robot.solve_lengths(robot.rest_lengths_mm).tip_mm
        text = _wait_readout(page, lambda t: t.startswith("tip "))
        start = _numbers(text, "tip")
        assert np.abs(start - rest).max() < 0.06, (text, rest)  # the model's robot, not the preset

        # drag tendon 1's slider a quarter of the way along its track (0..40 N)
        thumb = page.get_by_role("slider").first
        track = thumb.locator("xpath=ancestor::div[contains(@class, 'mantine-Slider-track')][1]")
        box = track.bounding_box()
        thumb.hover()
        page.mouse.down()
        page.mouse.move(box["x"] + 0.25 * box["width"], box["y"] + box["height"] / 2, steps=8)
        page.mouse.up()
        text = _wait_readout(
            page, lambda t: (_numbers(t, "tensions") is not None) and _numbers(t, "tensions")[0] > 5
        )
        tensions, tip = _numbers(text, "tensions"), _numbers(text, "tip")
        assert 5.0 < tensions[0] < 15.0 and np.all(tensions[1:] == 0.0), text
        pulled = robot.solve_tensions(tensions)  # the readout's tip is the model's for its tensions
        assert np.abs(tip - pulled.tip_mm).max() < 0.06 + 0.05, (text, pulled.tip_mm)
        assert tip[0] > start[0] + 5.0  # tendon 1 runs at +x

        # a target the robot reaches under known lengths, typed in: the policy's lengths
        target = robot.solve_lengths(robot.rest_lengths_mm - [0.0, 9.0, 0.0, 3.0]).tip_mm
        _type_vector(page, "target (mm)", target)

        def aimed(t: str) -> bool:
            shown = _numbers(t, "target")
            return shown is not None and np.abs(shown - target).max() < 0.051 and "policy lengths" in t

        text = _wait_readout(page, aimed)
        lengths = _numbers(text, "policy lengths")
        assert _colour(page, "tendon-readout") == "green", text
        reached = robot.solve_lengths(lengths)  # independently, from cold
        assert np.abs(_numbers(text, "tip") - reached.tip_mm).max() < 0.1, (text, reached.tip_mm)
        miss = np.linalg.norm(reached.tip_mm - target)
        assert miss < E_C_MM and miss < np.linalg.norm(tip - target), (miss, text)


def test_two_tabs_have_their_own_state(page, running_app):
    """A second tab of the same server: a target moved beyond reach in one leaves the other's
    green, and the second tab's Design edit is not the first's."""
    other = page.context.new_page()
    other.set_default_timeout(TIMEOUT_MS)
    other.goto(running_app.url)
    other.wait_for_selector('[data-testid="verdict"]')
    for label in ("Reachable: distal joint", "Reachable: end effector"):
        other.get_by_label(label).uncheck(force=True)
    before = _wait_text(other, "verdict", "^green")

    _type_vector(page, "P5 (mm)", [3000.0, 0.0, 500.0])
    _wait_text(page, "verdict", "^red: beyond reach")
    other.wait_for_timeout(1000)  # what the server would have sent the other tab by now
    assert other.inner_text('[data-testid="verdict"]') == before
    assert _colour(other, "verdict") == "green"

    _choose(other, "Page", "Design")
    other.get_by_text("flaps", exact=True).first.click()
    width = other.get_by_label("flap_width (mm)")
    width.fill("13")
    width.press("Enter")
    _wait_text(other, "finding-flaps.flap_width", "LJ121")
    _choose(page, "Page", "Design")
    _wait_text(page, "design-summary", "every design rule passes")
    other.close()


def _leftovers(folder: Path) -> list[str]:
    """What an unfinished write leaves in ``folder``: hidden files and folders (the writer's
    ``.NAME.partial-PID...``, ``.NAME.old-PID-...``), anywhere below it."""
    return sorted(p.relative_to(folder).as_posix() for p in folder.rglob(".*")) if folder.exists() else []


def _complete(bundle: Path) -> bool:
    """The bundle holds exactly the files its manifest lists, each with the manifest's hash."""
    import hashlib

    manifest = json.loads((bundle / "manifest.json").read_text("utf-8"))
    listed = {f["path"]: f["sha256"] for f in manifest["files"]}
    found = {
        p: hashlib.sha256(data).hexdigest() for p, data in _files(bundle).items() if p != "manifest.json"
    }
    return found == listed


def test_ctrl_c_while_a_build_runs(tmp_path, monkeypatch):
    """Issue 25: "runs until Ctrl-C" and the CLI's rule "Ctrl-C: exit 130, nothing left behind",
    with a Design-page Build of every file in flight (its workers making the printed parts): the
    app ends promptly with 130 and no traceback, and its output folder holds no partial bundle,
    hidden or not, and its temporary folder nothing the build had begun."""
    # the app's temporary folder, its workers' too: short (the workers' server listens on a socket
    # there, whose path may have 107 bytes at most)
    temporary = Path(tempfile.mkdtemp(prefix="fk-"))
    with contextlib.ExitStack() as stack:
        stack.callback(shutil.rmtree, temporary, ignore_errors=True)
        with monkeypatch.context() as env:  # not the browser's
            env.setenv("TMPDIR", str(temporary))
            app = stack.enter_context(app_running(tmp_path))
        page = stack.enter_context(browser_on(app))
        _choose(page, "Page", "Design")
        _wait_text(page, "design-summary", "every design rule passes")
        assert page.get_by_label("Build files", exact=True).input_value() == "all"
        page.get_by_role("button", name="Build zip").click()
        _wait_text(page, "build-status", "building")
        time.sleep(1.0)  # the build's workers are busy with the printed parts by now
        started = time.monotonic()
        code, err = app.interrupt()
        took = time.monotonic() - started
        assert sorted(temporary.iterdir()) == []
    assert code == 130, err
    assert not any(word in err for word in ("Traceback", "Exception", "Warning")), err
    assert err.endswith("fabkit: interrupted; nothing left behind\n"), err
    assert _leftovers(app.output) == []
    # the bundle is complete (built before the Ctrl-C) or absent, and then the app says so
    bundle = app.output / "bundles" / "tutorial-001"
    if bundle.exists():
        assert _complete(bundle)
    else:
        assert "fabkit app: stopped before it was written: out/bundles/tutorial-001\n" in err, err
        assert not (app.output / "bundles").exists() or not any((app.output / "bundles").iterdir())
    # the server's own stop takes up to a few seconds (viser joins its event loop); the build's
    # workers stop at once and the build at its next look (0.1 s), not when it would be done
    assert took < 10, took
