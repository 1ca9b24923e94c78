"""Regions into arrays the scene draws: fill meshes (triangulation) and line segments.

- :func:`mesh_from_geometry`: a (Multi)Polygon into vertices and faces for
  ``add_mesh_simple``;
- :func:`segments_from_polylines`: polylines into the ``(N, 2, 3)`` array of
  ``add_line_segments``;
- :func:`segment_capacity` and :func:`padded_segments`: keep a line node's
  row count while its segments change, so it can be updated in place.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import mapbox_earcut
import numpy as np
import numpy.typing as npt
import shapely

__all__ = [
    "MESH_METHODS",
    "mesh_from_geometry",
    "padded_segments",
    "segment_capacity",
    "segments_from_polylines",
]

#: Triangulators of :func:`mesh_from_geometry`.
MESH_METHODS = ("auto", "earcut", "delaunay")
#: Headroom of a line node's row count over its segment count (see :func:`segment_capacity`).
_SEGMENT_HEADROOM = 1.25
#: A line node is rebuilt smaller when its segments fill less than this share of its rows.
_MIN_FILL = 0.25

Vertices = npt.NDArray[np.float32]
Faces = npt.NDArray[np.uint32]
Segments = npt.NDArray[np.float32]


def _empty_mesh() -> tuple[Vertices, Faces]:
    return np.zeros((0, 3), np.float32), np.zeros((0, 3), np.uint32)


def mesh_from_geometry(
    geometry: shapely.Geometry, z: float = 0.0, *, method: str = "auto"
) -> tuple[Vertices, Faces]:
    """Triangulate a (Multi)Polygon into a mesh for ``add_mesh_simple``.

    The triangles use the polygon's own vertices only, holes stay empty and
    the mesh covers exactly the polygon. Faces are counter-clockwise seen
    from +z.

    Parameters
    ----------
    geometry : shapely Polygon or MultiPolygon
    z : float
        Height of every vertex.
    method : {"auto", "earcut", "delaunay"}
        ``"earcut"`` (and ``"auto"``, the default): ear clipping by
        ``mapbox-earcut``, about ten times faster than ``"delaunay"``,
        shapely's constrained Delaunay triangulation (GEOS); a mesh only
        fills, so its triangles' shape does not matter.

    Returns
    -------
    vertices : ndarray, shape (V, 3), float32
    faces : ndarray, shape (F, 3), uint32

    Raises
    ------
    ValueError
        For an unknown ``method``.

    Examples
    --------
    >>> v, f = mesh_from_geometry(shapely.box(0, 0, 2, 1))
    >>> v.shape, f.shape
    ((4, 3), (2, 3))
    >>> mesh_from_geometry(shapely.Polygon())[1].shape
    (0, 3)
    >>> mesh_from_geometry(shapely.box(0, 0, 2, 1), method="fan")
    Traceback (most recent call last):
    ...
    ValueError: method must be one of 'auto', 'earcut', 'delaunay', got 'fan'
    """
    if method not in MESH_METHODS:
        valid = ", ".join(repr(m) for m in MESH_METHODS)
        raise ValueError(f"method must be one of {valid}, got {method!r}")
    if geometry.is_empty:
        return _empty_mesh()
    if method == "delaunay":
        xy, faces = _delaunay_mesh(geometry)
    else:
        xy, faces = _earcut_mesh(geometry)
    if len(faces) == 0:
        return _empty_mesh()
    corners = xy[faces]
    edge1 = corners[:, 1] - corners[:, 0]
    edge2 = corners[:, 2] - corners[:, 0]
    clockwise = edge1[:, 0] * edge2[:, 1] - edge1[:, 1] * edge2[:, 0] < 0
    faces[clockwise] = faces[clockwise][:, ::-1]
    vertices = np.empty((len(xy), 3), np.float32)
    vertices[:, :2] = xy
    vertices[:, 2] = z
    return vertices, faces.astype(np.uint32)


def _delaunay_mesh(
    geometry: shapely.Geometry,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.intp]]:
    """Vertices ``(V, 2)`` and faces ``(F, 3)`` by GEOS's constrained Delaunay triangulation."""
    # The coordinates of the triangle collection come 4 per triangle (closed rings).
    coords = shapely.get_coordinates(shapely.constrained_delaunay_triangles(geometry))
    flat = coords.reshape(-1, 4, 2)[:, :3].reshape(-1, 2)
    # Shared corners are bit-identical (the triangulation reuses the polygon's
    # vertices); a complex key makes the de-duplication a fast 1-D sort.
    unique, inverse = np.unique(flat[:, 0] + 1j * flat[:, 1], return_inverse=True)
    return np.column_stack([unique.real, unique.imag]), inverse.reshape(-1, 3)


