"""The screenshots of docs/app.md (docs/images/app-*.png): `fabkit app` started in a scratch
folder, driven by Playwright in the distribution's Chromium (/usr/bin/chromium), as the browser
tests drive it.

    python scripts/make_app_screenshots.py [--pages reconfigure design tendon] [--model FOLDER]

With ``--model`` (a trained model folder: docs/app.md says how to make one) the tendon page is the
one `fabkit app --model FOLDER` serves, with the policy's target.

Look at what it wrote before committing it.
"""

from __future__ import annotations

import argparse
import os
import signal
import socket
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
IMAGES = ROOT / "docs" / "images"
CHROMIUM = "/usr/bin/chromium"
ARGS = ["--no-sandbox", "--use-gl=swiftshader", "--enable-unsafe-swiftshader"]


def _port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _wait_text(page, testid: str, pattern: str) -> None:
    page.wait_for_function(
        "([id, p]) => { const e = document.querySelector(`[data-testid='${id}']`);"
        " return e && new RegExp(p).test(e.innerText); }",
        arg=[testid, pattern],
    )


def _choose(page, label: str, option: str) -> None:
    page.get_by_label(label, exact=True).click()
    page.get_by_role("option", name=option, exact=True).click()


def _close_toasts(page) -> None:
    """viser's "software WebGL" notice: true here (no GPU), noise in a picture."""
    for button in page.locator(".mantine-Notification-closeButton").all():
        button.click()


def _shot(page, name: str) -> None:
    _close_toasts(page)
    page.wait_for_timeout(3000)  # the scene's last frame
    out = IMAGES / f"app-{name}.png"
    page.screenshot(path=str(out))
    print(out.relative_to(ROOT))


def _type_vector(page, label: str, values) -> None:
    inputs = page.locator(f'xpath=//label[text()="{label}"]/ancestor::div[.//input][1]').locator("input")
    for k, value in enumerate(values):
        inputs.nth(k).fill(f"{value:.3f}")
        inputs.nth(k).press("Enter")


def reconfigure(page) -> None:
    import numpy as np

    from fabkit.api import load_robot

    # a target the robot reaches with another link shape: its pose at other joint angles
    robot, _, _ = load_robot(None)
    phi1, phi2 = (a + d for a, d in zip(robot.joint_angles(), (0.9, -0.6), strict=True))
    pts = robot.fk_points(phi1, phi2)
    joint = 0.5 * (pts[3] + pts[4])
    _type_vector(page, "P5 (mm)", pts[5])
    _type_vector(page, "P6 (mm)", pts[5] + 100.0 * (joint - pts[5]) / np.linalg.norm(joint - pts[5]))
    _wait_text(page, "verdict", "^green")
    page.get_by_role("button", name="Synthesize").click()
    _wait_text(page, "chosen", r"^candidate 1 of \d+")
    page.get_by_role("button", name="Next candidate").click()
    _wait_text(page, "chosen", r"^candidate 2 of ")


def design(page) -> None:
    _choose(page, "Page", "Design")
    _wait_text(page, "preview-status", "and the assembled link")
    page.get_by_text("Laser sheets", exact=True).first.click()
    page.get_by_text("flap-sheet-01", exact=True).scroll_into_view_if_needed()
    _shot(page, "design-sheets")
    page.get_by_text("Laser sheets", exact=True).first.click()
    page.get_by_text("flaps", exact=True).first.click()
    length = page.get_by_label("flap_length (mm)")
    length.fill("30")  # shorter flaps hold less: findings beside the fields
    length.press("Enter")
    _wait_text(page, "finding-flaps.flap_length", "LJ110")
    _wait_text(page, "preview-status", "and the assembled link")
    page.get_by_label("slot_length (mm)").scroll_into_view_if_needed()


def tendon(page) -> None:
    _choose(page, "Page", "Tendon robot")
    _wait_text(page, "tendon-readout", "tip")
    thumb = page.get_by_role("slider").first
    track = thumb.locator("xpath=ancestor::div[contains(@class, 'mantine-Slider-track')][1]")
    box = track.bounding_box()
    thumb.hover()
    page.mouse.down()
    page.mouse.move(box["x"] + 0.3 * box["width"], box["y"] + box["height"] / 2, steps=8)
    page.mouse.up()
    _wait_text(page, "tendon-readout", r"tensions \[[1-9]")


PAGES = {"reconfigure": reconfigure, "design": design, "tendon": tendon}


def main() -> None:
    from playwright.sync_api import sync_playwright

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pages", nargs="+", choices=sorted(PAGES), default=list(PAGES))
    parser.add_argument("--model", help="a trained model folder for the tendon page")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        port = _port()
        extra = ["--model", str(Path(args.model).resolve())] if args.model else []
        app = subprocess.Popen(
            [sys.executable, "-m", "fabkit", "app", "--port", str(port), "-o", "out", *extra],
            cwd=scratch,
            env={**os.environ, "PYTHONPATH": str(ROOT)},
            stdout=subprocess.PIPE,
            text=True,
        )
        try:
            assert app.stdout is not None
            while not app.stdout.readline().startswith("fabkit app: http"):
                if app.poll() is not None:
                    raise SystemExit(f"fabkit app ended ({app.returncode})")
            with sync_playwright() as p:
                browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
                for name in args.pages:
                    page = browser.new_page(viewport={"width": 1280, "height": 800})
                    page.set_default_timeout(300_000)
                    page.goto(f"http://127.0.0.1:{port}")
                    page.wait_for_selector('[data-testid="verdict"]')
                    PAGES[name](page)
                    _shot(page, name)
                    page.close()
                browser.close()
        finally:
            app.send_signal(signal.SIGINT)
            app.communicate(timeout=60)


if __name__ == "__main__":
    main()
