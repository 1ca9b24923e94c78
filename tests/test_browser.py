"""End-to-end tests of ``ftws-gui`` in a real headless Chromium (see notes/BROWSER.md).

One server and one page serve every test in this module; each test starts from
the Fig. 1 preset. Pictures are checked on screenshot pixels, not on the DOM.
Set ``FTWS_UPDATE_DOCS=1`` to also rewrite ``docs/gui.png``, ``docs/inspector.png``,
``docs/gui_tolerance_map.png`` and ``docs/gui_task.png``.
"""

from __future__ import annotations

import io
import json
import os
import socket
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
import shapely.geometry
from PIL import Image
from scipy import ndimage

from ftws import gui as gs
from ftws.palette import tolerance_colors

CHROMIUM = Path("/usr/bin/chromium")
FLAGS = [
    "--no-sandbox",
    "--headless",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-dev-shm-usage",
]
VIEWPORT = {"width": 1400, "height": 900}
DOCS_VIEWPORT = {"width": 1800, "height": 1300}
DOCS_PNG = Path(__file__).resolve().parents[1] / "docs" / "gui.png"
INSPECTOR_PNG = DOCS_PNG.with_name("inspector.png")
TOLERANCE_MAP_PNG = DOCS_PNG.with_name("gui_tolerance_map.png")
TASK_PNG = DOCS_PNG.with_name("gui_task.png")
FIG1_SHARE = "WF = 9.1 % of W0"
_BASELINE: dict[str, np.ndarray] = {}  # the Fig. 1 picture right after loading

# Rendered colours. The app lights the plane with one ambient light, so fills keep
# their sRGB colour: WF is opaque #D55E00; a pixel in W0 only is #0072B2 at 15 %
# over white. Measured in Chromium's SwiftShader: WF (220, 103, 13) and W0-only
# (217, 235, 245), hence the tolerances (max channel difference).
WF_RGB, WF_TOL = (213, 94, 0), 30
W0_ONLY_RGB, W0_ONLY_TOL = (217, 234, 243), 8


def _require_browser() -> None:
    """Skip without Chromium or Playwright, except under CI=true, where that fails."""
    problem = None
    if not CHROMIUM.exists():
        problem = f"{CHROMIUM} is missing"
    else:
        try:
            import playwright.sync_api  # noqa: F401
        except ImportError:
            problem = "the playwright package is missing"
    if problem is None:
        return
    if os.environ.get("CI") == "true":
        pytest.fail(f"browser tests must run under CI: {problem}")
    pytest.skip(problem)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _gui_command() -> list[str]:
    script = Path(sys.executable).with_name("ftws-gui")
    return [str(script)] if script.exists() else [sys.executable, "-m", "ftws.app"]


@pytest.fixture(scope="module")
def server_url(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    _require_browser()
    port = _free_port()
    log_path = tmp_path_factory.mktemp("server") / "ftws-gui.log"
    with log_path.open("w") as log:
        proc = subprocess.Popen(
            [*_gui_command(), "--host", "127.0.0.1", "--port", str(port)],
            stdout=log,
            stderr=subprocess.STDOUT,
        )
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 30.0
        while url not in log_path.read_text():
            if proc.poll() is not None or time.monotonic() > deadline:
                pytest.fail(f"ftws-gui did not start:\n{log_path.read_text()}")
            time.sleep(0.1)
        yield url
    finally:
        proc.terminate()
        try:
            proc.wait(10.0)
        except subprocess.TimeoutExpired:
            proc.kill()
        text = log_path.read_text()
        assert "Traceback" not in text, text


@pytest.fixture(scope="module")
def page(server_url: str, tmp_path_factory: pytest.TempPathFactory):
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        context = pw.chromium.launch_persistent_context(
            str(tmp_path_factory.mktemp("chromium-profile")),
            executable_path=str(CHROMIUM),
            args=FLAGS,
            headless=True,
            viewport=VIEWPORT,
            accept_downloads=True,
        )
        page = context.pages[0] if context.pages else context.new_page()
        _open(page, server_url)
        _BASELINE["fig1"] = _canvas_shot(page)
        yield page
        context.close()


# -- helpers ----------------------------------------------------------------------------------


def _open(page, url: str) -> None:
    """Load the app, wait for the Fig. 1 picture, close the software-WebGL notice."""
    page.goto(url)
    page.get_by_text(FIG1_SHARE).wait_for(timeout=30_000)
    _wait_for_picture(page, lambda img: _count(img, WF_RGB, WF_TOL) > 2000)
    close = page.locator(".mantine-Notification-root .mantine-CloseButton-root")
    if close.count():
        close.first.click()
        page.wait_for_timeout(500)
    page.wait_for_timeout(1000)  # let the fade-in finish


def _canvas_shot(page) -> np.ndarray:
    box = page.locator("canvas").first.bounding_box()
    png = page.screenshot(clip=box)
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)


