"""Where the GUI puts things: the camera's fit, layer heights, the grid and the joint-space cube.

Pure geometry of the scene, in link-length units (heights and sizes "in
reaches" are multiplied by ``l1 + l2 + l3``). The workspace plane is
``z = 0`` with the base at the origin; the joint-space cube stands on the
plane to the right of the plane's fitted view. How things look is
:mod:`ftws.gui.style`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..names import FAILURE_TOLERANT, POST_FAILURE, PRE_FAILURE
from .constants import RAY_PARALLEL_TOL, REACH_TOL
from .style import CANDIDATES_LAYER, TOLERANCE_LAYER

__all__ = [
    "ARM_Z",
    "BASE_ASPECT",
    "BASE_SIZE",
    "BASE_Z",
    "CUBE_GAP",
    "CUBE_HALF",
    "CameraPose",
    "CubeFrame",
    "EDGE_LIFT",
    "FIT_MARGIN",
    "FOV_RAD",
    "GRID_CELL",
    "GRID_SECTION",
    "GRID_Z",
    "HANDLE_SCALE",
    "HANDLE_Z",
    "JOINT_LIFT",
    "JOINT_RIM_LIFT",
    "LOCKED_JOINT_Z",
    "MARKER_Z",
    "REFIT_RATIO",
    "TASK_STEP",
    "TASK_Z",
    "TICK_OFFSET",
    "TOLERANCE_EDGE_LIFT",
    "VIEWS",
    "camera_height",
    "camera_view",
    "cube_frame",
    "grid_extent",
    "layer_height",
    "needs_refit",
    "plane_edge",
    "plane_point",
]

#: Half the fitted view spans this many reaches: the disc the arm reaches, plus a margin.
FIT_MARGIN = 1.12
#: Vertical field of view of the camera.
FOV_RAD = math.radians(50.0)
#: The view (and the grid) is refitted when the reach changes by more than this factor.
REFIT_RATIO = 1.25

# -- heights above the plane, in reaches (WF on top of the regions) ---------------------

_LAYER_STEP = 0.001
#: Height of each region's layer: W0 on the plane, W1..W3 a step above each other, WF on top.
_LAYER_Z: dict[str, float] = {
    PRE_FAILURE: 0.0,
    **{name: _LAYER_STEP * (k + 1) for k, name in enumerate(POST_FAILURE)},
    FAILURE_TOLERANT: 0.005,
}
_CANDIDATE_Z = 0.006
#: The tolerance map covers the region fills (WF's included) and its cell edges
#: lie just above it, under WF's own edge.
_TOLERANCE_Z = 0.0053
#: The tolerance map's cell edges are drawn this much above its fill.
TOLERANCE_EDGE_LIFT = 0.0001
#: A region's boundary is drawn this much above its fill.
EDGE_LIFT = 0.0005
#: The grid lies this much below the plane (negative: under every layer).
GRID_Z = -0.002
#: The base marker (a triangle): its half-width, height over half-width, and height above the plane.
BASE_SIZE = 0.06
BASE_ASPECT = 1.7
BASE_Z = 0.008
#: Grid spacing in link-length units: fine lines (cells) and strong lines (sections).
GRID_CELL = 0.5
GRID_SECTION = 1.0
#: Tick labels sit this far beside their axis.
TICK_OFFSET = 0.03
#: The arm's links; its joint rims and dots sit at these multiples of it.
ARM_Z = 0.009
JOINT_RIM_LIFT = 1.1
JOINT_LIFT = 1.2
#: The clicked point's cross.
MARKER_Z = 0.01
#: A task drawn over the regions: its fills at TASK_Z, then its lines, a path's breaking
#: stretches and its points TASK_STEP above each other (over WF and the candidate arcs,
#: under the arm).
TASK_Z = 0.0071
TASK_STEP = 0.0003
#: The what-if's locked joint.
LOCKED_JOINT_Z = 0.0115
#: The end-effector handle: height and size.
HANDLE_Z = 0.012
HANDLE_SCALE = 0.22

# -- the joint-space cube, in reaches ------------------------------------------------------

#: Half the side of the joint-space cube.
CUBE_HALF = 0.85
#: Gap between the plane's fitted view and the cube.
CUBE_GAP = 0.45
#: The camera presets of the inspector's View buttons.
VIEWS = ("Workspace", "Joint space", "Both")
#: "Joint space": the eye's offset from the cube's centre, in half-sides.
_CUBE_EYE = (2.3, -3.9, 2.7)
#: "Both": the eye's direction from the middle of plane and cube, the distance
#: in widths of the pair (at a 90 degree view), and the height looked at in half-sides.
_BOTH_EYE = (0.0, -0.8, 0.6)
_BOTH_DISTANCE = 0.7
_BOTH_LOOK_Z = 0.5


def camera_height(
    reach: float, fov: float, aspect: float = 1.0, margin: float = FIT_MARGIN
) -> float:
    """Height above the base of a camera looking straight down that shows the whole reach.

    Parameters
    ----------
    reach : float
        ``l1 + l2 + l3``; the disc of this radius about the base must be in view.
    fov : float
        Vertical field of view in radians.
    aspect : float
        Width over height of the view; a tall view is fitted on its width.
    margin : float
        Half the fitted extent, in reaches.

    Examples
    --------
    >>> round(camera_height(4.0, math.radians(90)), 6)  # tan(45 deg) = 1
    4.48
    >>> camera_height(4.0, math.radians(90), aspect=0.5) > camera_height(4.0, math.radians(90))
    True
    """
    half = math.tan(fov / 2.0) * min(1.0, aspect)
    return margin * reach / half


def needs_refit(reach: float, fitted: float) -> bool:
    """Whether a view fitted to reach ``fitted`` must be refitted for ``reach``.

    Examples
    --------
    >>> needs_refit(4.0, 3.9), needs_refit(4.0, 2.0), needs_refit(4.0, 0.0)
    (False, True, True)
    """
    return not 1 / REFIT_RATIO < reach / max(fitted, REACH_TOL) < REFIT_RATIO


def layer_height(name: str, reach: float) -> float:
    """Height above the plane at which a layer is drawn (WF highest, candidate arcs above).

    The tolerance map (:data:`~ftws.gui.style.TOLERANCE_LAYER`) lies over every
    region fill, under WF's edge and the candidate arcs.

    Examples
    --------
    >>> layer_height("WF", 4.0) > layer_height("W3", 4.0) > layer_height("W0", 4.0)
    True
    >>> layer_height("candidates", 4.0) > layer_height("map", 4.0) > layer_height("WF", 4.0)
    True
    """
    if name == CANDIDATES_LAYER:
        return _CANDIDATE_Z * reach
    if name == TOLERANCE_LAYER:
        return _TOLERANCE_Z * reach
    return _LAYER_Z[name] * reach


def grid_extent(reach: float) -> int:
    """Half the side of the grid, in whole link-length units: the fitted view, rounded up.

    Examples
    --------
    >>> grid_extent(4.0)
    5
    """
    return math.ceil(reach * FIT_MARGIN)


@dataclass(frozen=True)
class CameraPose:
    """Where a camera is, what it looks at and which way is up (scene units).

    Attributes
    ----------
    position, look_at, up : tuple of 3 float
    """

    position: tuple[float, float, float]
    look_at: tuple[float, float, float]
    up: tuple[float, float, float]


def _xyz(values: npt.ArrayLike) -> tuple[float, float, float]:
    x, y, z = (float(v) for v in np.asarray(values, dtype=float))
    return (x, y, z)


@dataclass(frozen=True)
class CubeFrame:
    """Where the joint-space cube sits in the scene: ``xyz = center + q * scale``.

    Attributes
    ----------
    center : tuple of 3 float
    scale : float
        Scene units per radian.
    """

    center: tuple[float, float, float]
    scale: float

    def to_scene(self, q: npt.ArrayLike) -> npt.NDArray[np.float32]:
        """Map joint angles (radians, shape (..., 3)) into the scene."""
        return (np.asarray(self.center) + np.asarray(q, dtype=float) * self.scale).astype(
            np.float32
        )

    @property
    def half(self) -> float:
        """Half the cube's side in scene units (pi radians)."""
        return math.pi * self.scale


