"""Tests of ftws.export: figures render headless to valid PNG and SVG."""

from __future__ import annotations

import io
import subprocess
import sys
import xml.etree.ElementTree as ET

import matplotlib.image
import numpy as np
import pytest
import shapely
from matplotlib.axes import Axes

import ftws
from ftws.export import (
    FIGURE_FORMATS,
    REGION_STYLE,
    figure_bytes,
    plot_workspace,
    save_figure,
    title_from_robot,
)

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
SVG_NS = "{http://www.w3.org/2000/svg}"
PAPER_ARTIFICIAL = [(-11, 11), (-100, 100), (-150, 150)]


@pytest.fixture(scope="module")
def paper_ws() -> ftws.Workspace:
    return ftws.compute((1, 2, 1), PAPER_ARTIFICIAL)


@pytest.fixture(scope="module")
def empty_wf_ws() -> ftws.Workspace:
    # Joint 3 may lock anywhere on the circle: W3 degenerates to the circle of
    # radius l2 = 2 (zero area), so WF is empty.
    ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-180, 180)])
    assert shapely.is_empty(ws.geometry("WF"))
    return ws


def _legend_labels(ax: Axes) -> list[str]:
    legend = ax.get_legend()
    assert legend is not None
    return [t.get_text() for t in legend.get_texts()]


def _decode_png(data: bytes) -> np.ndarray:
    return matplotlib.image.imread(io.BytesIO(data), format="png")


def test_region_style_is_plain_data_for_every_region() -> None:
    assert set(REGION_STYLE) == set(ftws.REGION_NAMES)
    for name, style in REGION_STYLE.items():
        assert isinstance(style["color"], str) and len(style["color"]) == 7
        assert style["color"].startswith("#")
        int(style["color"][1:], 16)  # valid hex
        assert str(style["label"]).startswith(name)
        for value in style.values():
            assert isinstance(value, (str, float))
    colors = [style["color"] for style in REGION_STYLE.values()]
    assert len(set(colors)) == len(colors)
    # WF stands out: the most opaque fill of all.
    assert REGION_STYLE["WF"]["fill_alpha"] == max(s["fill_alpha"] for s in REGION_STYLE.values())


def test_png_has_signature_and_decodes_to_colourful_image(paper_ws: ftws.Workspace) -> None:
    data = figure_bytes(paper_ws, "png")
    assert data.startswith(PNG_SIGNATURE)
    image = _decode_png(data)
    assert image.ndim == 3 and image.shape[0] > 500 and image.shape[1] > 500
    # Quantise to 8 bits per channel and count distinct colours: fills, edges,
    # arm and text give far more than a blank or one-colour canvas.
    rgb = (image[..., :3] * 255).round().astype(np.uint8).reshape(-1, 3)
    distinct = np.unique(rgb, axis=0)
    assert len(distinct) > 50
    # The WF colour (vermillion, mixed with whatever is below) is present:
    # count clearly reddish-orange pixels.
    r, g, b = (rgb[:, k].astype(int) for k in range(3))
    assert np.count_nonzero((r > 180) & (r - b > 80) & (g < 160)) > 1000


def test_svg_parses_and_contains_paths(paper_ws: ftws.Workspace) -> None:
    data = figure_bytes(paper_ws, "svg", show_candidates=True, marker=(1.0, 2.0))
    root = ET.fromstring(data)
    assert root.tag == f"{SVG_NS}svg"
    assert len(root.findall(f".//{SVG_NS}path")) > 20


@pytest.mark.parametrize("fmt", ["pdf", "PNG", "jpg", ""])
def test_bad_format_raises(paper_ws: ftws.Workspace, fmt: str) -> None:
    with pytest.raises(ValueError, match=r"fmt must be one of 'png', 'svg', got"):
        figure_bytes(paper_ws, fmt)


def test_formats_constant() -> None:
    assert FIGURE_FORMATS == ("png", "svg")


def test_empty_wf_renders(empty_wf_ws: ftws.Workspace) -> None:
    image = _decode_png(figure_bytes(empty_wf_ws, "png"))
    assert image.shape[0] > 100
    ax = plot_workspace(empty_wf_ws)
    labels = _legend_labels(ax)
    assert "WF (failure-tolerant): empty" in labels
    assert "W3 (joint 3 fails): empty" in labels
    ET.fromstring(figure_bytes(empty_wf_ws, "svg"))


def test_everything_empty_renders() -> None:
    # All limits zero: W0 is a single point, so W0 and WF are empty.
    ws = ftws.compute((1, 2, 1), [(0, 0), (0, 0), (0, 0)])
    assert shapely.is_empty(ws.geometry("W0"))
    assert figure_bytes(ws, "png").startswith(PNG_SIGNATURE)


def test_plot_workspace_axes_layout(paper_ws: ftws.Workspace) -> None:
    ax = plot_workspace(paper_ws)
    assert ax.get_xlabel() == "x (link-length units)"
    assert ax.get_ylabel() == "y (link-length units)"
    assert ax.get_aspect() == 1.0
    reach = paper_ws.reach
    lo, hi = ax.get_xlim()
    # The limits hold the reach with a margin, but not much more.
    assert -1.3 * reach < lo < -reach and reach < hi < 1.3 * reach
    assert ax.get_ylim() == (lo, hi)
    assert ax.get_title() == "L = [1, 2, 1], A = [±11°, ±100°, ±150°], F = {1, 2, 3}"
    labels = _legend_labels(ax)
    for name in ftws.REGION_NAMES:
        # Legend labels carry the area to three decimals.
        assert any(
            label.startswith(name) and f"{paper_ws.area(name):.3f}" in label for label in labels
        )


