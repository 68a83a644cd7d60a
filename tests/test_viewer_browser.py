"""The viewer in a real browser (issue 13): Debian's headless Chromium opens the live viewer
of case 4, base A, seam 1.2 and its exported page, takes screenshots and checks that they
are not blank, that the upper arm's colour (link2, yellow) is where a pinhole camera at the
page's camera puts the arm's collision shapes, and that moving the slider changes the
picture. WebGL runs in software (SwiftShader): each page takes a while to draw, and every
wait is bounded."""

from __future__ import annotations

import socket
import subprocess
import sys
import time

import browser
import numpy as np
import pytest
import viewer_runs as vr
import weldcpp
from viser_recording import decode, node_messages
from weldcpp.viewer.colours import link_colour

ARM = "link2"
WINDOW_PX = 15  # half the side of the square around the projected point that must show the arm
SHARE = 0.15  # of that square's pixels at least


def arm_centre_in_link() -> np.ndarray:
    """The middle of link2's collision shapes' origins (in the link frame), homogeneous."""
    shapes = weldcpp.robots.load(vr.ROBOT).collision_geometry[ARM]
    return np.append(np.mean([np.asarray(s["origin"])[:3, 3] for s in shapes], axis=0), 1.0)


def canvas_rect(driver) -> tuple[float, float, float, float]:
    return tuple(driver.execute_script(
        "const r = document.querySelector('canvas').getBoundingClientRect(); return [r.left, r.top, r.width, r.height]"))


def arm_share(img, driver, T_link, eye, target, up) -> tuple[float, tuple[int, int]]:
    """The share of arm-coloured pixels around where link2's centre projects."""
    left, top, w, h = canvas_rect(driver)
    u, v = browser.project((T_link @ arm_centre_in_link())[:3], eye, target, up, np.radians(75.0), w, h)[0]
    u, v = round(left + u), round(top + v)
    assert 0 <= u < img.shape[1] and 0 <= v < img.shape[0], f"the arm projects off the picture at {(u, v)}"
    win = img[max(v - WINDOW_PX, 0):v + WINDOW_PX + 1, max(u - WINDOW_PX, 0):u + WINDOW_PX + 1]
    return float(browser.hue_mask(win, link_colour(ARM)).mean()), (u, v)


