"""The viewer in a real browser: headless Chromium driven over the DevTools protocol (websockets).

Checks: the page draws the robot (non-background pixels where its base projects), setting q from
Python and moving a joint slider with the keyboard change the picture, a taught program plays to
its end, the collision display turns the links an obstacle hits red (and clears when it moves
away), and the static HTML export renders offline (no network: the page is opened from a file
with every network request blocked). Skips with a message where Chromium is not installed.
"""

from __future__ import annotations

import asyncio
import base64
import io
import json
import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser") or "/usr/bin/chromium"
pytestmark = pytest.mark.skipif(not Path(CHROMIUM).exists(),
                                reason="Chromium is not installed (apt-get install chromium; .ci/run does it)")
websockets = pytest.importorskip("websockets", reason="the browser tests need the websockets package")
import viser  # noqa: E402 - a default dependency

import robodyn as rd  # noqa: E402
from robodyn.viewer import Viewer  # noqa: E402

HIDE_RENDERER_INFO = """
for (const C of [window.WebGLRenderingContext, window.WebGL2RenderingContext]) {
  if (!C) continue;
  const get = C.prototype.getExtension;
  C.prototype.getExtension = function (name) {
    return name === "WEBGL_debug_renderer_info" ? null : get.call(this, name);
  };
}
"""
SHOTS = Path(os.environ.get("ROBODYN_SCREENSHOTS", tempfile.gettempdir())) / "robodyn-viewer-shots"
W, H = 800, 560


class Browser:
    """One headless Chromium with one page, driven synchronously over CDP."""

    def __init__(self):
        self.profile = tempfile.mkdtemp(prefix="robodyn-chromium-")
        args = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                "--disable-background-networking", "--disable-component-update", "--disable-sync",
                "--enable-unsafe-swiftshader", "--use-angle=swiftshader", f"--user-data-dir={self.profile}",
                f"--window-size={W},{H}", "--remote-debugging-port=0", "about:blank"]
        self.proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        self.loop = asyncio.new_event_loop()
        self._id = 0
        ws = self._devtools_url()
        self.ws = self.run(websockets.connect(self._page_ws(ws), max_size=2 ** 28))
        self.call("Page.enable")
        self.call("Runtime.enable")
        # viser shows "Software WebGL rendering detected" when WEBGL_debug_renderer_info names a
        # software renderer (headless Chromium's SwiftShader); without the extension it skips
        # the check, so screenshots show the viewer alone
        self.call("Page.addScriptToEvaluateOnNewDocument", {"source": HIDE_RENDERER_INFO})

    def _devtools_url(self) -> str:
        deadline = time.time() + 30
        while time.time() < deadline:
            line = self.proc.stderr.readline()
            if "DevTools listening on" in line:
                return line.split("DevTools listening on", 1)[1].strip()
            if self.proc.poll() is not None:
                break
        raise RuntimeError("Chromium did not start (no DevTools address)")

    def _page_ws(self, browser_ws: str) -> str:
        import urllib.request

        port = browser_ws.split(":")[2].split("/")[0]
        for _ in range(50):
            pages = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json"))
            pages = [p for p in pages if p.get("type") == "page"]
            if pages:
                return pages[0]["webSocketDebuggerUrl"]
            time.sleep(0.1)
        raise RuntimeError("Chromium has no page")

    def run(self, coro, timeout=60):
        return self.loop.run_until_complete(asyncio.wait_for(coro, timeout))

    async def _call(self, method, params):
        self._id += 1
        my = self._id
        await self.ws.send(json.dumps({"id": my, "method": method, "params": params or {}}))
        while True:
            msg = json.loads(await self.ws.recv())
            if msg.get("id") == my:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})

    def call(self, method, params=None, timeout=60):
        return self.run(self._call(method, params), timeout)

    def eval(self, expr):
        r = self.call("Runtime.evaluate", {"expression": expr, "returnByValue": True, "awaitPromise": True})
        return r.get("result", {}).get("value")

    def goto(self, url):
        self.call("Emulation.setDeviceMetricsOverride", {"width": W, "height": H, "deviceScaleFactor": 1,
                                                          "mobile": False})
        self.call("Page.navigate", {"url": url})

    def screenshot(self, path=None) -> np.ndarray:
        data = base64.b64decode(self.call("Page.captureScreenshot", {"format": "png"})["data"])
        if path is not None:
            Path(path).parent.mkdir(parents=True, exist_ok=True)
            Path(path).write_bytes(data)
        import matplotlib.image as mpimg

        return (mpimg.imread(io.BytesIO(data), format="png")[..., :3] * 255).astype(np.int16)

    def wait_for(self, expr, timeout=40.0):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if self.eval(expr):
                return True
            time.sleep(0.25)
        return False

    def key(self, key, code, keycode):
        for kind in ("keyDown", "keyUp"):
            self.call("Input.dispatchKeyEvent", {"type": kind, "key": key, "code": code,
                                                 "windowsVirtualKeyCode": keycode})

    def close(self):
        try:
            self.run(self.ws.close(), timeout=5)
        except Exception:
            pass
        self.proc.terminate()
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
        self.loop.close()
        shutil.rmtree(self.profile, ignore_errors=True)


