"""Headless Chromium for the viewer's tests: Debian's chromium and chromium-driver (scripts/
setup.sh --test installs them), driven by selenium with the browser's console log. Tests that need
it skip with a clear message when no browser is installed."""

from __future__ import annotations

import base64
import io
import shutil

import numpy as np
import pytest

CHROMIUM = next((p for p in (shutil.which("chromium"), "/usr/bin/chromium") if p and shutil.which(p)), None)
DRIVER = shutil.which("chromedriver")
WIDTH, HEIGHT = 1024, 680


def chromium(width: int = WIDTH, height: int = HEIGHT):
    """A headless Chromium (selenium WebDriver) with a ``width`` x ``height`` viewport."""
    if not (CHROMIUM and DRIVER):
        pytest.skip("no headless browser: install Debian's chromium and chromium-driver (scripts/setup.sh --test does)")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for a in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--use-gl=angle", "--use-angle=swiftshader",
              "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist", f"--window-size={width},{height}",
              "--force-device-scale-factor=1", "--hide-scrollbars"):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(DRIVER), options=opts)
    driver.set_page_load_timeout(60)
    # The viewport, not the window, is WIDTH x HEIGHT (headless windows have no chrome, but be sure).
    driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                           {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False})
    return driver


def screenshot(driver) -> np.ndarray:
    """The viewport as an (H, W, 3) uint8 array, through the DevTools protocol (chromedriver's
    own screenshot gives up after 10 s, which a renderer drawing WebGL in software on a
    loaded machine can miss)."""
    from PIL import Image

    png = base64.b64decode(driver.execute_cdp_cmd("Page.captureScreenshot", {"format": "png"})["data"])
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


def blank(img: np.ndarray) -> bool:
    """One flat colour (or nearly): nothing was drawn."""
    return float(img.reshape(-1, 3).std(axis=0).max()) < 3.0 or len(np.unique(img.reshape(-1, 3), axis=0)) < 20


def hue_mask(img: np.ndarray, rgb, hue_tol_deg: float = 12.0, min_sat: float = 0.45, min_val: float = 0.25):
    """True where a pixel has the hue of ``rgb`` (lit or shaded: value and saturation vary)."""
    import matplotlib.colors as mc

    hsv = mc.rgb_to_hsv(img.astype(float) / 255.0)
    h0 = mc.rgb_to_hsv(np.asarray(rgb, float) / 255.0)[0]
    dh = np.abs(hsv[..., 0] - h0)
    dh = np.minimum(dh, 1.0 - dh) * 360.0
    return (dh < hue_tol_deg) & (hsv[..., 1] > min_sat) & (hsv[..., 2] > min_val)


def project(points: np.ndarray, eye, target, up, fov_y_rad: float, width: int, height: int) -> np.ndarray:
    """Pixel coordinates (u right, v down) of world points seen by a pinhole camera at
    ``eye`` looking at ``target`` (three.js PerspectiveCamera.lookAt: vertical field of view,
    the up vector kept in the vertical plane): the oracle for where a body must appear."""
    eye, target, up = (np.asarray(v, float) for v in (eye, target, up))
    back = eye - target
    back /= np.linalg.norm(back)
    right = np.cross(up, back)
    right /= np.linalg.norm(right)
    cam_up = np.cross(back, right)
    p = np.atleast_2d(points) - eye
    x, y, z = p @ right, p @ cam_up, p @ -back
    f = (height / 2) / np.tan(fov_y_rad / 2)
    return np.stack([width / 2 + f * x / z, height / 2 - f * y / z], axis=1)


def console_errors(driver) -> list[str]:
    return [e["message"] for e in driver.get_log("browser") if e["level"] == "SEVERE"]