def wait_for_arm(driver, timeout_s=180.0) -> np.ndarray:
    """Screenshots until the arm's colour is drawn somewhere (bounded), then one that no
    longer changes."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        img = browser.screenshot(driver)
        if not browser.blank(img) and browser.hue_mask(img, link_colour(ARM)).sum() > 200:
            return settled(driver)
        time.sleep(3)
    pytest.fail("the page drew no robot within the time allowed")


def settled(driver, timeout_s=90.0) -> np.ndarray:
    end, last = time.monotonic() + timeout_s, None
    while time.monotonic() < end:
        time.sleep(2)
        img = browser.screenshot(driver)
        if last is not None and np.abs(img.astype(int) - last).mean() < 0.5:
            return img
        last = img.astype(int)
    return last.astype(np.uint8)


@pytest.fixture(scope="module")
def driver():
    d = browser.chromium()
    yield d
    d.quit()


# --- the exported page ----------------------------------------------------------------------

def recorded_pose(messages, node: str, t: float) -> np.ndarray:
    """The node's world pose at playback time t: its last position and orientation at or
    before t (the recording's own data)."""
    from scipy.spatial.transform import Rotation

    pos = [m["position"] for tm, m in node_messages(messages, node, "SetPositionMessage") if tm <= t + 1e-9]
    rot = [m["wxyz"] for tm, m in node_messages(messages, node, "SetOrientationMessage") if tm <= t + 1e-9]
    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat(np.roll(np.asarray(rot[-1], float), -1)).as_matrix()
    T[:3, 3] = pos[-1] if pos else node_messages(messages, node, "FrameMessage")[0][1]["props"].get("position", 0)
    return T


def shown_time(driver) -> str:
    """The playback time the page shows (its number input)."""
    from selenium.webdriver.common.by import By

    return driver.find_element(By.CSS_SELECTOR, "input.mantine-NumberInput-input").get_attribute("value")


def seek(driver, fraction: float, timeout_s: float = 120.0) -> tuple[float, np.ndarray]:
    """Click the playback bar at ``fraction`` of its length (viser pauses there); then, once
    the time shown and the picture have both stopped changing (a software renderer on a
    loaded machine lags behind the click), that time and the picture."""
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By

    bar = driver.find_element(By.CSS_SELECTOR, ".mantine-Slider-root")
    ActionChains(driver).move_to_element_with_offset(bar, int((fraction - 0.5) * bar.size["width"]), 0).click().perform()
    end, last = time.monotonic() + timeout_s, None
    while time.monotonic() < end:
        before = shown_time(driver)
        time.sleep(2)
        img = browser.screenshot(driver)
        if shown_time(driver) == before and last is not None and np.abs(img.astype(int) - last).mean() < 0.5:
            return float(before), img
        last = img.astype(int)
    pytest.fail("the page did not settle after the seek")


def wait_for_element(driver, css: str, timeout_s: float = 120.0) -> None:
    """Polls until the page has an element matching ``css`` (bounded)."""
    from selenium.webdriver.common.by import By

    end = time.monotonic() + timeout_s
    while not driver.find_elements(By.CSS_SELECTOR, css):
        if time.monotonic() > end:
            pytest.fail(f"the page shows no {css} within the time allowed")
        time.sleep(0.5)


def test_exported_page(driver, tmp_path):
    page = tmp_path / "case4.html"
    text = vr.export(page)
    _, messages = decode(text)
    camera = {m["type"]: m for _, m in messages if m["type"].startswith("SetCamera")}
    eye, target = camera["SetCameraPositionMessage"]["position"], camera["SetCameraLookAtMessage"]["look_at"]
    up = camera["SetCameraUpDirectionMessage"]["position"]
    driver.get(page.as_uri())
    # The recording plays as soon as the page has read it, and a playing picture never stands
    # still: waiting for the robot and then for a still picture before the first seek always
    # ran out its 90 s (each screenshot of a software-drawn page taking seconds). The first
    # seek pauses the playback; the robot is then looked for in the still page, at the time
    # that seek reads.
    wait_for_element(driver, ".mantine-Slider-root")
    shots = []
    for fraction in (0.05, 0.95):
        t, img = seek(driver, fraction)
        if not shots:
            img = wait_for_arm(driver)
            assert float(shown_time(driver)) == t, "the playback moved after the seek"
        assert not browser.blank(img)
        share, where = arm_share(img, driver, recorded_pose(messages, f"/robot/{ARM}", t), eye, target, up)
        assert share >= SHARE, f"at t = {t} s the arm's colour covers {share:.0%} around {where}"
        shots.append(img)
    changed = np.abs(shots[0].astype(int) - shots[1].astype(int)).max(axis=2) > 30
    assert changed.mean() > 0.002, "moving the playback slider did not change the picture"
    assert not [e for e in browser.console_errors(driver) if "favicon" not in e]


# --- the live viewer --------------------------------------------------------------------------

@pytest.fixture(scope="module")
def live():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    proc = subprocess.Popen([sys.executable, "-m", "weldcpp.cli", "view", vr.CASE, *vr.RUN, "--port", str(port)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line, end = "", time.monotonic() + 120
    while time.monotonic() < end and "Ctrl+C stops" not in line:
        line = proc.stdout.readline() or (time.sleep(0.2) or "")
        if proc.poll() is not None:
            pytest.fail(f"weldcpp view stopped: {proc.stderr.read()}")
    yield f"http://127.0.0.1:{port}/"
    proc.terminate()
    proc.wait(timeout=30)


def test_live_viewer(driver, live):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys
    from weldcpp.viewer.camera import camera_view
    from weldcpp.viewer.run import build_run

    run = build_run(vr.CASE, vr.ROBOT, vr.BASE, vr.SEAM, vr.CAMERA)
    eye, target = camera_view(run)  # the camera the viewer gives a new browser (initial_camera)
    robot = weldcpp.robots.load(vr.ROBOT)
    q = run.posture.q
    driver.get(live)
    first = wait_for_arm(driver)
    T0 = robot.link_poses(q[0], run.base_pose)[ARM]
    share, where = arm_share(first, driver, T0, eye, target, (0, 0, 1))
    assert share >= SHARE, f"at sample 1 the arm's colour covers {share:.0%} around {where}"
    # The sample slider, moved with the keyboard to its end: the robot moves to the last sample.
    # (Focused, not clicked: a click on the thumb would also set the value where it lands.)
    thumb = next(e for e in driver.find_elements(By.CSS_SELECTOR, "[role=slider]") if e.is_displayed())
    driver.execute_script("arguments[0].focus()", thumb)
    thumb.send_keys(Keys.END)
    readout = f"sample {run.samples} / {run.samples}"
    end = time.monotonic() + 90
    while time.monotonic() < end and readout not in driver.find_element(By.TAG_NAME, "body").text:
        time.sleep(1)
    last = settled(driver)
    assert readout in driver.find_element(By.TAG_NAME, "body").text, "the readout did not follow the slider"
    assert not browser.blank(last)
    changed = np.abs(first.astype(int) - last.astype(int)).max(axis=2) > 30
    assert changed.mean() > 0.002, "moving the sample slider did not change the picture"
    i = run.samples - 1
    if np.isfinite(q[i]).all():
        share, where = arm_share(last, driver, robot.link_poses(q[i], run.base_pose)[ARM], eye, target, (0, 0, 1))
        assert share >= SHARE, f"at the last sample the arm's colour covers {share:.0%} around {where}"