def _near(img: np.ndarray, rgb: tuple[int, int, int], tol: int) -> np.ndarray:
    return np.abs(img - np.asarray(rgb)).max(axis=-1) <= tol


def _count(img: np.ndarray, rgb: tuple[int, int, int], tol: int) -> int:
    return int(_near(img, rgb, tol).sum())


def _wait_for_picture(page, ok, timeout: float = 20.0) -> np.ndarray:
    deadline = time.monotonic() + timeout
    while True:
        img = _canvas_shot(page)
        if ok(img):
            return img
        if time.monotonic() > deadline:
            failed = Path(os.environ.get("TMPDIR", "/tmp")) / "ftws-browser-failure.png"
            Image.fromarray(img.astype(np.uint8)).save(failed)
            pytest.fail(f"the picture did not reach the expected state (last frame: {failed})")
        page.wait_for_timeout(200)


def _readout(page) -> str:
    return page.locator("table").first.locator("xpath=ancestor::div[1]").inner_text()


def _wait_for_text(page, text: str, timeout_ms: float = 20_000) -> None:
    page.get_by_text(text, exact=False).first.wait_for(timeout=timeout_ms)


def _row(page, label: str):
    return page.locator(
        f'xpath=//label[normalize-space()="{label}"]'
        '/ancestor::div[contains(@class,"mantine-Flex-root")][1]'
    )


def _drag(page, start: tuple[float, float], end: tuple[float, float], steps: int = 6) -> None:
    """Press, move in ``steps`` steps (each a slider event), release."""
    page.mouse.move(*start)
    page.mouse.down()
    for k in range(1, steps + 1):
        f = k / steps
        page.mouse.move(start[0] + f * (end[0] - start[0]), start[1] + f * (end[1] - start[1]))
    page.mouse.up()


