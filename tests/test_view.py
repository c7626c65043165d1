"""screwkit.view as a person sees it: a real headless Chromium (Debian's `chromium`, driven by
Playwright) opens the viewer's page; the robot must be drawn (pixels differ from the empty scene)
and `show(q2)` must move it (the pixels that change lie where the robot is). The screenshots of the
UR5, the Panda and the youBot are taken here: into docs/images/ with SCREWKIT_DOCS_IMAGES=1
(`make screenshots`), else into a scratch folder, so a test run leaves the tracked files alone.

A missing browser is a failure, not a skip: `make test` installs it (`make browser`)."""

from __future__ import annotations

import io
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest
from helpers import urdf_path
from screwkit import robots

DOCS = Path(__file__).resolve().parents[1] / "docs" / "images"
SCRATCH = Path(tempfile.mkdtemp(prefix="screwkit-view-"))
CHROMIUM = "/usr/bin/chromium"
# Narrower than about 500 px, viser lays its control panel over the bottom of the scene.
VIEWPORT = {"width": 640, "height": 480}
# Shadows and image-based lighting take seconds a frame in software WebGL.
FAST = {"shadows": False, "environment": False}
# Hide viser's notice that WebGL runs in software (headless has no GPU).
HIDE = ".mantine-Notification-root, .mantine-Notifications-root { display: none !important; }"



@pytest.fixture(scope="module")
def page():
    from playwright.sync_api import sync_playwright

    chromium = shutil.which("chromium") or CHROMIUM
    assert Path(chromium).exists(), "no chromium: run `make browser` (apt-get install chromium)"
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium,
                                    args=["--use-angle=swiftshader", "--enable-unsafe-swiftshader"])
        pg = browser.new_page(viewport=VIEWPORT)
        yield pg
        browser.close()


def image(png: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.int16)


def settled(pg, unlike: np.ndarray | None = None, timeout: float = 40.0) -> np.ndarray:
    """A screenshot once two in a row agree (the client fades in and streams meshes) and, if
    ``unlike`` is given, once the page differs from that screenshot in a few hundred pixels."""
    last = None
    start = time.monotonic()
    while True:
        pg.wait_for_timeout(300)
        shot = image(pg.screenshot())
        stable = last is not None and changed(shot, last).sum() <= 20
        new = unlike is None or changed(shot, unlike).sum() >= 200
        if (stable and new) or time.monotonic() > start + timeout:
            return shot
        last = shot


def open_viewer(pg, viewer) -> np.ndarray:
    pg.goto(viewer.url)
    pg.wait_for_selector("canvas", timeout=20_000)
    pg.add_style_tag(content=HIDE)
    size = pg.viewport_size
    blank = np.full((size["height"], size["width"], 3), 255, dtype=np.int16)
    return settled(pg, unlike=blank)  # at least the grid is drawn