def cube_frame(reach: float, fit_margin: float = FIT_MARGIN) -> CubeFrame:
    """Place the cube to the right of the plane's fitted view, resting on the plane.

    Examples
    --------
    >>> f = cube_frame(4.0)
    >>> round(f.half, 6), f.center[2] == f.half
    (3.4, True)
    """
    half = CUBE_HALF * reach
    cx = (fit_margin + CUBE_GAP) * reach + half
    return CubeFrame(center=(cx, 0.0, half), scale=half / math.pi)


def plane_edge(reach: float) -> float:
    """The x beyond which a click lands on the joint-space cube's side, not on the plane.

    Examples
    --------
    >>> plane_edge(4.0) > FIT_MARGIN * 4.0
    True
    """
    cube = cube_frame(reach)
    return cube.center[0] - cube.half


def plane_point(origin: npt.ArrayLike, direction: npt.ArrayLike) -> tuple[float, float] | None:
    """Where a click's ray meets the plane ``z = 0``; ``None`` if it runs along it or away.

    Parameters
    ----------
    origin, direction : array_like, shape (3,)
        The ray from the camera, as viser reports a click.

    Examples
    --------
    >>> plane_point((1.0, 2.0, 5.0), (0.0, 0.0, -1.0))
    (1.0, 2.0)
    >>> plane_point((1.0, 2.0, 5.0), (0.0, 0.0, 1.0)) is None  # looking away from the plane
    True
    """
    o = np.asarray(origin, dtype=float)
    d = np.asarray(direction, dtype=float)
    if abs(d[2]) < RAY_PARALLEL_TOL:
        return None
    t = -o[2] / d[2]
    if t < 0:
        return None
    hit = o + t * d
    return (float(hit[0]), float(hit[1]))


