"""ftws.gui.tolerance_map (and its palette, cache entry, frame and texts): the map layer."""

from __future__ import annotations

import matplotlib as mpl
import numpy as np
import pytest
from matplotlib.colors import to_hex, to_rgb

import ftws
from ftws import gui as gs
from ftws.palette import tolerance_colors

from ._helpers import FIG1, a3, design

P = (0.3, 0.2, 0.1)


def _mesh_area(vertices: np.ndarray, faces: np.ndarray) -> float:
    a, b, c = (vertices[faces[:, k], :2].astype(float) for k in range(3))
    ab, ac = b - a, c - a
    return float(np.sum(0.5 * (ab[:, 0] * ac[:, 1] - ab[:, 1] * ac[:, 0])))


@pytest.mark.parametrize("n", [0, 1, 2, 3])
def test_palette_ramp_is_viridis_and_gets_lighter(n: int) -> None:
    colors = tolerance_colors(n)
    assert len(colors) == n + 1
    viridis = mpl.colormaps["viridis"]
    fractions = [1.0] if n == 0 else [k / n for k in range(n + 1)]
    assert list(colors) == [to_hex(viridis(f)) for f in fractions]
    # Sequential: relative luminance rises with the number of failures survived,
    # so the order reads without hue (colour-blind safe, and in greyscale).
    luminance = [float(np.dot(to_rgb(c), (0.2126, 0.7152, 0.0722))) for c in colors]
    assert luminance == sorted(luminance)


@pytest.mark.parametrize("failures", [(1, 2, 3), (2, 3), (3,), ()])
def test_layer_meshes_partition_w0_by_failures_survived(failures) -> None:
    ws = ftws.compute(**design(failures=failures).compute_kwargs())
    layer = gs.tolerance_layer(ws)
    tm = ws.tolerance_map()
    assert len(layer.fills) == len(failures) + 1 and layer.failures == failures
    assert layer.colors == tolerance_colors(len(failures))
    for k, (vertices, faces) in enumerate(layer.fills):
        polygons = sum(c.geometry.area for c in tm.cells.values() if len(c.survives) == k)
        exact = sum(c.area for c in tm.cells.values() if len(c.survives) == k)
        # The mesh covers exactly the cells' polygons (float32 vertices: 1e-5
        # relative); the polygons are within the chord error of the exact cells
        # (0.3 % of W0's area at the default resolution, measured 0.02 %).
        assert _mesh_area(vertices, faces) == pytest.approx(polygons, rel=1e-5, abs=1e-6)
        assert polygons == pytest.approx(exact, abs=3e-3 * ws.area("W0"))
    total = sum(_mesh_area(v, f) for v, f in layer.fills)
    assert total == pytest.approx(ws.geometry("W0").area, rel=1e-5)  # no overlap, no gap
    assert len(layer.edges) > 0 and layer.edges.shape[1:] == (2, 3)


def test_layer_cache_keeps_the_map_while_its_regions_are_unchanged() -> None:
    cache = gs.LayerCache()
    first = gs.build_frame(gs.UpdateRequest(FIG1, tolerance=True), cache)
    again = gs.build_frame(gs.UpdateRequest(FIG1, tolerance=True, failure_probability=P), cache)
    assert again.tolerance is first.tolerance
    # A3 changes W0 and W3, so the map; the failure set changes which regions it is made of.
    moved = gs.build_frame(gs.UpdateRequest(a3(120.0), tolerance=True), cache)
    assert moved.tolerance is not first.tolerance
    fewer = gs.build_frame(gs.UpdateRequest(design(failures=(1, 2)), tolerance=True), cache)
    assert fewer.tolerance is not first.tolerance and fewer.tolerance.failures == (1, 2)
    off = gs.build_frame(gs.UpdateRequest(FIG1), cache)
    assert off.tolerance is None and off.tolerance_readout == "" and off.tolerance_s == 0.0


def test_frame_readout_gives_cells_and_the_expected_area() -> None:
    frame = gs.build_frame(gs.UpdateRequest(FIG1, tolerance=True, failure_probability=P))
    ws = frame.workspace
    text = frame.tolerance_readout
    assert f"Expected area after one failure: {ws.expected_area(P):.3f}" in text
    for cell in ws.tolerance_map().cells.values():
        if cell.area > 0:
            joints = "{" + ", ".join(map(str, sorted(cell.survives))) + "}"
            assert f"| {joints} | {cell.area:.3f} | {cell.pieces} |" in text
    assert "| {1, 3} |" not in text  # an empty cell is not listed


@pytest.mark.parametrize(
    ("failures", "p", "message"),
    [
        ((1, 2, 3), (0.1, -0.5, 0.1), r"failure_probability[1] (joint 2) must be >= 0, got -0.5"),
        ((1, 2, 3), (0.1, 0.1, 1.5), r"failure_probability[2] (joint 3) must be <= 1, got 1.5"),
        ((2, 3), (0.5, 0.0, 0.0), "must be positive for at least one joint of the failure set"),
        ((1, 2, 3), (1.0, 1.0, 0.0), "joints 1 and 2 both fail with probability 1"),
        ((), (0.1, 0.1, 0.1), "failures is empty"),
    ],
)
def test_bad_probabilities_give_the_cores_message(failures, p, message) -> None:
    assert message in gs.probability_error(failures, p)
    frame = gs.build_frame(
        gs.UpdateRequest(design(failures=failures), tolerance=True, failure_probability=p)
    )
    assert f"⚠ **Expected area:** {gs.probability_error(failures, p)}" in frame.tolerance_readout
    assert frame.tolerance is not None  # the map itself needs no probabilities
    point = gs.point_survival(frame.workspace, (0.0, 2.1), p)
    assert point.probability is None and message in point.error
    assert message in gs.survival_markdown(point)


def test_point_survival_agrees_with_the_exact_tests() -> None:
    ws = ftws.compute(**FIG1.compute_kwargs())
    rng = np.random.default_rng(3)
    for xy in rng.uniform(-4.2, 4.2, (25, 2)):
        got = gs.point_survival(ws, xy, P)
        assert got.in_w0 == bool(ws.contains("W0", [xy])[0])
        assert got.survives == ws.tolerated_sets([xy])[0]
        assert got.probability == pytest.approx(float(ws.survival([xy], P)[0]), abs=1e-15)
        assert got.n_failures == 3 and got.error == ""
    inside = gs.point_survival(ws, (0.0, 2.1), P)  # in WF
    assert inside.survives == {1, 2, 3} and inside.probability == pytest.approx(1.0)
    assert gs.survival_markdown(inside).startswith("Survives the failure of joints {1, 2, 3}")


def test_legend_lists_every_count_with_its_colour() -> None:
    colors = tolerance_colors(3)
    lines = gs.tolerance_legend(colors).split("  \n")
    assert [colors[k] in lines[3 - k] for k in range(4)] == [True] * 4
    assert "survives 3 of 3 failures (WF)" in lines[0]
    assert "survives 0 of 3 failures (lost after any failure)" in lines[3]
    assert "no joint may fail" in gs.tolerance_legend(tolerance_colors(0))
