"""The browser client in a real headless Chromium (Debian's, through Playwright's executable_path): the page served
by ``fxray serve --backend model`` loads and draws; held arrow keys, WASD and a mouse drag move the camera the way
the keys say; a panel edit changes the scene and a bad value gets the server's error on the page, which goes on
working; "save PNG" saves the frame as drawn. After each step the canvas must equal ``fxray.fixed.render`` of the
parameters the page reports. The test saves a screenshot (build/serve/browser.png)."""

from __future__ import annotations

import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from fxray import fixed, image, scene
from fxray.devtools.browser import CHROMIUM, FLAGS, ensure
from fxray.verif.cores import ROOT

W, H = 64, 48


def _browser() -> None:
    why = ensure()
    if why:
        pytest.skip(why)


@pytest.fixture
def server_url() -> Iterator[str]:
    p = subprocess.Popen([sys.executable, "-m", "fxray.cli", "serve", "--backend", "model", "--port", "0", "--size",
                          f"{W}x{H}"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout is not None
    line = p.stdout.readline()
    assert line.startswith("fxray serve: http://"), line + (p.stderr.read() if p.stderr else "")
    try:
        yield line.split()[2]
    finally:
        p.terminate()
        assert p.wait(timeout=20) == 0


def test_browser_client(server_url: str, tmp_path: Path) -> None:
    _browser()
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=FLAGS, headless=True)
        page = browser.new_page(viewport={"width": 1200, "height": 800})
        errors: list[str] = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(server_url)

        def settle() -> None:
            page.wait_for_function("window.fxray.state.frames >= 1 && window.fxray.idle()", timeout=15000)

        def shown() -> tuple[np.ndarray, dict]:
            """The canvas and the page's parameters; the canvas must be the model's render of them."""
            settle()
            params = page.evaluate("window.fxray.state.lastParams")
            px = np.array(page.evaluate("window.fxray.pixels()"), dtype=np.uint8)
            w, h = params["image"]["width"], params["image"]["height"]
            got = px.reshape(h, w, 4)
            want = fixed.render_scene(scene.parse(params)).rgb
            assert (got[..., 3] == 255).all() and np.array_equal(got[..., :3], want)
            return got[..., :3], params

        img0, p0 = shown()
        assert p0["image"]["width"] == W and page.text_content("#s-backend") == "model"

        page.click("#frame")
        page.keyboard.down("ArrowRight")
        page.wait_for_timeout(300)
        page.keyboard.up("ArrowRight")
        img1, p1 = shown()
        assert p1["camera"]["yaw"] > p0["camera"]["yaw"] + 5 and not np.array_equal(img1, img0)

        page.keyboard.down("w")
        page.wait_for_timeout(300)
        page.keyboard.up("w")
        img2, p2 = shown()
        assert p2["camera"]["z"] > p1["camera"]["z"] + 0.2 and not np.array_equal(img2, img1)

        box = page.locator("#frame").bounding_box()
        assert box is not None
        cx, cy = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
        page.mouse.move(cx, cy)
        page.mouse.down()
        page.mouse.move(cx - 60, cy + 40, steps=6)
        page.mouse.up()
        img3, p3 = shown()
        assert p3["camera"]["yaw"] == pytest.approx(p2["camera"]["yaw"] - 18, abs=1e-6)
        assert p3["camera"]["pitch"] == pytest.approx(max(-80, p2["camera"]["pitch"] - 12), abs=1e-6)
        assert not np.array_equal(img3, img2)

        page.fill('[data-path="sphere[0].radius"]', "0.5")
        page.press('[data-path="sphere[0].radius"]', "Enter")
        page.locator("#frame").click()
        img4, p4 = shown()
        assert p4["sphere"][0]["radius"] == 0.5

        page.fill('[data-path="sphere[0].radius"]', "100")
        page.press('[data-path="sphere[0].radius"]', "Enter")
        page.wait_for_function("document.querySelector('#error').textContent.includes('sphere[0].radius')")
        page.locator("#frame").click()
        page.keyboard.down("ArrowLeft")
        page.wait_for_timeout(200)
        page.keyboard.up("ArrowLeft")
        img5, p5 = shown()   # the connection stayed open and the bad value was dropped
        assert page.input_value('[data-path="sphere[0].radius"]') == "0.5"
        assert p5["sphere"][0]["radius"] == 0.5 and p5["camera"]["yaw"] < p4["camera"]["yaw"]

        with page.expect_download() as dl:  # "save PNG" saves the frame as drawn
            page.click("#save")
        saved = tmp_path / "saved.png"
        dl.value.save_as(saved)
        assert np.array_equal(image.load_png(saved), img5)

        out = ROOT / "build" / "serve"
        out.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(tmp_path / "browser.png"))
        shutil.copy(tmp_path / "browser.png", out / "browser.png")
        assert not errors, errors
        browser.close()