def camera_view(name: str, reach: float, fov: float, aspect: float = 1.0) -> CameraPose:
    """The camera of a View button: the plane from above, the cube, or both side by side.

    Parameters
    ----------
    name : {"Workspace", "Joint space", "Both"}
    reach : float
    fov : float
        The camera's vertical field of view, radians.
    aspect : float
        Width over height of the view.

    Raises
    ------
    ValueError
        For a name not in :data:`VIEWS`.

    Examples
    --------
    >>> camera_view("Workspace", 4.0, math.radians(90)).up
    (0.0, 1.0, 0.0)
    >>> camera_view("Side", 4.0, 1.0)
    Traceback (most recent call last):
    ...
    ValueError: view must be one of Workspace, Joint space, Both, got 'Side'
    """
    if name not in VIEWS:
        raise ValueError(f"view must be one of {', '.join(VIEWS)}, got {name!r}")
    if name == "Workspace":
        height = camera_height(reach, fov, aspect)
        return CameraPose((0.0, 0.0, height), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    cube = cube_frame(reach)
    c = np.asarray(cube.center)
    if name == "Joint space":
        eye = c + cube.half * np.array(_CUBE_EYE)
        look = c
    else:  # the plane and the cube side by side, seen from the front and above
        left, right = -FIT_MARGIN * reach, c[0] + cube.half
        look = np.array([(left + right) / 2, 0.0, _BOTH_LOOK_Z * cube.half])
        distance = _BOTH_DISTANCE * (right - left) / (math.tan(fov / 2) * min(1.0, aspect))
        eye = look + distance * np.array(_BOTH_EYE)
    return CameraPose(_xyz(eye), _xyz(look), (0.0, 0.0, 1.0))