def _drag_range_thumb(page, label: str, thumb: int, value: float) -> None:
    """Drag thumb 0 (lo) or 1 (hi) of a multi-slider to ``value`` degrees."""
    row = _row(page, label)
    row.scroll_into_view_if_needed()  # a press lower in the panel may have scrolled it away
    track = row.locator(".multi-slider-track-container").bounding_box()
    box = row.locator(".multi-slider-thumb").nth(thumb).bounding_box()
    lo, hi = gs.ANGLE_RANGE_DEG
    x = track["x"] + (value - lo) / (hi - lo) * track["width"]
    start = (box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    _drag(page, start, (x, start[1]))


def _thumb_value(page, label: str, thumb: int) -> float:
    """Value (degrees) a multi-slider thumb shows, from its CSS position."""
    style = _row(page, label).locator(".multi-slider-thumb").nth(thumb).get_attribute("style")
    percent = float(style.split("left:")[1].split("%")[0])
    lo, hi = gs.ANGLE_RANGE_DEG
    return lo + percent / 100.0 * (hi - lo)


def _press(page, name: str) -> None:
    page.get_by_role("button", name=name, exact=True).click()


def _reset(page) -> np.ndarray:
    """Press the Fig. 1 preset; return the picture once it has settled on Fig. 1."""
    _press(page, "Fig. 1")
    _wait_for_text(page, FIG1_SHARE)
    expect = _count(_BASELINE["fig1"], WF_RGB, WF_TOL)
    return _wait_for_stable(
        page, lambda img: abs(_count(img, WF_RGB, WF_TOL) - expect) < 0.1 * expect
    )


def _wait_for_stable(page, ok, timeout: float = 20.0) -> np.ndarray:
    """Wait for a picture that passes ``ok`` and equals the next one (nothing in flight)."""
    previous = None
    deadline = time.monotonic() + timeout
    while True:
        img = _wait_for_picture(page, ok, timeout=max(0.1, deadline - time.monotonic()))
        if previous is not None and _changed_fraction(previous, img) < 0.0005:
            return img
        previous = img
        page.wait_for_timeout(150)


def _click_colour(page, rgb, tol) -> None:
    """Click the middle pixel (in reading order) of the canvas area drawn in ``rgb``."""
    img = _canvas_shot(page)
    mask = ndimage.binary_erosion(_near(img, rgb, tol), iterations=4)
    ys, xs = np.nonzero(mask)
    assert len(xs) > 0
    k = len(xs) // 2
    box = page.locator("canvas").first.bounding_box()
    page.mouse.click(box["x"] + float(xs[k]), box["y"] + float(ys[k]))


def _changed_fraction(a: np.ndarray, b: np.ndarray) -> float:
    return float((np.abs(a - b).max(axis=-1) > 24).mean())


def _moved_fraction(a: np.ndarray, b: np.ndarray) -> float:
    """Share of pixels of ``b`` that differ from every pixel of ``a`` within one pixel.

    A camera fit that lands a fraction of a pixel away shifts every edge and
    grid line by one pixel (``_changed_fraction`` then sees 5-10 %); a missing,
    extra or misplaced layer changes whole areas, which this still counts.
    """
    h, w = b.shape[:2]
    pad = np.pad(a, ((1, 1), (1, 1), (0, 0)), mode="edge")
    near = np.zeros((h, w), dtype=bool)
    for dy in (0, 1, 2):
        for dx in (0, 1, 2):
            near |= np.abs(pad[dy : dy + h, dx : dx + w] - b).max(axis=-1) <= 24
    return float((~near).mean())


# -- tests ------------------------------------------------------------------------------------


def test_default_robot_regions_are_drawn(page, tmp_path: Path) -> None:
    img = _reset(page)
    n_wf, n_w0 = _count(img, WF_RGB, WF_TOL), _count(img, W0_ONLY_RGB, W0_ONLY_TOL)
    assert n_wf > 2000, n_wf
    assert n_w0 > 2000, n_w0
    text = _readout(page)
    for name in ("W0", "W1", "W2", "W3", "WF"):
        assert name in text
    assert "one connected piece" in text
    (tmp_path / "gui.png").write_bytes(page.screenshot())
    if os.environ.get("FTWS_UPDATE_DOCS") == "1":
        # A taller window shows the whole panel, readout included.
        page.set_viewport_size(DOCS_VIEWPORT)
        page.wait_for_timeout(500)
        _press(page, "Fit view")
        _wait_for_stable(page, lambda img: _count(img, WF_RGB, WF_TOL) > 2000)
        DOCS_PNG.parent.mkdir(exist_ok=True)
        DOCS_PNG.write_bytes(page.screenshot())
        page.set_viewport_size(VIEWPORT)
        page.wait_for_timeout(500)
        _press(page, "Fit view")
        _wait_for_stable(page, lambda img: _count(img, WF_RGB, WF_TOL) > 2000)


def test_dragging_a3_updates_readout_and_picture(page) -> None:
    before = _reset(page)
    wf_before = _count(before, WF_RGB, WF_TOL)
    _drag_range_thumb(page, "A3 artificial", 0, -100.0)
    t0 = time.perf_counter()
    _drag_range_thumb(page, "A3 artificial", 1, 100.0)
    t_up = time.perf_counter()
    page.wait_for_function(
        "s => !document.body.innerText.includes(s)", arg=FIG1_SHARE, timeout=20_000
    )
    t_text = time.perf_counter()
    after = _wait_for_picture(page, lambda img: _count(img, WF_RGB, WF_TOL) > 1.5 * wf_before)
    t_pixels = time.perf_counter()
    assert _changed_fraction(before, after) > 0.01
    status = page.get_by_text("update latency median").first.inner_text()
    print(
        f"\nA3 drag ({1e3 * (t_up - t0):.0f} ms of mouse moves): readout changed "
        f"{1e3 * (t_text - t_up):.0f} ms and pixels {1e3 * (t_pixels - t_up):.0f} ms "
        f"after mouse-up; server says: {status}"
    )
    assert _thumb_value(page, "A3 artificial", 0) == pytest.approx(-100.0, abs=3.0)
    assert _thumb_value(page, "A3 artificial", 1) == pytest.approx(100.0, abs=3.0)


def test_dragging_a_link_slider_updates_readout_and_picture(page) -> None:
    before = _reset(page)
    text_before = _readout(page)
    row = _row(page, "Link 2")
    row.scroll_into_view_if_needed()
    thumb = row.locator("[role=slider]").bounding_box()
    track = row.locator(".mantine-Slider-track").bounding_box()
    lo, hi = gs.LINK_RANGE
    x = track["x"] + (1.5 - lo) / (hi - lo) * track["width"]
    start = (thumb["x"] + thumb["width"] / 2, thumb["y"] + thumb["height"] / 2)
    _drag(page, start, (x, start[1]))
    page.wait_for_function(
        "s => !document.body.innerText.includes(s)", arg=FIG1_SHARE, timeout=20_000
    )
    value = float(row.locator("[role=slider]").get_attribute("aria-valuenow"))
    assert 1.2 < value < 1.8, value
    assert _readout(page) != text_before
    after = _wait_for_picture(page, lambda img: _changed_fraction(before, img) > 0.01)
    assert _changed_fraction(before, after) > 0.01


def test_layers_updated_in_place_draw_like_new_ones(page) -> None:
    # Redraws update the existing nodes' arrays (vertex, face and segment counts
    # change) instead of creating new nodes. After all regions changed and came
    # back, the picture must be that of the first load, whose nodes were new.
    # A tab of its own, driven without mouse drags: the first camera fit after a
    # load (and a mouse drag on a panel slider) can move the camera by a
    # fraction of a pixel, which would shift every line in the picture.
    tab = page.context.new_page()
    try:
        _open(tab, page.url)
        _press(tab, "Fit view")
        _wait_for_stable(tab, lambda img: _count(img, WF_RGB, WF_TOL) > 2000)
        reference = _reset(tab)  # pressing Fig. 1 again changes no layer
        _row(tab, "l2 =").locator("input.mantine-NumberInput-input").fill("2.6")
        tab.wait_for_function(
            "s => !document.body.innerText.includes(s)", arg=FIG1_SHARE, timeout=20_000
        )
        _press(tab, "Fig. 2(b)")  # back to l2 = 2, A3 = +-90 deg
        _wait_for_text(tab, "split into 2 pieces")
        _reset(tab)
        # The camera as for the reference: the automatic fits after the reach changed
        # (l2 = 2.6) and changed back can land a pixel or two away (CI saw it), so
        # fit the view the way the reference was fitted.
        _press(tab, "Fit view")
        # Identical scenes render identically, up to the camera: a fit can still
        # land a fraction of a pixel away, so each pixel is compared with the
        # reference's within one pixel;
        # 0.1 % leaves room for antialiasing noise. On a loaded machine the last
        # layers can arrive after two equal screenshots: wait for the picture to
        # settle on the reference, which it never does if an update draws otherwise.
        _wait_for_picture(tab, lambda img: _moved_fraction(reference, img) < 0.001)
    finally:
        tab.close()


def test_physical_limits_checkbox_reveals_range_and_clamps(page) -> None:
    _reset(page)
    assert not _row(page, "B3 physical").is_visible()
    _row(page, "Physical limits 3").locator("input[type=checkbox]").click()
    _row(page, "B3 physical").wait_for(state="visible", timeout=10_000)
    _drag_range_thumb(page, "B3 physical", 1, 120.0)
    _wait_for_text(page, "Joint 3: artificial limits clamped")
    physical_hi = _thumb_value(page, "B3 physical", 1)
    assert physical_hi == pytest.approx(120.0, abs=3.0)
    # The A3 thumb followed the clamp (one slider step of slack for rounding).
    page.wait_for_function(
        """([label, v]) => {
            const labels = [...document.querySelectorAll("label")];
            const hit = labels.find(e => e.textContent.trim() === label);
            const row = hit.closest(".mantine-Flex-root");
            const t = row.querySelectorAll(".multi-slider-thumb")[1];
            return Math.abs(parseFloat(t.style.left) / 100 * 360 - 180 - v) < 1.0;
        }""",
        arg=["A3 artificial", physical_hi],
        timeout=10_000,
    )
    _reset(page)
    _row(page, "B3 physical").wait_for(state="hidden", timeout=10_000)


def test_clicking_the_plane_reports_membership(page) -> None:
    _reset(page)
    box = page.locator("canvas").first.bounding_box()
    _click_colour(page, WF_RGB, WF_TOL)
    _wait_for_text(page, "WF: ✓ in")
    assert "W0: ✓ in" in page.get_by_text("WF: ✓ in").first.inner_text()
    page.mouse.click(box["x"] + box["width"] - 30, box["y"] + 30)  # far outside the reach
    _wait_for_text(page, "WF: ✗ out")
    text = page.get_by_text("WF: ✗ out").first.inner_text()
    assert text.count("✗ out") == 5
    _press(page, "Close inspector")  # the click opened it; later tests want the full canvas


def test_presets_save_load_and_export(page, tmp_path: Path) -> None:
    _reset(page)
    _press(page, "Fig. 2(b)")
    _wait_for_text(page, "split into 2 pieces")

    with page.expect_download() as info:
        _press(page, "Save design (JSON)")
    saved = Path(info.value.path()).read_text()
    assert gs.design_from_json(saved) == gs.PRESETS["Fig. 2(b)"]

    for fmt, check in (("png", _check_png), ("svg", _check_svg)):
        with page.expect_download(timeout=30_000) as info:
            _press(page, f"Export {fmt.upper()}")
        assert info.value.suggested_filename == f"ftws-workspace.{fmt}"
        check(Path(info.value.path()).read_bytes())

    _reset(page)
    design_file = tmp_path / "equal.json"
    design_file.write_text(gs.PRESETS["Equal links"].to_json())
    with page.expect_file_chooser() as chooser:
        _press(page, "Load design (JSON)")
    chooser.value.set_files(str(design_file))
    _wait_for_text(page, "Loaded equal.json")
    assert _row(page, "Link 2").locator("[role=slider]").get_attribute("aria-valuenow") == "1"

    bad_file = tmp_path / "bad.json"
    bad_file.write_text(json.dumps({"links": [1, 2], "artificial": []}))
    with page.expect_file_chooser() as chooser:
        _press(page, "Load design (JSON)")
    chooser.value.set_files(str(bad_file))
    _wait_for_text(page, "Could not load bad.json")
    _wait_for_text(page, "links must have 3 entries")


def _check_png(data: bytes) -> None:
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = Image.open(io.BytesIO(data)).size
    assert width > 500 and height > 300


def _check_svg(data: bytes) -> None:
    root = ET.fromstring(data)
    assert root.tag.endswith("svg")
    assert b"WF (failure-tolerant)" in data


def test_each_tab_has_its_own_design(page) -> None:
    _reset(page)
    other = page.context.new_page()
    try:
        other.goto(page.url)
        _wait_for_text(other, FIG1_SHARE, timeout_ms=30_000)
        _press(page, "Fig. 2(b)")
        _wait_for_text(page, "split into 2 pieces")
        other.wait_for_timeout(1000)
        assert "split into" not in _readout(other)
        assert FIG1_SHARE in _readout(other)
    finally:
        other.close()


# -- design studies (issue 4) and the inspector (issue 5) ----------------------------------

INSIDE_MANIFOLD_RGB, MANIFOLD_TOL = gs.INSIDE_RGB, 40  # the manifolds inside C_A


def _chart_points(page) -> int:
    """Number of x values of the (only) uPlot chart, from viser's test hook."""
    return int(
        page.evaluate(
            """() => {
                const reg = (window.__viserTestpoints || {}).uplots || {};
                const charts = Object.values(reg);
                return charts.length ? charts[0].chart.data[0].length : -1;
            }"""
        )
    )


def _checkbox(page, label: str):
    return _row(page, label).locator("input[type=checkbox]")


def test_wf_area_plot_fills_while_dragging_and_sweeps(page) -> None:
    _reset(page)
    # An earlier test may have left the chart on another parameter (a link drag): the
    # first A3 move switches the curve to A3, which starts again from one point.
    _drag_range_thumb(page, "A3 artificial", 1, 135.0)
    _wait_for_text(page, "WF area against A3")
    page.wait_for_timeout(500)
    start = _chart_points(page)
    assert start >= 1
    _drag_range_thumb(page, "A3 artificial", 1, 120.0)
    page.wait_for_function(
        "n => Object.values(window.__viserTestpoints.uplots)[0].chart.data[0].length > n",
        arg=start,
        timeout=20_000,
    )
    _press(page, "Sweep")
    _wait_for_text(page, "Sweep done", timeout_ms=120_000)
    assert _chart_points(page) >= 73
    story = page.get_by_text("Peak so far").first.inner_text()
    assert "2 → 1 pieces between" in story  # WF splits below about +-98 degrees


def test_optimise_button_moves_the_sliders(page) -> None:
    _reset(page)
    page.get_by_text("Optimise", exact=True).first.click()  # open the folder
    for k in (1, 2):
        _checkbox(page, f"Keep A{k} as it is").check()
    page.get_by_role("button", name="Optimise", exact=True).click()
    _wait_for_text(page, "Optimum (", timeout_ms=180_000)
    text = page.get_by_text("Optimum (").first.inner_text()
    assert "A1 = [-11.00, 11.00]°" in text and "A2 = [-100.00, 100.00]°" in text
    page.wait_for_function(
        "s => !document.body.innerText.includes(s)", arg=FIG1_SHARE, timeout=20_000
    )
    assert abs(_thumb_value(page, "A3 artificial", 1) - 150.0) > 5.0  # the optimum is ~+-100
    assert abs(_thumb_value(page, "A1 artificial", 1) - 11.0) < 1.0
    for k in (1, 2):
        _checkbox(page, f"Keep A{k} as it is").uncheck()


def test_inspector_shows_manifolds_verdict_and_what_if(page) -> None:
    _reset(page)
    _click_colour(page, WF_RGB, WF_TOL)
    _wait_for_text(page, "✓ WF in")
    verdict = page.get_by_text("✓ WF in").first.inner_text()
    assert "✓ W0 in" in verdict and "✓ W3 in" in verdict
    assert page.locator('[data-joint="3"][data-uncovered="0"]').count() == 1
    _press(page, "Joint space")
    _wait_for_picture(page, lambda img: _count(img, INSIDE_MANIFOLD_RGB, MANIFOLD_TOL) > 30)
    _press(page, "Workspace")
    page.wait_for_timeout(800)
    # A point in W0 but not in WF: the verdict names the region that defeats it.
    _click_colour(page, W0_ONLY_RGB, W0_ONLY_TOL)
    _wait_for_text(page, "✗ WF out")
    assert "✓ W0 in" in page.get_by_text("✗ WF out").first.inner_text()
    # What-if: lock joint 3, then drag its lock angle to the end of A3.
    page.get_by_text("What-if", exact=True).first.click()
    _row(page, "Failing joint").locator("input").first.click()
    page.get_by_role("option", name="Joint 3").click()
    _wait_for_text(page, "Joint 3 locked at 0.0°")
    page.wait_for_timeout(2000)  # the animation ends
    before = _canvas_shot(page)
    thumb = _row(page, "Lock angle (°)").locator(".mantine-Slider-thumb")
    thumb.focus()
    page.keyboard.press("End")
    _wait_for_text(page, "Joint 3 locked at 150.0°")
    page.wait_for_timeout(2000)
    after = _canvas_shot(page)
    assert _changed_fraction(before, after) > 0.0005  # the arm moved
    page.get_by_text("Inspector", exact=True).first.click()
    if os.environ.get("FTWS_UPDATE_DOCS") == "1":
        page.set_viewport_size(DOCS_VIEWPORT)
        page.wait_for_timeout(500)
        _press(page, "Both")
        page.wait_for_timeout(2500)
        INSPECTOR_PNG.write_bytes(page.screenshot())
        page.set_viewport_size(VIEWPORT)
        page.wait_for_timeout(500)
    _press(page, "Close inspector")


# -- the tolerance map and GeoJSON (issue 12) ---------------------------------------------

# The map's opaque cells, ftws.palette.tolerance_colors(3) (viridis #440154, #31688e,
# #35b779, #fde725 for 0 to 3 failures survived), as Chromium's SwiftShader renders
# them through three.js's standard material (measured: the hues and the order of
# lightness are kept, saturated yellow loses up to 62 in one channel).
MAP_RENDERED = {0: (47, 0, 72), 1: (26, 106, 152), 2: (85, 193, 138), 3: (228, 218, 99)}
MAP_ALL_RGB, MAP_TWO_RGB = MAP_RENDERED[3], MAP_RENDERED[2]  # survives all 3 (WF), or 2
MAP_TOL = 20
assert len(tolerance_colors(3)) == len(MAP_RENDERED)
MAP_PNG = Path(os.environ.get("TMPDIR", "/tmp")) / "ftws-tolerance-map.png"


def test_tolerance_map_layer_is_drawn_and_read_out(page) -> None:
    before = _reset(page)
    assert _count(before, MAP_ALL_RGB, MAP_TOL) < 500  # nothing of the map yet (a few edge pixels)
    _checkbox(page, "Show tolerance map").check()
    _wait_for_text(page, "Expected area after one failure")
    img = _wait_for_stable(
        page,
        lambda img: (
            _count(img, MAP_ALL_RGB, MAP_TOL) > 2000 and _count(img, MAP_TWO_RGB, MAP_TOL) > 2000
        ),
    )
    # WF's cell covers WF's own fill: its colour is the map's now.
    assert _count(img, WF_RGB, WF_TOL) < 0.05 * _count(before, WF_RGB, WF_TOL)
    MAP_PNG.write_bytes(page.screenshot())
    if os.environ.get("FTWS_UPDATE_DOCS") == "1":
        page.set_viewport_size(DOCS_VIEWPORT)
        page.wait_for_timeout(500)
        _press(page, "Fit view")
        _wait_for_stable(page, lambda img: _count(img, MAP_ALL_RGB, MAP_TOL) > 2000)
        page.get_by_text("Expected area after one failure").first.scroll_into_view_if_needed()
        page.wait_for_timeout(300)
        TOLERANCE_MAP_PNG.write_bytes(page.screenshot())
        page.set_viewport_size(VIEWPORT)
        page.wait_for_timeout(500)
        _press(page, "Fit view")
        _wait_for_stable(page, lambda img: _count(img, MAP_ALL_RGB, MAP_TOL) > 2000)
    _wait_for_text(page, "p = 0.01, 0.01, 0.01, 3 joints in F")
    table = page.locator("table").nth(1).inner_text()
    assert "{1, 2, 3}" in table and "1.788" in table  # WF's cell: Fig. 1's WF area
    _click_colour(page, MAP_ALL_RGB, MAP_TOL)
    _wait_for_text(page, "Survives the failure of joints {1, 2, 3} (3 of 3)")
    assert "survival probability 1" in page.get_by_text("(3 of 3)").first.inner_text()
    _press(page, "Close inspector")
    # A bad probability: the core's message naming the field, never a traceback.
    box = _row(page, "p2 (joint 2 fails)").locator("input.mantine-NumberInput-input")
    box.fill("-0.5")
    _wait_for_text(page, "failure_probability[1] (joint 2) must be >= 0, got -0.5")
    box.fill("0.01")
    _wait_for_text(page, "p = 0.01, 0.01, 0.01")
    _checkbox(page, "Show tolerance map").uncheck()
    _wait_for_picture(page, lambda img: _count(img, WF_RGB, WF_TOL) > 2000)


def test_export_geojson_downloads_regions_and_cells(page) -> None:
    _reset(page)
    with page.expect_download(timeout=30_000) as info:
        _press(page, "Export GeoJSON")
    assert info.value.suggested_filename == "ftws-workspace.geojson"
    collection = json.loads(Path(info.value.path()).read_text())
    assert collection["type"] == "FeatureCollection"
    features = {f["properties"]["name"]: f for f in collection["features"]}
    assert set(features) >= {"W0", "W1", "W2", "W3", "WF", "S{1,2,3}", "S{}"}
    wf = features["WF"]
    # The readout's WF area (3 decimals) is the feature's exact area, and its
    # polygon's area agrees within the chord error (0.1 % here).
    assert f"{wf['properties']['area']:.3f}" in _readout(page)
    polygon = shapely.geometry.shape(wf["geometry"])
    assert polygon.area == pytest.approx(wf["properties"]["area"], rel=1e-3)
    cell = features["S{1,2,3}"]["properties"]
    assert cell["area"] == pytest.approx(wf["properties"]["area"], rel=1e-12)
    assert cell["survival"] == pytest.approx(1.0)
    assert collection["properties"]["expected_area"] > wf["properties"]["area"]


# -- the design atlas (issue 13) -------------------------------------------------------------

ATLAS_FILE = Path(__file__).resolve().parent / "data" / "atlas-3x2.jsonl"
ATLAS_PNG = Path(os.environ.get("TMPDIR", "/tmp")) / "ftws-atlas-panel.png"


def _slider_value(page, label: str) -> float:
    return float(_row(page, label).locator("[role=slider]").get_attribute("aria-valuenow"))


def test_atlas_file_loads_and_a_chosen_cell_moves_the_sliders(page) -> None:
    _reset(page)
    page.get_by_text("Atlas", exact=True).first.click()  # open the folder
    with page.expect_file_chooser() as chooser:
        _press(page, "Load atlas (JSONL or JSON)")
    chooser.value.set_files(str(ATLAS_FILE))
    _wait_for_text(page, "3 × 2 cells (6 finished, 0 failed)")
    heat = page.locator("img").filter(has=None).last
    heat.wait_for(state="visible", timeout=10_000)
    box = heat.bounding_box()
    assert box is not None and box["width"] > 200 and box["height"] > 150
    # Choose l2/l1 = 1.5 (l3/l1 stays at its first value, 0.5): the cell's design loads.
    _row(page, "l2 / l1").locator("input").first.click()
    page.get_by_role("option", name="1.5", exact=True).click()
    _wait_for_text(page, "Atlas cell l2/l1 = 1.5, l3/l1 = 0.5 loaded")
    page.wait_for_function(
        "() => !document.body.innerText.includes('WF = 9.1 % of W0')", timeout=20_000
    )
    assert _slider_value(page, "Link 1") == pytest.approx(1.0)
    assert _slider_value(page, "Link 2") == pytest.approx(1.5)
    assert _slider_value(page, "Link 3") == pytest.approx(0.5)
    # The atlas's best cell: links (6, 6, 9) / 7.
    _press(page, "Best cell")
    _wait_for_text(page, "Atlas cell l2/l1 = 1, l3/l1 = 1.5 loaded")
    page.wait_for_function(
        "() => { const labels = [...document.querySelectorAll('label')];"
        " const row = labels.find(e => e.textContent.trim() === 'Link 3')"
        ".closest('.mantine-Flex-root');"
        " return Math.abs(parseFloat(row.querySelector('[role=slider]')"
        ".getAttribute('aria-valuenow')) - 9 / 7) < 0.011; }",
        timeout=20_000,
    )
    heat.scroll_into_view_if_needed()
    ATLAS_PNG.write_bytes(page.screenshot())
    page.get_by_text("Atlas", exact=True).first.click()  # close the folder again


# -- the task folder (issue 11) ----------------------------------------------------------

# The task's colours as drawn: the points are flat sprites in their exact colour (inside
# WF black, outside red #C00000, each in a white halo), so a tight tolerance finds them
# and leaves out WF's own colour (213, 94, 0); black ones need an exact match, apart
# from the dark antialiased edges of the regions (measured: 375 pixels of (0, 0, 0)
# with the five black points drawn, 2803 within 12).
TASK_IN_RGB, TASK_OUT_RGB, TASK_TOL, TASK_IN_TOL = (
    gs.TASK_INSIDE_RGB,
    gs.TASK_OUTSIDE_RGB,
    12,
    0,
)


def _task_points() -> np.ndarray:
    """Five points in Fig. 1's WF and seven in W0 beyond it (x about 2.6), for one generation
    of "Design for task" to put all twelve in WF."""
    inside = np.radians(np.linspace(55.0, 75.0, 5))
    outside = np.radians(np.linspace(-15.0, 15.0, 7))
    return np.concatenate(
        [
            2.12 * np.stack([np.cos(inside), np.sin(inside)], axis=1),
            2.6 * np.stack([np.cos(outside), np.sin(outside)], axis=1),
        ]
    )


def _fig1(page) -> np.ndarray:
    """Press Fig. 1 and return the settled picture (whatever the camera: the task tests
    compare pictures with each other, not with the module's first one)."""
    _press(page, "Fig. 1")
    _wait_for_text(page, FIG1_SHARE)
    return _wait_for_stable(page, lambda img: _count(img, WF_RGB, WF_TOL) > 500)


def _task_readout(page, text: str) -> str:
    """The task readout's whole text, found by a piece of it."""
    return page.get_by_text(text).first.locator("xpath=ancestor::div[1]").inner_text()


def _upload_task(page, path: Path) -> None:
    with page.expect_file_chooser() as chooser:
        _press(page, "Load task (CSV/GeoJSON)")
    chooser.value.set_files(str(path))


def test_task_loaded_drawn_read_out_and_designed_for(page, tmp_path: Path) -> None:
    base = _fig1(page)
    bad = tmp_path / "bad.csv"
    bad.write_text("x,y\n0,2.1\nnan,1\n")
    _upload_task(page, bad)
    _wait_for_text(page, "Could not load bad.csv:")
    assert "line 3: coordinates must be finite" in _task_readout(page, "Could not load bad.csv:")
    task_file = tmp_path / "task.csv"
    task_file.write_text(
        "# ftws task: points\nx,y\n" + "".join(f"{x!r},{y!r}\n" for x, y in _task_points().tolist())
    )
    _upload_task(page, task_file)
    _wait_for_text(page, "Loaded task.csv: points, 12 points.")
    _wait_for_text(page, "7 of 12 points outside WF")
    assert "margin -" in _task_readout(page, "7 of 12 points outside WF")
    # Drawn: five black points in WF, seven red ones beyond it (a point covers about 90
    # pixels in the module's first view; 10 leaves room for a camera twice as far).
    black = _count(base, TASK_IN_RGB, TASK_IN_TOL)
    assert _count(base, TASK_OUT_RGB, TASK_TOL) == 0
    drawn = _wait_for_picture(
        page,
        lambda img: (
            _count(img, TASK_OUT_RGB, TASK_TOL) > 7 * 10
            and _count(img, TASK_IN_RGB, TASK_IN_TOL) > black + 5 * 10
        ),
    )
    red_before = _count(drawn, TASK_OUT_RGB, TASK_TOL)
    if os.environ.get("FTWS_UPDATE_DOCS") == "1":
        notices = page.locator(".mantine-Notification-root .mantine-CloseButton-root")
        while notices.count():  # the upload notices
            notices.first.click()
            page.wait_for_timeout(300)
        page.wait_for_timeout(500)
        TASK_PNG.write_bytes(page.screenshot())
    # One generation of the search (a few seconds) puts all twelve in WF.
    page.get_by_text("Design for task", exact=True).first.click()  # open the folder
    _row(page, "Search generations").locator("input.mantine-NumberInput-input").fill("1")
    page.wait_for_timeout(500)
    _press(page, "Design for task")
    _wait_for_text(page, "Designed for the task (", timeout_ms=180_000)
    _wait_for_text(page, "Task ok:")
    assert "margin +" in _task_readout(page, "Task ok:")
    page.wait_for_function(
        "s => !document.body.innerText.includes(s)", arg=FIG1_SHARE, timeout=20_000
    )
    assert abs(_thumb_value(page, "A1 artificial", 1) - 11.0) > 5.0  # the sliders moved
    # All twelve now in WF: no red point left.
    _wait_for_picture(page, lambda img: _count(img, TASK_OUT_RGB, TASK_TOL) < red_before / 20)
    (tmp_path / "task.png").write_bytes(page.screenshot())
    _press(page, "Clear")
    _wait_for_text(page, "No task yet.")
    _fig1(page)


def test_task_mode_clicks_add_points_and_undo_removes_them(page) -> None:
    _fig1(page)
    _checkbox(page, "Add points by clicking").check()
    _wait_for_text(page, "Task mode:")
    _click_colour(page, WF_RGB, WF_TOL)  # a task point, not the inspector
    _wait_for_text(page, "Task ok:")
    assert "points, 1 point" in _task_readout(page, "Task ok:")
    assert page.get_by_text("✓ WF in").count() == 0  # the inspector stayed shut
    _click_colour(page, W0_ONLY_RGB, W0_ONLY_TOL)
    _wait_for_text(page, "1 of 2 points outside WF")
    _press(page, "Undo")
    _wait_for_text(page, "Task ok:")
    _checkbox(page, "Add points by clicking").uncheck()
    page.wait_for_function(
        "s => !document.body.innerText.includes(s)", arg="Task mode:", timeout=10_000
    )
    _press(page, "Clear")
    _wait_for_text(page, "No task yet.")
