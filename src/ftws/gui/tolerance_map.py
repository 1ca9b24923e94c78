"""The tolerance-map layer: W0's cells by how many failures they survive, ready to draw.

The core's :func:`ftws.tolerance.tolerance_map` partitions W0 into cells, one
per set ``S`` of joints of the failure set F whose failure every point of the
cell survives. The GUI colours a cell by ``|S|``, from 0 (lost after any
failure) to ``|F|`` (WF), on :func:`ftws.palette.tolerance_colors`' ramp:
:func:`tolerance_layer` turns a map into one fill mesh per ``|S|`` and the
cells' boundaries as segments. The per-joint failure probabilities the user
types are checked by the core (:func:`ftws.probabilities.failure_weights`);
:func:`probability_error` gives its message for the GUI to show, and
:func:`point_survival` what the readout says of a clicked point.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import shapely

from ..names import N_JOINTS
from ..palette import tolerance_colors
from ..probabilities import failure_weights
from ..tolerance import ToleranceMap, tolerance_map
from ..workspace import Workspace
from .meshes import mesh_from_geometry, segments_from_polylines

__all__ = [
    "PointSurvival",
    "ToleranceLayer",
    "point_survival",
    "probability_error",
    "tolerance_layer",
]

Vertices = npt.NDArray[np.float32]
Faces = npt.NDArray[np.uint32]


@dataclass(frozen=True, eq=False)
class ToleranceLayer:
    """The tolerance map of one workspace, ready to draw.

    Attributes
    ----------
    tolerance_map : ToleranceMap
        The core's map (exact cell areas, polygons, the failure set).
    fills : tuple of (vertices, faces)
        Entry ``k`` is one mesh of every cell whose points survive exactly
        ``k`` failures, ``k = 0 .. |F|`` (empty arrays where there is none).
    colors : tuple of str
        ``"#RRGGBB"`` of each entry of ``fills`` (:func:`ftws.palette.tolerance_colors`).
    edges : ndarray, shape (N, 2, 3)
        The cells' boundaries as line segments.
    """

    tolerance_map: ToleranceMap
    fills: tuple[tuple[Vertices, Faces], ...]
    colors: tuple[str, ...]
    edges: npt.NDArray[np.float32]

    @property
    def failures(self) -> tuple[int, ...]:
        """The failure set F the cells are counted against."""
        return self.tolerance_map.failures


def _joined(meshes: Sequence[tuple[Vertices, Faces]]) -> tuple[Vertices, Faces]:
    """One mesh of several (vertex indices shifted)."""
    vertices = [v for v, _ in meshes]
    faces, offset = [], 0
    for v, f in meshes:
        faces.append(f + np.uint32(offset))
        offset += len(v)
    return (
        np.concatenate([np.zeros((0, 3), np.float32), *vertices]),
        np.concatenate([np.zeros((0, 3), np.uint32), *faces]),
    )


def tolerance_layer(ws: Workspace) -> ToleranceLayer:
    """The tolerance map of ``ws`` as meshes by the number of failures survived, and edges.

    Examples
    --------
    >>> import ftws
    >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)], failures=(1, 3))
    >>> layer = tolerance_layer(ws)
    >>> len(layer.fills), layer.colors[-1], layer.edges.shape[1:]
    (3, '#fde725', (2, 3))
    """
    tm = tolerance_map(ws)
    n = len(tm.failures)
    by_count: list[list[tuple[Vertices, Faces]]] = [[] for _ in range(n + 1)]
    outlines = []
    for cell in tm.cells.values():
        if cell.geometry.is_empty:
            continue
        by_count[len(cell.survives)].append(mesh_from_geometry(cell.geometry))
        for ring in shapely.get_parts(shapely.boundary(cell.geometry)):
            outlines.append(shapely.get_coordinates(ring))
    return ToleranceLayer(
        tolerance_map=tm,
        fills=tuple(_joined(meshes) for meshes in by_count),
        colors=tolerance_colors(n),
        edges=segments_from_polylines(outlines),
    )


def probability_error(failures: Sequence[int], failure_probability: Sequence[float]) -> str:
    """The core's message for bad per-joint failure probabilities, ``""`` for good ones.

    Examples
    --------
    >>> probability_error((1, 2, 3), (0.1, 0.1, 0.1))
    ''
    >>> probability_error((1, 2, 3), (0.1, -0.2, 0.1))
    'failure_probability[1] (joint 2) must be >= 0, got -0.2'
    >>> probability_error((), (0.1, 0.1, 0.1))
    'failures is empty: with no joint that may fail, the probability of surviving a failure is undefined'
    """  # noqa: E501
    try:
        failure_weights(failures, failure_probability)
    except (TypeError, ValueError) as exc:
        return str(exc)
    return ""


@dataclass(frozen=True)
class PointSurvival:
    """What a point survives (see :func:`point_survival`).

    Attributes
    ----------
    in_w0 : bool
        Whether the point is reachable at all before a failure.
    survives : frozenset of int
        The joints of F whose failure it survives (empty outside W0).
    n_failures : int
        ``|F|``.
    probability : float or None
        The probability that it stays reachable after one failure of F, or
        None when the probabilities are bad (then ``error`` says why).
    error : str
        The core's message for bad probabilities, or ``""``.
    """

    in_w0: bool
    survives: frozenset[int]
    n_failures: int
    probability: float | None
    error: str = ""


def point_survival(
    ws: Workspace, point: Sequence[float], failure_probability: Sequence[float]
) -> PointSurvival:
    """The failures ``point`` survives and its survival probability (exact membership tests).

    Examples
    --------
    >>> import ftws
    >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> s = point_survival(ws, (3.0, 0.0), (0.5, 0.25, 0.25))
    >>> sorted(s.survives), round(s.probability, 6)
    ([1, 2], 0.8)
    """
    xy = np.asarray([[float(point[0]), float(point[1])]])
    in_w0 = bool(ws.contains("W0", xy)[0])
    row = ws.tolerated(xy)[0]
    survives = frozenset(j + 1 for j in range(N_JOINTS) if row[j])
    error = probability_error(ws.robot.failures, failure_probability)
    probability = None if error else float(ws.survival(xy, failure_probability)[0])
    return PointSurvival(in_w0, survives, len(ws.robot.failures), probability, error)