@pytest.fixture(scope="module")
def browser():
    b = Browser()
    yield b
    b.close()


@pytest.fixture(scope="module")
def viewer():
    robot = rd.models.puma560()
    v = Viewer(robot, robot.qn, port=8731)
    yield v
    v.close()


def _canvas_ready(b):
    # the three.js canvas exists and has been drawn at full size
    return b.wait_for("[...document.querySelectorAll('canvas')].some(c => c.width > 300)")


def _settled(b, path, wait=1.0, timeout=30.0):
    """A screenshot once the picture stops changing (the client fades the scene in)."""
    time.sleep(wait)
    prev = b.screenshot()
    deadline = time.time() + timeout
    img = prev
    while time.time() < deadline:
        time.sleep(0.5)
        img = b.screenshot()
        if _changed(prev, img) < 0.0005:
            break
        prev = img
    if path is not None:
        _save(img, path)
    return img


def _save(img, path):
    import matplotlib.image as mpimg

    Path(path).parent.mkdir(parents=True, exist_ok=True)
    mpimg.imsave(str(path), np.clip(img, 0, 255).astype(np.uint8))


def _wait_drawn(b, box, path, need, timeout=90.0, settle=30.0):
    """Wait for the scene: until the robot's pixels show in ``box``, then for the picture to settle."""
    deadline = time.time() + timeout
    frac = 0.0
    while time.time() < deadline:
        frac = _non_background(b.screenshot(), box)
        if frac > need:
            break
        time.sleep(0.5)
    img = _settled(b, path, wait=0.2, timeout=settle)
    return img, _non_background(img, box)


def _changed(a, b) -> float:
    return float((np.abs(a - b).sum(axis=2) > 30).mean())


def _non_background(img, box):
    """Fraction of robot pixels in box (rows r0:r1, cols c0:c1): coloured ones (the links are
    blue, the joints orange), unlike the white background and the grey grid."""
    r0, r1, c0, c1 = box
    patch = img[r0:r1, c0:c1]
    return float(((patch.max(axis=2) - patch.min(axis=2)) > 50).mean())


def test_viewer_draws_robot_and_follows_q(browser, viewer):
    browser.goto(viewer.url)
    assert _canvas_ready(browser), "the viewer page has no WebGL canvas"
    deadline = time.time() + 30
    while not viewer.server.get_clients() and time.time() < deadline:
        time.sleep(0.2)
    assert viewer.server.get_clients(), "the page did not connect to the viewer's websocket"
    # the robot stands at the scene centre: the camera looks at the base, so the base and arm
    # project into the middle of the canvas (the GUI panel is docked on the right)
    box = (int(0.25 * H), int(0.85 * H), int(0.05 * W), int(0.58 * W))  # canvas only, not the panel
    img0, frac = _wait_drawn(browser, box, SHOTS / "puma_qn.png", 0.02)
    assert frac > 0.02, f"almost nothing drawn where the robot should be ({frac:.3f} of the pixels)"
    # and nothing coloured far from it (the lower left of the canvas holds only the grid)
    empty = _non_background(img0, (int(0.8 * H), int(0.95 * H), int(0.08 * W), int(0.2 * W)))
    assert empty < 0.005, f"coloured pixels where no robot is ({empty:.3f}): the measure is not specific"
    # setting q from Python moves the arm on the page
    viewer.q = viewer.robot.qr
    img1 = _settled(browser, SHOTS / "puma_qr.png")
    assert _changed(img0, img1) > 0.01, "setting q from Python did not change the picture"
    viewer.q = viewer.robot.qn