def changed(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.abs(a - b).max(axis=2) > 30


def box(mask: np.ndarray) -> tuple[int, int, int, int]:
    rows, cols = np.nonzero(mask)
    return rows.min(), rows.max(), cols.min(), cols.max()


def check_drawn_and_moves(pg, viewer, q1, q2, name: str) -> None:
    # The page with the robot; the robot hidden (the empty scene); shown again; then moved. Each
    # screenshot waits for the page to change, so a slow client (software WebGL on a loaded
    # machine) is waited for, not mistaken for a robot that is not drawn.
    viewer.show(q1)
    first = open_viewer(pg, viewer)
    viewer.set_visible(False)
    empty = settled(pg, unlike=first, timeout=20.0)
    viewer.set_visible(True)
    drawn = settled(pg, unlike=empty)
    robot = changed(drawn, empty)
    assert robot.sum() > 250, f"{name}: the robot covers only {robot.sum()} pixels"
    viewer.show(q2)
    moved = settled(pg, unlike=drawn)
    motion = changed(drawn, moved)
    assert motion.sum() > 200, f"{name}: show(q2) changed only {motion.sum()} pixels"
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
    with Viewer(ur5, **FAST) as v:
        assert v.url.startswith("http://127.0.0.1:")
        check_drawn_and_moves(page, v, q1, q2, "ur5")
        v.show(q1)
        v.show_frames()
        v.show_screw_axes()
        v.show_ellipsoids()
        v.show_target(ur5.fk(q2))
        path = np.linspace(q1, q2, 30)
        v.show_path(path)
        save_docs_screenshot(page, "ur5")
        v.play(np.linspace(0.0, 0.3, 30), path, speed=3.0)
        np.testing.assert_allclose(v.q, q2)


def test_panda_urdf_meshes_are_drawn_and_move(page):
    from screwkit.view import Viewer

    q1 = np.array([0.0, -0.5, 0.0, -2.2, 0.0, 1.8, 0.8])
    q2 = np.array([1.2, 0.3, 0.0, -1.5, 0.0, 1.8, 0.8])
    with Viewer(urdf_path("panda_description/urdf/panda.urdf"), tip="panda_hand_tcp", **FAST) as v:
        meshes = [p for p in v.model.parts if p.name.startswith("panda_link")]
        assert len(meshes) >= 8  # the DAE visuals of links 0-7
        check_drawn_and_moves(page, v, q1, q2, "panda")
        v.show(q1)
        v.show_frames(links=False)
        save_docs_screenshot(page, "panda")


def save_docs_screenshot(pg, name: str) -> None:
    shot = settled(pg)
    from PIL import Image

    folder = DOCS if os.environ.get("SCREWKIT_DOCS_IMAGES") == "1" else SCRATCH
    folder.mkdir(parents=True, exist_ok=True)
    Image.fromarray(shot.astype(np.uint8)).save(folder / f"{name}.png")


def test_youbot_capstone_is_drawn_and_moves(page):
    from screwkit.mobile import capstone, youbot
    from screwkit.view import Viewer

    result = capstone.pick_and_place()
    rows = result.configs
    with Viewer(youbot(), **FAST) as v:
        check_drawn_and_moves(page, v, rows[0], rows[len(rows) // 3], "youbot")
        # The cube rides in the gripper between the rows where it closes and opens.
        v.play(np.arange(len(rows[::20])) * 0.2, rows[::20], speed=1000.0)
        np.testing.assert_allclose(v.model.cube[:3, 3], capstone.TSC_FINAL[:3, 3], atol=0.03)
        carrying = 1000  # a row between the grasp and the release
        v.play(np.arange(carrying) * 0.01, rows[:carrying], speed=1000.0)
        assert v.model.grasp is not None  # the cube in hand
        v.show_path(rows[::10])
        v.show_frames()
        save_docs_screenshot(page, "youbot")


def test_import_screwkit_loads_no_viewer_or_plotting():
    code = ("import sys, screwkit, screwkit.view, screwkit.plot; "
            "heavy = [m for m in ('viser', 'matplotlib', 'trimesh', 'yourdfpy', 'tqdm') if m in sys.modules]; "
            "print(heavy)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_the_docs_page_examples_run():
    import re

    text = (DOCS.parent / "seeing.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert len(blocks) == 2
    for code in blocks:
        exec(compile(code, "docs/seeing.md", "exec"), {})


def test_urdf_visuals_ride_on_the_right_bodies_and_bad_input_is_refused(tmp_path):
    import screwkit
    from screwkit.view import Viewer
    from screwkit.view._urdf import resolve, visual_parts

    panda = screwkit.Robot.from_urdf(urdf_path("panda_description/urdf/panda.urdf"), tip="panda_hand_tcp")
    parts = {p.name: p for p in visual_parts(urdf_path("panda_description/urdf/panda.urdf"), panda.joint_names)}
    assert parts["panda_link0_0"].body == 0 and parts["panda_link3_0"].body == 3
    assert parts["panda_hand_0"].body == 7 and parts["panda_leftfinger_0"].body == 7  # fixed and off-chain links
    # A part's pose at q is D_i(q) · (its home pose): for the tool, fixed in body 7, that is FK.
    from screwkit.view._geometry import body_motions

    q = np.array([0.3, -0.5, 0.2, -2.0, 0.1, 1.5, 0.7])
    np.testing.assert_allclose(body_motions(panda.screws_space, q)[7] @ panda.home, panda.fk(q), atol=1e-12)
    with pytest.raises(FileNotFoundError, match="package_dirs"):
        resolve("package://no_such_package/meshes/a.stl", tmp_path)
    (tmp_path / "m.stl").write_text("solid x\nendsolid x\n")
    assert resolve("m.stl", tmp_path) == tmp_path / "m.stl"
    with Viewer(robots.load("planar_2r"), **FAST) as v:
        with pytest.raises(screwkit.ShapeError):
            v.show([0.0, 0.0, 0.0])
        with pytest.raises(screwkit.ShapeError):
            v.play([0.0, 1.0], np.zeros((3, 2)))
        with pytest.raises(TypeError):
            Viewer(42)