def test_plot_workspace_fills_keep_holes(paper_ws: ftws.Workspace) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    # W1 has a hole around joint 2's circle (centre (1, 0)); the fill must leave it
    # empty. Both probe points avoid the grid lines (integer x, y) and the arm,
    # which is turned to point along -x.
    geometry = paper_ws.geometry("W1")
    assert isinstance(geometry, shapely.Polygon) and len(geometry.interiors) == 1
    in_hole, in_region = (1.3, 0.5), (1.5, 2.3)
    assert paper_ws.contains("W1", [in_hole, in_region]).tolist() == [False, True]
    ax = plot_workspace(paper_ws, layers=("W1",), arm_q=[np.pi, 0.0, 0.0])
    fig = ax.get_figure()
    assert isinstance(fig, Figure)
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    pixels = np.asarray(canvas.buffer_rgba())
    height = pixels.shape[0]

    def rgb_at(xy: tuple[float, float]) -> np.ndarray:
        px, py = ax.transData.transform(xy)
        return pixels[int(round(height - py)), int(round(px)), :3].astype(int)

    assert rgb_at(in_hole).tolist() == [255, 255, 255]
    # The translucent orange fill darkens the blue channel well below white.
    assert rgb_at(in_region)[2] < 245


def test_plot_workspace_arm_defaults_to_limit_midpoints() -> None:
    ws = ftws.compute((1, 2, 1), [(0, 20), (10, 30), (-40, 0)])
    ax = plot_workspace(ws, layers=())
    arm = ax.lines[0]
    q = np.deg2rad([10.0, 20.0, -20.0])
    expected = ftws.joint_positions(ws.robot.links, q)
    # Same float operations on both sides: only rounding differs.
    np.testing.assert_allclose(np.column_stack(arm.get_data()), expected, atol=1e-12)


def test_plot_workspace_on_given_axes_with_marker(paper_ws: ftws.Workspace) -> None:
    from matplotlib.figure import Figure

    fig = Figure()
    ax = fig.add_subplot()
    out = plot_workspace(
        paper_ws, ax, layers=["WF"], arm_q=[0.1, 0.2, 0.3], title="", marker=(1.0, 2.0)
    )
    assert out is ax
    assert ax.get_title() == ""
    labels = _legend_labels(ax)
    assert labels[0].startswith("WF")
    assert "point (1, 2)" in labels


def test_plot_workspace_candidates_add_lines(paper_ws: ftws.Workspace) -> None:
    plain = plot_workspace(paper_ws, layers=("W3",))
    with_candidates = plot_workspace(paper_ws, layers=("W3",), show_candidates=True)
    extra = len(with_candidates.lines) - len(plain.lines)
    assert extra == len(paper_ws.candidate_polylines("W3"))


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"layers": ("W5",)}, r"layers: unknown region 'W5'; valid regions are W0, W1"),
        ({"arm_q": [0.0, 1.0]}, r"arm_q must have shape \(3,\)"),
        ({"arm_q": [0.0, np.nan, 0.0]}, r"arm_q must be finite"),
        ({"marker": (1.0,)}, r"marker must have shape \(2,\)"),
        ({"marker": (1.0, np.inf)}, r"marker must be finite"),
    ],
)
def test_plot_workspace_rejects_bad_arguments(
    paper_ws: ftws.Workspace, kwargs: dict[str, object], match: str
) -> None:
    with pytest.raises(ValueError, match=match):
        plot_workspace(paper_ws, **kwargs)  # type: ignore[arg-type]


def test_save_figure_picks_format_from_suffix(paper_ws: ftws.Workspace, tmp_path) -> None:
    png = save_figure(paper_ws, tmp_path / "a.PNG")
    assert png.read_bytes().startswith(PNG_SIGNATURE)
    svg = save_figure(paper_ws, str(tmp_path / "a.svg"))
    ET.parse(svg)


@pytest.mark.parametrize("name", ["a.jpg", "a", "a.png.txt"])
def test_save_figure_rejects_other_suffixes(paper_ws: ftws.Workspace, tmp_path, name: str) -> None:
    with pytest.raises(ValueError, match=r"path must end in \.png or \.svg, got"):
        save_figure(paper_ws, tmp_path / name)
    assert not (tmp_path / name).exists()


def test_title_from_robot_physical_and_asymmetric() -> None:
    robot = ftws.Robot.from_degrees(
        [1, 2, 1], [(-11, 11), (0, 100), (-150, 150)], [None, (-170, 170), (-180, 180)], (3,)
    )
    assert title_from_robot(robot) == (
        "L = [1, 2, 1], A = [±11°, [0°, 100°], ±150°], B = [free, ±170°, free], F = {3}"
    )


def test_import_does_not_load_matplotlib() -> None:
    code = "import sys, ftws.export; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