def _earcut_mesh(
    geometry: shapely.Geometry,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.intp]]:
    """Vertices ``(V, 2)`` and faces ``(F, 3)`` by ear clipping (``mapbox-earcut``)."""
    xy, faces, offset = [], [], 0
    for polygon in shapely.get_parts(geometry):
        # Exterior first, then the holes; earcut wants open rings and their ends.
        rings = [shapely.get_coordinates(r)[:-1] for r in shapely.get_rings(polygon)]
        points = np.concatenate(rings)
        ends = np.cumsum([len(r) for r in rings]).astype(np.uint32)
        triangles = mapbox_earcut.triangulate_float64(points, ends).reshape(-1, 3)
        xy.append(points)
        faces.append(triangles.astype(np.intp) + offset)
        offset += len(points)
    return np.concatenate(xy), np.concatenate(faces)


def segments_from_polylines(polylines: Sequence[npt.ArrayLike], z: float = 0.0) -> Segments:
    """Turn polylines into the ``(N, 2, 3)`` segment array of ``add_line_segments``.

    Parameters
    ----------
    polylines : sequence of array_like, each shape (M, 2)
    z : float
        Height of every point.

    Examples
    --------
    >>> segments_from_polylines([[[0, 0], [1, 0], [1, 1]], [[5, 5]]]).shape
    (2, 2, 3)
    """
    arrays = [np.asarray(line, dtype=float).reshape(-1, 2) for line in polylines]
    arrays = [pts for pts in arrays if len(pts) >= 2]
    if not arrays:
        return np.zeros((0, 2, 3), np.float32)
    # All points in one array; a segment joins each point to the next one of
    # its own polyline (not a polyline's last point to the next one's first).
    pts = np.concatenate(arrays) if len(arrays) > 1 else arrays[0]
    starts = np.ones(len(pts) - 1, dtype=bool)
    starts[np.cumsum([len(a) for a in arrays[:-1]], dtype=np.intp) - 1] = False
    seg = np.empty((int(starts.sum()), 2, 3), np.float32)
    seg[:, 0, :2] = pts[:-1][starts]
    seg[:, 1, :2] = pts[1:][starts]
    seg[:, :, 2] = z
    return seg


def segment_capacity(n: int, capacity: int = 0) -> int:
    """Rows of a line node that is to show ``n`` segments and now holds ``capacity`` rows.

    The node keeps its row count while ``n`` fits and fills at least a quarter
    of it; otherwise it is rebuilt with a quarter of headroom. (In viser
    1.1.1 a line node's ``points`` can be updated in place, but an updated
    ``colors`` array renders wrong, so the row count must not change; see
    :func:`padded_segments`.)

    Examples
    --------
    >>> segment_capacity(100), segment_capacity(90, 125), segment_capacity(130, 125)
    (125, 125, 163)
    >>> segment_capacity(0), segment_capacity(20, 125)
    (0, 25)
    """
    if 0 < n <= capacity <= n / _MIN_FILL:
        return capacity
    return math.ceil(n * _SEGMENT_HEADROOM)


def padded_segments(segments: Segments, capacity: int) -> Segments:
    """Fill a ``(N, 2, 3)`` segment array up to ``capacity`` rows with copies of its last row.

    A repeated segment is drawn over itself, so the picture does not change.

    Examples
    --------
    >>> seg = segments_from_polylines([[[0, 0], [1, 0], [1, 1]]])
    >>> padded_segments(seg, 4)[:, 1, :2].tolist()
    [[1.0, 0.0], [1.0, 1.0], [1.0, 1.0], [1.0, 1.0]]
    """
    if not 0 < len(segments) <= capacity:
        raise ValueError(
            f"capacity must be at least the number of segments (> 0), got {capacity!r} "
            f"for {len(segments)} segments"
        )
    if capacity == len(segments):
        return segments
    pad = np.broadcast_to(segments[-1:], (capacity - len(segments), *segments.shape[1:]))
    return np.concatenate([segments, pad])