def test_no_software_rendering_notice(browser, viewer):
    """The page (the docs' screenshots) carries no "Software WebGL rendering detected" notice."""
    browser.goto(viewer.url)
    assert _canvas_ready(browser)
    assert _until(lambda: "Joints" in (browser.eval("document.body.innerText") or ""), 20)
    time.sleep(1.0)  # the notice would show as soon as the client mounts
    text = browser.eval("document.body.innerText")
    assert "Software WebGL rendering detected" not in text and "WebGL unavailable" not in text
    # the canvas still draws with WebGL
    assert browser.eval("!!document.createElement('canvas').getContext('webgl2')")


def test_slider_moves_the_robot(browser, viewer):
    viewer.q = viewer.robot.qn
    img0 = _settled(browser, None)
    q_before = viewer.q
    # focus joint 1's slider thumb and step it with the keyboard
    assert browser.eval("(() => { const s = document.querySelectorAll('[role=slider]');"
                        " if (!s.length) return false; s[0].focus(); return true; })()"), "no joint slider on the page"
    for _ in range(5):
        browser.key("ArrowRight", "ArrowRight", 39)
    browser.key("End", "End", 35)  # to the upper limit
    q_max = viewer.robot.qlim[1, 0]
    deadline = time.time() + 10
    while time.time() < deadline and abs(viewer.q[0] - q_max) > 1e-6:
        time.sleep(0.1)
    dq = viewer.q - q_before
    assert viewer.q[0] == pytest.approx(q_max, abs=1e-6) and np.allclose(dq[1:], 0.0), \
        f"the slider did not move joint 1 (alone) to its upper limit {q_max}: dq = {dq}"
    img1 = _settled(browser, SHOTS / "puma_slider.png")
    assert _changed(img0, img1) > 0.005, "moving the slider did not change the picture"


def _click(b, label):
    js = ("(() => { const b = [...document.querySelectorAll('button')].find(x => x.innerText.trim() === %s);"
          " if (!b) return false; b.scrollIntoView(); b.click(); return true; })()" % json.dumps(label))
    assert b.eval(js), f"no button {label!r} on the page"


def _until(cond, timeout=20.0):
    deadline = time.time() + timeout
    while time.time() < deadline and not cond():
        time.sleep(0.1)
    return cond()


def test_taught_program_plays_to_its_end(browser, viewer):
    r = viewer.robot
    viewer.load_program(rd.viewer.Program(r.name))
    q1 = np.array([0.6, 0.3, -0.4, 0.2, 0.5, 0.0])
    q2 = q1 - [0.4, 0.0, 0.0, 0.0, 0.0, 0.0]
    # teach with the page's buttons: pose the arm, press "Record waypoint"
    for k, (q, how) in enumerate([(r.qz, "ptp"), (q1, "ptp"), (q2, "line")]):
        viewer.q = q
        viewer.gui_motion.value = how
        _click(browser, "Record waypoint")
        assert _until(lambda: len(viewer.program) == k + 1), f"waypoint {k + 1} was not recorded"
        assert np.allclose(viewer.program.waypoints[k].q, q) and viewer.program.waypoints[k].motion == how
    assert _until(lambda: "P3" in browser.eval("document.body.innerText"), 10), "the waypoint list on the page lacks P3"
    viewer.gui_speed.value = 2.0
    _click(browser, "Play program")
    assert _until(lambda: viewer.player is not None, 10), "Play program did not start the playback"
    assert viewer.wait(timeout=60), "the program did not play to its end"
    assert np.allclose(viewer.q, q2, atol=1e-6), f"playback ended at {viewer.q}, expected the last waypoint {q2}"
    assert viewer.player.time == pytest.approx(viewer.player.duration)
    assert _until(lambda: "playback: finished" in browser.eval("document.body.innerText"), 10), \
        "the page does not report the end of the playback"
    scene = np.s_[:, : int(0.58 * W)]  # the canvas left of the GUI panel
    # the client may still be fading overlays in: compare settled pictures, a few tries apart
    for attempt in range(4):
        img = _settled(browser, SHOTS / "puma_program_end.png", wait=1.0 + attempt)
        viewer.q = q2
        same = _settled(browser, None, wait=1.0 + attempt)
        diff = _changed(img[scene], same[scene])
        if diff < 0.01:
            break
    assert diff < 0.01, f"the picture at the end of the playback is not the last waypoint's ({diff:.3f} of the pixels differ)"


