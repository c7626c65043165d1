"""screwkit.view as a person sees it: a real headless Chromium (Debian's `chromium`, driven by
Playwright) opens the viewer's page; the robot must be drawn (pixels differ from the empty scene)
and `show(q2)` must move it (the pixels that change lie where the robot is). The screenshots of the
UR5, the Panda and the youBot in docs/images/ are written here.

A missing browser is a failure, not a skip: `make test` installs it (`make browser`)."""

from __future__ import annotations

import io
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from helpers import urdf_path
from screwkit import robots

DOCS = Path(__file__).resolve().parents[1] / "docs" / "images"
CHROMIUM = "/usr/bin/chromium"
# Hide the side panel and viser's notice that WebGL runs in software (headless has no GPU).
HIDE = ".mantine-Notification-root, .mantine-Notifications-root, [class*='ControlPanel'] { display: none !important; }"


# The minimised panel ("Connected"): hide the outermost fixed or absolute box around that text.
HIDE_PANEL = """() => {
  for (const el of document.querySelectorAll('*')) {
    if (el.childElementCount === 0 && el.textContent.trim() === 'Connected') {
      let box = el, outer = null;
      while (box && box !== document.body) {
        const p = getComputedStyle(box).position;
        if (p === 'fixed' || p === 'absolute') outer = box;
        box = box.parentElement;
      }
      if (outer) outer.style.display = 'none';
    }
  }
}"""


@pytest.fixture(scope="module")
def page():
    from playwright.sync_api import sync_playwright

    chromium = shutil.which("chromium") or CHROMIUM
    assert Path(chromium).exists(), "no chromium: run `make browser` (apt-get install chromium)"
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium,
                                    args=["--use-angle=swiftshader", "--enable-unsafe-swiftshader"])
        pg = browser.new_page(viewport={"width": 640, "height": 480})
        yield pg
        browser.close()


def image(png: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.int16)


def settled(pg, timeout: float = 20.0) -> np.ndarray:
    """A screenshot once two in a row agree (the client fades in and streams meshes)."""
    last = None
    end = time.monotonic() + timeout
    while True:
        pg.wait_for_timeout(400)
        shot = image(pg.screenshot())
        if last is not None and np.abs(shot - last).max() <= 2:
            return shot
        if time.monotonic() > end:
            return shot
        last = shot


def open_viewer(pg, viewer) -> np.ndarray:
    pg.goto(viewer.url)
    pg.wait_for_selector("canvas", timeout=20_000)
    pg.add_style_tag(content=HIDE)
    pg.evaluate(HIDE_PANEL)
    return settled(pg)


def changed(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.abs(a - b).max(axis=2) > 30


def box(mask: np.ndarray) -> tuple[int, int, int, int]:
    rows, cols = np.nonzero(mask)
    return rows.min(), rows.max(), cols.min(), cols.max()


def check_drawn_and_moves(pg, viewer, q1, q2, name: str) -> None:
    viewer.show(q1)
    drawn = open_viewer(pg, viewer)
    viewer.set_visible(False)
    empty = settled(pg)
    robot = changed(drawn, empty)
    assert robot.sum() > 1000, f"{name}: the robot covers only {robot.sum()} pixels"
    viewer.set_visible(True)
    viewer.show(q2)
    moved = settled(pg)
    motion = changed(drawn, moved)
    assert motion.sum() > 500, f"{name}: show(q2) changed only {motion.sum()} pixels"
    # Where it changed, the robot was drawn before or is drawn now.
    robot_now = robot | changed(moved, empty)
    r0, r1, c0, c1 = box(robot_now)
    inside = motion[r0:r1 + 1, c0:c1 + 1].sum()
    assert inside >= 0.95 * motion.sum(), f"{name}: the motion lies outside the robot"


def test_ur5_is_drawn_and_moves(page):
    from screwkit.view import Viewer

    ur5 = robots.load("ur5")
    q1 = np.array([0.0, -1.2, 1.4, -1.6, -1.57, 0.0])
    q2 = np.array([1.0, -0.6, 0.9, -1.0, -1.57, 0.5])
    with Viewer(ur5) as v:
        assert v.url.startswith("http://127.0.0.1:")
        check_drawn_and_moves(page, v, q1, q2, "ur5")
        v.show(q1)
        v.show_frames()
        v.show_screw_axes()
        v.show_ellipsoids()
        v.show_target(ur5.fk(q2))
        path = np.linspace(q1, q2, 30)
        v.show_path(path)
        v.play(np.linspace(0.0, 0.3, 30), path, speed=3.0)
        np.testing.assert_allclose(v.q, q2)
        v.show(q1)
        DOCS.mkdir(parents=True, exist_ok=True)
        (DOCS / "ur5.png").write_bytes(page.screenshot())


def test_panda_urdf_meshes_are_drawn_and_move(page):
    from screwkit.view import Viewer

    q1 = np.array([0.0, -0.5, 0.0, -2.2, 0.0, 1.8, 0.8])
    q2 = np.array([1.2, 0.3, 0.0, -1.5, 0.0, 1.8, 0.8])
    with Viewer(urdf_path("panda_description/urdf/panda.urdf"), tip="panda_hand_tcp") as v:
        meshes = [p for p in v.model.parts if p.name.startswith("panda_link")]
        assert len(meshes) >= 8  # the DAE visuals of links 0-7
        check_drawn_and_moves(page, v, q1, q2, "panda")
        v.show(q1)
        v.show_frames(links=False)
        (DOCS / "panda.png").write_bytes(image_png(settled(page)))


def image_png(a: np.ndarray) -> bytes:
    from PIL import Image

    out = io.BytesIO()
    Image.fromarray(a.astype(np.uint8)).save(out, format="PNG")
    return out.getvalue()


def test_youbot_capstone_is_drawn_and_moves(page):
    from screwkit.mobile import capstone, youbot
    from screwkit.view import Viewer

    result = capstone.pick_and_place()
    rows = result.configs
    with Viewer(youbot()) as v:
        check_drawn_and_moves(page, v, rows[0], rows[len(rows) // 3], "youbot")
        # The cube rides in the gripper between the rows where it closes and opens.
        v.model.reset()
        v.play(np.arange(len(rows[::20])) * 0.2, rows[::20], speed=1000.0)
        np.testing.assert_allclose(v.model.cube[:3, 3], capstone.TSC_FINAL[:3, 3], atol=0.03)
        v.show(rows[len(rows) // 2])
        v.show_path(rows[::10])
        v.show_frames()
        (DOCS / "youbot.png").write_bytes(image_png(settled(page)))


def test_import_screwkit_loads_no_viewer_or_plotting():
    code = ("import sys, screwkit, screwkit.view; "
            "heavy = [m for m in ('viser', 'matplotlib', 'trimesh', 'yourdfpy', 'tqdm') if m in sys.modules]; "
            "print(heavy)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
