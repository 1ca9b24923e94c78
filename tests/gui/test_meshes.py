"""ftws.gui.meshes: fill meshes (both triangulators) and line segments."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

import ftws
from ftws import gui as gs

from ._helpers import angle_range


def _mesh_area(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    a, b, c = (vertices[faces[:, k], :2].astype(float) for k in range(3))
    ab, ac = b - a, c - a
    return 0.5 * (ab[:, 0] * ac[:, 1] - ab[:, 1] * ac[:, 0])


# Both triangulators (mapbox-earcut is a dependency).
MESH_METHODS = ["delaunay", "earcut"]


@pytest.mark.parametrize("method", MESH_METHODS)
@pytest.mark.parametrize("preset", ["Fig. 1", "Fig. 2(b)"])
@pytest.mark.parametrize("name", ftws.REGION_NAMES)
def test_mesh_area_equals_polygon_area(preset: str, name: str, method: str) -> None:
    geometry = ftws.compute(**gs.PRESETS[preset].compute_kwargs()).geometry(name)
    vertices, faces = gs.mesh_from_geometry(geometry, z=0.25, method=method)
    signed = _mesh_area(vertices, faces)
    assert np.all(signed > 0)  # every face counter-clockwise seen from +z
    # The triangles reuse the polygon's own vertices, so only float32 rounding of the
    # coordinates (relative 6e-8, times a few thousand triangles) separates the areas.
    assert signed.sum() == pytest.approx(geometry.area, rel=1e-5)
    assert np.all(vertices[:, 2] == np.float32(0.25))


@pytest.mark.parametrize("method", MESH_METHODS)
@settings(deadline=None, max_examples=25)
@given(
    links=st.tuples(*[st.floats(min_value=0.3, max_value=3.0, allow_nan=False)] * 3),
    artificial=st.tuples(angle_range, angle_range, angle_range),
)
def test_mesh_covers_any_region_exactly(method: str, links, artificial) -> None:
    ws = ftws.compute(links, artificial)
    for name in ftws.REGION_NAMES:
        geometry = ws.geometry(name)
        vertices, faces = gs.mesh_from_geometry(geometry, method=method)
        signed = _mesh_area(vertices, faces)
        # Counter-clockwise seen from +z, up to float32 rounding of a sliver's
        # corners: each corner moves by up to 8.4e-8 of the reach (see below),
        # which changes a triangle's signed area by at most its perimeter times that.
        a, b, c = (vertices[faces[:, k], :2].astype(float) for k in range(3))
        perimeter = sum(np.hypot(*(q - p).T) for p, q in ((a, b), (b, c), (c, a)))
        assert np.all(signed >= -perimeter * ws.reach * 1.2e-7)
        # float32 vertices move each point by up to sqrt(2) * 2**-24 = 8.4e-8 of the
        # reach, which shifts the area by at most about perimeter * that distance
        # (1.2e-7 leaves 40 % slack); plus 1e-5 relative, as for the presets above.
        rounding = geometry.length * ws.reach * 1.2e-7
        assert signed.sum() == pytest.approx(geometry.area, rel=1e-5, abs=rounding)


@pytest.mark.parametrize("method", MESH_METHODS)
def test_mesh_keeps_holes_empty(method: str) -> None:
    annulus = (
        shapely.Point(0, 0)
        .buffer(2.0, quad_segs=64)
        .difference(shapely.Point(0, 0).buffer(1.0, quad_segs=64))
    )
    vertices, faces = gs.mesh_from_geometry(annulus, method=method)
    assert _mesh_area(vertices, faces).sum() == pytest.approx(annulus.area, rel=1e-6)
    centroids = vertices[faces].mean(axis=1)[:, :2]
    assert np.all(np.hypot(centroids[:, 0], centroids[:, 1]) > 1.0 - 1e-6)


@pytest.mark.parametrize("method", MESH_METHODS)
def test_mesh_of_an_empty_region_is_empty(method: str) -> None:
    vertices, faces = gs.mesh_from_geometry(shapely.MultiPolygon(), method=method)
    assert vertices.shape == (0, 3) and faces.shape == (0, 3)


def test_mesh_method_is_checked() -> None:
    with pytest.raises(ValueError, match="method must be one of 'auto', 'earcut', 'delaunay'"):
        gs.mesh_from_geometry(shapely.box(0, 0, 1, 1), method="fan")
    # "auto" is earcut (a hard dependency): the same triangles.
    square = shapely.box(0, 0, 1, 1)
    for a, b in zip(gs.mesh_from_geometry(square), gs.mesh_from_geometry(square, method="earcut")):
        np.testing.assert_array_equal(a, b)


def test_segments_follow_the_polylines() -> None:
    lines = [np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 2.0]]), np.array([[3.0, 3.0]])]
    seg = gs.segments_from_polylines(lines, z=0.5)
    assert seg.shape == (2, 2, 3) and seg.dtype == np.float32
    np.testing.assert_array_equal(seg[1], [[1.0, 0.0, 0.5], [1.0, 2.0, 0.5]])
    assert gs.segments_from_polylines([]).shape == (0, 2, 3)


def test_segments_join_points_of_one_polyline_only() -> None:
    # Several polylines (single points and empty ones among them) in one call: each
    # segment joins consecutive points of its own polyline, never one polyline's end
    # to the next one's start, in order, with the points' float32 values.
    rng = np.random.default_rng(7)
    for _ in range(200):
        lines = [
            rng.normal(size=(int(rng.integers(0, 5)), 2)) for _ in range(int(rng.integers(0, 6)))
        ]
        z = float(rng.normal())
        expected = [
            [[*line[k], z], [*line[k + 1], z]] for line in lines for k in range(len(line) - 1)
        ]
        seg = gs.segments_from_polylines(lines, z=z)
        assert seg.dtype == np.float32 and seg.shape == (len(expected), 2, 3)
        np.testing.assert_array_equal(seg, np.asarray(expected, dtype=np.float32).reshape(-1, 2, 3))


def test_line_nodes_keep_their_row_count_padded_with_the_last_segment() -> None:
    assert gs.segment_capacity(100) == 125
    assert gs.segment_capacity(125, 125) == gs.segment_capacity(32, 125) == 125
    assert gs.segment_capacity(126, 125) == 158  # grows with headroom
    assert gs.segment_capacity(31, 125) == 39  # shrinks when far too big
    seg = gs.segments_from_polylines([np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 2.0]])])
    padded = gs.padded_segments(seg, 5)
    assert padded.shape == (5, 2, 3) and padded.dtype == np.float32
    np.testing.assert_array_equal(padded[:2], seg)
    np.testing.assert_array_equal(padded[2:], np.repeat(seg[-1:], 3, axis=0))
    assert gs.padded_segments(seg, 2) is seg
    with pytest.raises(ValueError, match="capacity must be at least the number of segments"):
        gs.padded_segments(seg, 1)