def test_static_export_opens_offline(browser, viewer, tmp_path):
    r = viewer.robot
    viewer.q = r.qn
    path = viewer.to_html(tmp_path / "puma.html", animation=rd.trajectory.quintic(r.qn, r.qr, 1.0, t=20))
    assert path.stat().st_size > 500_000
    text = path.read_text()
    assert "http://" not in text.replace("http://www.w3.org", "") and "https://" not in text
    # block every network request, then open the file
    browser.call("Network.enable")
    browser.call("Network.setBlockedURLs", {"urls": ["http://*", "https://*", "ws://*", "wss://*"]})
    try:
        browser.goto(path.as_uri())
        assert _canvas_ready(browser), "the exported page has no canvas"
        box = (int(0.2 * H), int(0.85 * H), int(0.1 * W), int(0.9 * W))
        img, frac = _wait_drawn(browser, box, SHOTS / "puma_export.png", 0.01, settle=2.0)  # it plays
        assert frac > 0.01, f"the exported page draws almost nothing ({frac:.3f})"
    finally:
        browser.call("Network.setBlockedURLs", {"urls": []})


def _red(img, box):
    """Fraction of red pixels in box: links and collision shapes in collision, and obstacles hit"""
    r0, r1, c0, c1 = box
    p = img[r0:r1, c0:c1]
    return float(((p[..., 0] > 150) & (p[..., 0] - p[..., 1] > 90) & (p[..., 0] - p[..., 2] > 90)).mean())


def _green(img, box):
    """Fraction of the collision shapes' green (semi-transparent over the meshes and the white)"""
    r0, r1, c0, c1 = box
    p = img[r0:r1, c0:c1]
    return float(((p[..., 1] - p[..., 0] > 25) & (p[..., 1] - p[..., 2] > 15)).mean())


def _wait_green(b, box, path, need, timeout=90.0):
    deadline = time.time() + timeout
    while time.time() < deadline and _green(b.screenshot(), box) <= need:
        time.sleep(0.5)
    return _settled(b, path, wait=0.2)


def test_collision_display(browser):
    """The Collision panel on example-robot-data's Panda (spheres and cylinders): the shapes
    drawn, an obstacle on the elbow turns the links it hits red and the closest pair is labelled
    in mm; dragged away, the red goes."""
    import sys

    d = next(p / "cmeel.prefix/share/example-robot-data/robots/panda_description" for p in map(Path, sys.path)
             if (p / "cmeel.prefix/share/example-robot-data").is_dir())
    robot = rd.Robot.from_urdf(d / "urdf/panda_collision.urdf", srdf=d / "srdf/panda.srdf", tip_link="panda_hand")
    q = np.array([0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.785])
    # links drawn as cylinders (not the URDF's DAE meshes): software WebGL draws them fast, and
    # the link segments turn red too
    with Viewer(robot, q, port=8732, meshes=False) as v:
        v.scene.set_axes_visible(False)  # the joint axes are red arrows: keep red for collisions
        v.show_collision(True)
        browser.goto(v.url)
        assert _canvas_ready(browser)
        box = (int(0.1 * H), int(0.9 * H), int(0.02 * W), int(0.6 * W))
        img0 = _wait_green(browser, box, SHOTS / "panda_collision_shapes.png", 0.02)
        green = _green(img0, box)
        assert green > 0.02, f"the collision shapes are not drawn ({green:.3f} of the pixels green)"
        red0 = _red(img0, box)  # the tool frame's x axis is red: the baseline
        assert red0 < 0.005, f"red pixels before anything collides ({red0:.4f})"
        elbow = robot.fk_all(q)[4][:3, 3]
        name = v.add_obstacle("sphere", 160, elbow + [0.05, 0.0, 0.0])
        st = v.collision_state
        assert st.distance < 0 and st.hits
        img1 = _settled(browser, SHOTS / "panda_collision_hit.png")
        red = _red(img1, box) - red0
        assert red > 0.003, f"links in collision are not red on the page ({red:.4f} of the pixels)"
        # the Collision panel names the closest pair and the pairs in collision
        assert _until(lambda: st.label in (browser.eval("document.body.innerText") or ""), 10), \
            f"the closest pair {st.label!r} is not in the Collision panel"
        assert "in collision" in browser.eval("document.body.innerText")
        v.move_obstacle(name, elbow + [0.0, 0.45, 0.3])
        assert v.collision_state.distance > 0
        img2 = _settled(browser, SHOTS / "panda_collision_clear.png")
        assert _red(img2, box) - red0 < 0.2 * red, "the red stays after the obstacle is dragged away"
        label = v.collision_state.label
        assert _until(lambda: label in (browser.eval("document.body.innerText") or ""), 10)
