"""Pure state and logic behind the ``ftws-gui`` browser app (no viser here).

The GUI is an edge of the package, so angles here are in **degrees**, as the
user types them; they turn into radians once, inside :func:`ftws.compute`.
This module holds everything worth testing without a browser:

- :class:`Design`, the robot being edited, with its JSON round trip and the
  checks a loaded file must pass (:func:`design_from_json`, :func:`check_design`);
- :func:`clamp_design`, which keeps artificial limits inside physical ones and
  says what it changed;
- :data:`PRESETS`, the paper's examples;
- :class:`LatestWorker`, the coalescing "latest wins" worker with its timings;
- :func:`build_frame`, which computes a design and converts the regions into
  triangle meshes and line segments ready to send (:func:`mesh_from_geometry`,
  :func:`segments_from_polylines`);
- the readout, legend and membership text (:func:`readout_markdown`,
  :func:`legend_markdown`, :func:`membership_markdown`).
"""

from __future__ import annotations

import dataclasses
import json
import math
import threading
import time
import traceback
from collections import OrderedDict
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Generic, TypeVar

import numpy as np
import numpy.typing as npt
import shapely

try:  # optional: a faster triangulator for the fill meshes (see mesh_from_geometry)
    import mapbox_earcut as _earcut
except ImportError:
    _earcut = None

from .kinematics import joint_positions
from .palette import CANDIDATE_COLOR
from .regions import Region
from .robot import N_JOINTS, REGION_NAMES
from .workspace import Workspace, compute

__all__ = [
    "ANGLE_RANGE_DEG",
    "ANGLE_STEP_DEG",
    "BUSY_DELAY_S",
    "CANDIDATES_LAYER",
    "DESIGN_FORMAT",
    "DESIGN_VERSION",
    "Design",
    "Frame",
    "LINK_RANGE",
    "LINK_STEP",
    "LAYER_NAMES",
    "LatestWorker",
    "Layer",
    "LayerCache",
    "PRESETS",
    "UpdateRequest",
    "WorkerStats",
    "arm_q_deg",
    "build_frame",
    "camera_height",
    "check_design",
    "clamp_design",
    "design_from_dict",
    "default_physical",
    "design_from_json",
    "hex_to_rgb",
    "LayerStyle",
    "layer_styles",
    "layer_height",
    "legend_markdown",
    "membership_markdown",
    "mesh_from_geometry",
    "percentile",
    "readout_markdown",
    "padded_segments",
    "segment_capacity",
    "segments_from_polylines",
    "split_threshold_scan",
    "with_artificial",
    "with_failure",
    "with_link",
    "with_physical",
]

# -- named constants of the GUI ------------------------------------------------

#: Range and step of the link-length controls (link-length units).
LINK_RANGE = (0.1, 5.0)
LINK_STEP = 0.01
#: Range and step of every joint-limit range control, in degrees.
ANGLE_RANGE_DEG = (-180.0, 180.0)
ANGLE_STEP_DEG = 0.5
#: A computation running longer than this shows the busy indicator (seconds).
BUSY_DELAY_S = 0.1
#: The toggleable layers: the regions, then the candidate arcs.
CANDIDATES_LAYER = "candidates"
LAYER_NAMES = (*REGION_NAMES, CANDIDATES_LAYER)
#: Tag and version written into saved design files.
DESIGN_FORMAT = "ftws-design"
DESIGN_VERSION = 1
#: Colour of the candidate arcs (the export draws its legend entry in this grey).
_CANDIDATE_COLOR = CANDIDATE_COLOR
#: Browser fills are the export's ``fill_alpha`` times this (capped at 1).
_FILL_BOOST = 1.5
#: Boundary thickness in screen pixels: regions, WF, candidate arcs.
_LINE_PX = 2.0
_WF_LINE_PX = 3.5
_CANDIDATE_LINE_PX = 1.0
#: Half-width of the physical range offered when a joint's checkbox is ticked (degrees).
_DEFAULT_PHYSICAL_DEG = 170.0
#: Triangulators of :func:`mesh_from_geometry`.
_MESH_METHODS = ("auto", "earcut", "delaunay")
#: Regions whose drawing data a :class:`LayerCache` keeps.
_LAYER_CACHE_SIZE = 48
#: Headroom of a line node's row count over its segment count (see :func:`segment_capacity`).
_SEGMENT_HEADROOM = 1.25
#: Timings a worker keeps per list (the newest).
_MAX_SAMPLES = 10_000
#: Height of each layer above the plane, in units of the reach; WF sits on top.
_LAYER_Z = {"W0": 0.000, "W1": 0.001, "W2": 0.002, "W3": 0.003, "WF": 0.005}
_CANDIDATE_Z = 0.006

Pair = tuple[float, float]


# -- the design ----------------------------------------------------------------


@dataclass(frozen=True)
class Design:
    """A planar 3R design as the GUI edits it (angles in degrees).

    Attributes
    ----------
    links : tuple of 3 float
        Link lengths ``(l1, l2, l3)``.
    artificial : tuple of 3 (lo, hi)
        Artificial limits per joint, in degrees.
    physical : tuple of 3 ((lo, hi) or None)
        Physical limits per joint in degrees, ``None`` for a free joint.
    failures : tuple of int
        The failure-prone joints, a sorted subset of ``(1, 2, 3)``.

    Examples
    --------
    >>> d = PRESETS["Fig. 1"]
    >>> design_from_json(d.to_json()) == d
    True
    """

    links: tuple[float, float, float]
    artificial: tuple[Pair, Pair, Pair]
    physical: tuple[Pair | None, Pair | None, Pair | None] = (None, None, None)
    failures: tuple[int, ...] = (1, 2, 3)

    @classmethod
    def from_values(
        cls,
        links: Sequence[float],
        artificial: Sequence[Sequence[float]],
        physical: Sequence[Sequence[float] | None] | None = None,
        failures: Sequence[int] = (1, 2, 3),
    ) -> Design:
        """Build a design from plain sequences (no range checks; see :func:`check_design`).

        Examples
        --------
        >>> Design.from_values([1, 1, 1], [(-10, 10)] * 3).physical
        (None, None, None)
        """
        phys = [None] * N_JOINTS if physical is None else list(physical)
        return cls(
            links=_triple(float(x) for x in links),
            artificial=_triple((float(a[0]), float(a[1])) for a in artificial),
            physical=_triple(None if b is None else (float(b[0]), float(b[1])) for b in phys),
            failures=tuple(sorted({int(j) for j in failures})),
        )

    @property
    def reach(self) -> float:
        """``l1 + l2 + l3``."""
        return float(sum(self.links))

    def compute_kwargs(self) -> dict[str, object]:
        """Keyword arguments for :func:`ftws.compute` (degrees, as it expects)."""
        physical = None if all(b is None for b in self.physical) else list(self.physical)
        return {
            "links": self.links,
            "artificial": list(self.artificial),
            "physical": physical,
            "failures": self.failures,
        }

    def to_dict(self) -> dict[str, object]:
        """Return the design as plain JSON data, tagged with its format and version."""
        return {
            "format": DESIGN_FORMAT,
            "version": DESIGN_VERSION,
            "links": list(self.links),
            "artificial": [list(a) for a in self.artificial],
            "physical": [None if b is None else list(b) for b in self.physical],
            "failures": list(self.failures),
        }

    def to_json(self) -> str:
        """Return the design as an indented JSON document."""
        return json.dumps(self.to_dict(), indent=2) + "\n"


def _triple(values: object) -> tuple:  # type: ignore[type-arg]
    out = tuple(values)  # type: ignore[call-overload]
    if len(out) != N_JOINTS:
        raise ValueError(f"expected {N_JOINTS} entries (one per joint), got {len(out)}")
    return out


def _number(value: object, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{name} must be a number, got {value!r}")
    out = float(value)
    if not math.isfinite(out):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return out


def _pair(value: object, name: str) -> Pair:
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise ValueError(f"{name} must be a pair [lo, hi] in degrees, got {value!r}")
    return (_number(value[0], f"{name}[0]"), _number(value[1], f"{name}[1]"))


def _joint_list(data: Mapping[str, object], key: str) -> list[object]:
    value = data[key]
    if not isinstance(value, (list, tuple)) or len(value) != N_JOINTS:
        raise ValueError(f"{key} must be a list of {N_JOINTS} entries, got {value!r}")
    return list(value)


def design_from_dict(data: object) -> Design:
    """Read a design from plain data, checking its structure and the GUI's ranges.

    Accepts the dict written by :meth:`Design.to_dict` and also the ``"robot"``
    entry of :meth:`ftws.Workspace.summary` (no ``format`` key).

    Raises
    ------
    ValueError
        Naming the field, for a missing key, a wrong type or a value outside
        the ranges of the GUI's controls.

    Examples
    --------
    >>> design_from_dict({"links": [1, 2, 1], "artificial": [[-1, 1]] * 3}).failures
    (1, 2, 3)
    >>> design_from_dict({"links": [1, 2], "artificial": [[-1, 1]] * 3})
    Traceback (most recent call last):
    ...
    ValueError: links must be a list of 3 entries, got [1, 2]
    """
    if not isinstance(data, Mapping):
        raise ValueError(f"a design must be a JSON object, got {type(data).__name__}")
    fmt = data.get("format", DESIGN_FORMAT)
    if fmt != DESIGN_FORMAT:
        raise ValueError(f"format must be {DESIGN_FORMAT!r}, got {fmt!r}")
    version = data.get("version", DESIGN_VERSION)
    if version != DESIGN_VERSION:
        raise ValueError(f"version must be {DESIGN_VERSION}, got {version!r}")
    for key in ("links", "artificial"):
        if key not in data:
            raise ValueError(f"design is missing the key {key!r}")
    links = [_number(v, f"links[{k}]") for k, v in enumerate(_joint_list(data, "links"))]
    artificial = [
        _pair(v, f"artificial[{k}]") for k, v in enumerate(_joint_list(data, "artificial"))
    ]
    physical: list[Pair | None] = [None] * N_JOINTS
    if data.get("physical") is not None:
        physical = [
            None if v is None else _pair(v, f"physical[{k}]")
            for k, v in enumerate(_joint_list(data, "physical"))
        ]
    failures_raw = data.get("failures", [1, 2, 3])
    if not isinstance(failures_raw, (list, tuple)):
        raise ValueError(f"failures must be a list of joints (1, 2, 3), got {failures_raw!r}")
    for joint in failures_raw:
        if isinstance(joint, bool) or joint not in (1, 2, 3):
            raise ValueError(f"failures: unknown joint {joint!r}; valid joints are 1, 2, 3")
    design = Design.from_values(links, artificial, physical, failures_raw)
    check_design(design)
    return design


def design_from_json(text: str | bytes) -> Design:
    """Parse a saved design file (see :func:`design_from_dict`).

    Examples
    --------
    >>> design_from_json("[1, 2")
    Traceback (most recent call last):
    ...
    ValueError: design file is not valid JSON: Expecting ',' delimiter at line 1 column 6
    """
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        raise ValueError(
            f"design file is not valid JSON: {err.msg} at line {err.lineno} column {err.colno}"
        ) from None
    return design_from_dict(data)


def check_design(design: Design) -> Design:
    """Check that a design fits the GUI's controls; return it unchanged.

    The engine checks the rest (positive lengths, artificial inside physical).

    Raises
    ------
    ValueError
        For a link outside :data:`LINK_RANGE`, an angle outside
        :data:`ANGLE_RANGE_DEG` or a range with ``lo > hi``.

    Examples
    --------
    >>> check_design(Design.from_values([1, 9, 1], [(-1, 1)] * 3))
    Traceback (most recent call last):
    ...
    ValueError: links[1] (l2) must lie in [0.1, 5], got 9.0
    """
    lo_len, hi_len = LINK_RANGE
    for k, length in enumerate(design.links):
        if not lo_len <= length <= hi_len:
            raise ValueError(
                f"links[{k}] (l{k + 1}) must lie in [{lo_len:g}, {hi_len:g}], got {length!r}"
            )
    lo_deg, hi_deg = ANGLE_RANGE_DEG
    ranges = [("artificial", k, a) for k, a in enumerate(design.artificial)]
    ranges += [("physical", k, b) for k, b in enumerate(design.physical) if b is not None]
    for kind, k, (lo, hi) in ranges:
        if not lo_deg <= lo <= hi <= hi_deg:
            raise ValueError(
                f"{kind}[{k}] (joint {k + 1}) must satisfy {lo_deg:g} <= lo <= hi <= "
                f"{hi_deg:g} degrees, got lo={lo!r}, hi={hi!r}"
            )
    return design


def clamp_design(design: Design) -> tuple[Design, str]:
    """Keep link lengths in range and artificial limits inside physical ones.

    Returns
    -------
    design : Design
        The clamped design (the same object when nothing changed).
    message : str
        What was clamped, one sentence per joint or link; ``""`` when nothing was.

    Examples
    --------
    >>> d = Design.from_values([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)],
    ...                        [None, None, (-120, 120)])
    >>> clamped, message = clamp_design(d)
    >>> clamped.artificial[2], message
    ((-120.0, 120.0), 'Joint 3: artificial limits clamped to [-120°, 120°] to stay inside its physical limits [-120°, 120°].')
    """  # noqa: E501
    notes: list[str] = []
    lo_len, hi_len = LINK_RANGE
    links = list(design.links)
    for k, length in enumerate(links):
        clipped = min(max(length, lo_len), hi_len)
        if clipped != length:
            notes.append(
                f"Link {k + 1}: length clamped to {clipped:g} (range {lo_len:g}–{hi_len:g})."
            )
            links[k] = clipped
    artificial = list(design.artificial)
    for k, (a, b) in enumerate(zip(design.artificial, design.physical, strict=True)):
        if b is None:
            continue
        lo, hi = min(max(a[0], b[0]), b[1]), min(max(a[1], b[0]), b[1])
        if (lo, hi) != a:
            notes.append(
                f"Joint {k + 1}: artificial limits clamped to [{lo:g}°, {hi:g}°] to stay inside "
                f"its physical limits [{b[0]:g}°, {b[1]:g}°]."
            )
            artificial[k] = (lo, hi)
    if not notes:
        return design, ""
    out = dataclasses.replace(design, links=_triple(links), artificial=_triple(artificial))
    return out, " ".join(notes)


def with_link(design: Design, joint: int, length: float) -> Design:
    """Return the design with link ``joint`` (1-based) set to ``length``."""
    links = list(design.links)
    links[joint - 1] = float(length)
    return dataclasses.replace(design, links=_triple(links))


def with_artificial(design: Design, joint: int, limits: Sequence[float]) -> Design:
    """Return the design with the artificial limits of ``joint`` (1-based) set, in degrees."""
    art = list(design.artificial)
    art[joint - 1] = (float(limits[0]), float(limits[1]))
    return dataclasses.replace(design, artificial=_triple(art))


def with_physical(design: Design, joint: int, limits: Sequence[float] | None) -> Design:
    """Return the design with the physical limits of ``joint`` set (``None``: a free joint)."""
    phys = list(design.physical)
    phys[joint - 1] = None if limits is None else (float(limits[0]), float(limits[1]))
    return dataclasses.replace(design, physical=_triple(phys))


def with_failure(design: Design, joint: int, may_fail: bool) -> Design:
    """Return the design with ``joint`` added to or removed from the failure set.

    Examples
    --------
    >>> with_failure(PRESETS["Fig. 1"], 2, False).failures
    (1, 3)
    """
    fails = set(design.failures)
    if may_fail:
        fails.add(joint)
    else:
        fails.discard(joint)
    return dataclasses.replace(design, failures=tuple(sorted(fails)))


def default_physical(artificial: Sequence[float]) -> Pair:
    """Return the physical range first offered for a joint: ``+-170`` deg, widened to hold A.

    Examples
    --------
    >>> default_physical((-11, 11)), default_physical((-175, 0))
    ((-170.0, 170.0), (-175.0, 170.0))
    """
    lo_deg, hi_deg = ANGLE_RANGE_DEG
    lo = max(lo_deg, min(float(artificial[0]), -_DEFAULT_PHYSICAL_DEG))
    hi = min(hi_deg, max(float(artificial[1]), _DEFAULT_PHYSICAL_DEG))
    return (lo, hi)


def camera_height(reach: float, fov: float, aspect: float = 1.0, margin: float = 1.12) -> float:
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


def arm_q_deg(design: Design) -> tuple[float, float, float]:
    """Return a configuration inside the artificial limits, their midpoints, in degrees."""
    return _triple((lo + hi) / 2.0 for lo, hi in design.artificial)


# -- presets -------------------------------------------------------------------

_PAPER_LINKS = (1.0, 2.0, 1.0)
#: Half-width of A3 for Fig. 2(b). WF splits into two pieces below about
#: 98.36 degrees; scanning A3 = +-95, +-90, ... (see :func:`split_threshold_scan`)
#: gives two pieces from +-95 on, and +-90 shows a clear gap between them.
_FIG2B_A3_DEG = 90.0

PRESETS: dict[str, Design] = {
    "Fig. 1": Design.from_values(_PAPER_LINKS, [(-11, 11), (-100, 100), (-150, 150)]),
    "Fig. 2(a)": Design.from_values(_PAPER_LINKS, [(-11, 11), (-100, 100), (-100, 100)]),
    "Fig. 2(b)": Design.from_values(
        _PAPER_LINKS, [(-11, 11), (-100, 100), (-_FIG2B_A3_DEG, _FIG2B_A3_DEG)]
    ),
    "Equal links": Design.from_values((1.0, 1.0, 1.0), [(-11, 11), (-100, 100), (-150, 150)]),
}
"""The paper's examples (Section IV) and an equal-link variant, by button label."""


def split_threshold_scan(
    half_widths: Sequence[float] = (95, 90, 85, 80),
) -> dict[float, int]:
    """Pieces of WF for the Fig. 2(a) robot with ``A3 = +-half_width`` degrees.

    This is how the Fig. 2(b) preset was chosen.

    Examples
    --------
    >>> split_threshold_scan((100, 95, 90))
    {100: 1, 95: 2, 90: 2}
    """
    out = {}
    for half in half_widths:
        ws = compute(_PAPER_LINKS, [(-11, 11), (-100, 100), (-half, half)])
        out[half] = ws.components("WF")
    return out


# -- colours and geometry conversion ------------------------------------------


def hex_to_rgb(color: str) -> tuple[int, int, int]:
    """``"#RRGGBB"`` to an ``(r, g, b)`` tuple of ints.

    Examples
    --------
    >>> hex_to_rgb("#ff8000")
    (255, 128, 0)
    """
    text = color.lstrip("#")
    if len(text) != 6:
        raise ValueError(f"color must be '#RRGGBB', got {color!r}")
    return (int(text[0:2], 16), int(text[2:4], 16), int(text[4:6], 16))


@dataclass(frozen=True)
class LayerStyle:
    """How the GUI draws one layer.

    Attributes
    ----------
    color : str
        Fill (and legend) colour, ``"#RRGGBB"``.
    edge_color : str
        Boundary colour.
    fill_opacity : float
        Opacity of the fill in the browser (0 to 1).
    line_px : float
        Boundary thickness in screen pixels.
    label : str
        Legend label.
    """

    color: str
    edge_color: str
    fill_opacity: float
    line_px: float
    label: str


def layer_styles() -> dict[str, LayerStyle]:
    """Return the style of every layer in :data:`LAYER_NAMES`, from ``export.REGION_STYLE``.

    The colours are the export's, so the browser and the PNG/SVG agree. The
    browser fills are a little stronger than the export's (a lit plane looks
    paler than paper), and WF gets the strongest fill and a thicker dark edge.

    Examples
    --------
    >>> styles = layer_styles()
    >>> styles["WF"].fill_opacity > max(styles[n].fill_opacity for n in ("W0", "W1", "W2", "W3"))
    True
    """
    from .export import REGION_STYLE

    styles = {}
    for name in REGION_NAMES:
        style = REGION_STYLE[name]
        alpha = float(style.get("fill_alpha", 0.1))
        styles[name] = LayerStyle(
            color=str(style["color"]),
            edge_color=str(style.get("edge_color", style["color"])),
            fill_opacity=min(1.0, alpha * _FILL_BOOST),
            line_px=_WF_LINE_PX if name == "WF" else _LINE_PX,
            label=str(style.get("label", name)),
        )
    styles[CANDIDATES_LAYER] = LayerStyle(
        color=_CANDIDATE_COLOR,
        edge_color=_CANDIDATE_COLOR,
        fill_opacity=0.0,
        line_px=_CANDIDATE_LINE_PX,
        label="candidate arcs",
    )
    return styles


def mesh_from_geometry(
    geometry: shapely.Geometry, z: float = 0.0, *, method: str = "auto"
) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.uint32]]:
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
        ``"delaunay"``: shapely's constrained Delaunay triangulation (GEOS).
        ``"earcut"``: ear clipping by the optional ``mapbox-earcut`` package,
        about ten times faster (a mesh only fills, so its triangles' shape
        does not matter). ``"auto"``: earcut when it is installed.

    Returns
    -------
    vertices : ndarray, shape (V, 3), float32
    faces : ndarray, shape (F, 3), uint32

    Raises
    ------
    ValueError
        For an unknown ``method``.
    ImportError
        For ``method="earcut"`` without ``mapbox-earcut``.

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
    if method not in _MESH_METHODS:
        valid = ", ".join(repr(m) for m in _MESH_METHODS)
        raise ValueError(f"method must be one of {valid}, got {method!r}")
    if method == "earcut" and _earcut is None:
        raise ImportError("method='earcut' needs the mapbox-earcut package")
    if geometry.is_empty:
        return np.zeros((0, 3), np.float32), np.zeros((0, 3), np.uint32)
    if method == "delaunay" or _earcut is None:
        xy, faces = _delaunay_mesh(geometry)
    else:
        xy, faces = _earcut_mesh(geometry)
    if len(faces) == 0:
        return np.zeros((0, 3), np.float32), np.zeros((0, 3), np.uint32)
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
    assert _earcut is not None
    xy, faces, offset = [], [], 0
    for polygon in shapely.get_parts(geometry):
        # Exterior first, then the holes; earcut wants open rings and their ends.
        rings = [shapely.get_coordinates(r)[:-1] for r in shapely.get_rings(polygon)]
        points = np.concatenate(rings)
        ends = np.cumsum([len(r) for r in rings]).astype(np.uint32)
        triangles = _earcut.triangulate_float64(points, ends).reshape(-1, 3)
        xy.append(points)
        faces.append(triangles.astype(np.intp) + offset)
        offset += len(points)
    return np.concatenate(xy), np.concatenate(faces)


def segments_from_polylines(
    polylines: Sequence[npt.ArrayLike], z: float = 0.0
) -> npt.NDArray[np.float32]:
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
    parts = []
    for line in polylines:
        pts = np.asarray(line, dtype=float).reshape(-1, 2)
        if len(pts) < 2:
            continue
        parts.append(np.stack([pts[:-1], pts[1:]], axis=1))
    if not parts:
        return np.zeros((0, 2, 3), np.float32)
    seg = np.concatenate(parts)
    return np.concatenate([seg, np.full((*seg.shape[:2], 1), z)], axis=2).astype(np.float32)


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
    if 0 < n <= capacity <= 4 * n:
        return capacity
    return math.ceil(n * _SEGMENT_HEADROOM)


def padded_segments(segments: npt.NDArray[np.float32], capacity: int) -> npt.NDArray[np.float32]:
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


# -- text ------------------------------------------------------------------------


def _swatch(color: str) -> str:
    return f'<span style="color:{color};font-size:1.25em">■</span>'


def legend_markdown(colors: Mapping[str, str] | None = None) -> str:
    """Write the layer legend: a coloured swatch and a description per layer.

    Parameters
    ----------
    colors : mapping of str to str, optional
        ``"#RRGGBB"`` per name of :data:`LAYER_NAMES`; by default from :func:`layer_styles`.

    Examples
    --------
    >>> print(legend_markdown(dict.fromkeys(LAYER_NAMES, "#000000")).splitlines()[0].rstrip())
    <span style="color:#000000;font-size:1.25em">■</span> **W0** pre-failure workspace
    """
    if colors is None:
        colors = {name: style.color for name, style in layer_styles().items()}
    descriptions = {
        "W0": "pre-failure workspace",
        "W1": "post-failure, joint 1 locked",
        "W2": "post-failure, joint 2 locked",
        "W3": "post-failure, joint 3 locked",
        "WF": "failure-tolerant workspace",
        CANDIDATES_LAYER: "candidate boundary arcs",
    }
    rows = [f"{_swatch(colors[name])} **{name}** {descriptions[name]}" for name in LAYER_NAMES]
    rows.append("Grid: 1 link-length unit per square (fine lines every 0.5); base at the origin.")
    return "  \n".join(rows)


def readout_markdown(ws: Workspace) -> str:
    """Areas and pieces of every region, WF as a share of W0, and split/empty warnings.

    Examples
    --------
    >>> text = readout_markdown(compute(**PRESETS["Fig. 2(b)"].compute_kwargs()))
    >>> "split into 2 pieces" in text
    True
    """
    lines = ["| region | area | pieces |", "|:--|--:|--:|"]
    for name in REGION_NAMES:
        lines.append(f"| {name} | {ws.area(name):.3f} | {ws.components(name)} |")
    w0 = ws.area("W0")
    share = 100.0 * ws.area("WF") / w0 if w0 > 0 else 0.0
    lines.append("")
    lines.append(f"**WF = {share:.1f} % of W0** (areas in length units²)")
    pieces = ws.components("WF")
    lines.append("")
    if pieces == 0:
        lines.append(
            "⚠ **WF is empty**: no point stays reachable after every failure in the failure set."
        )
    elif pieces > 1:
        lines.append(
            f"⚠ **WF is split into {pieces} pieces**: if the arm fails in one piece, the path "
            "to another cannot be planned a priori."
        )
    else:
        lines.append("✓ WF is one connected piece.")
    return "\n".join(lines)


def membership_markdown(ws: Workspace, xy: Sequence[float]) -> str:
    """Whether the point ``xy`` lies in each region (exact, via ``ws.contains``).

    Examples
    --------
    >>> ws = compute(**PRESETS["Fig. 1"].compute_kwargs())
    >>> membership_markdown(ws, (0.0, 0.0)).splitlines()[0]
    '**Point (0.000, 0.000)**  '
    """
    point = np.asarray([[float(xy[0]), float(xy[1])]])
    marks = []
    for name in REGION_NAMES:
        inside = bool(ws.contains(name, point)[0])
        marks.append(f"{name}: {'✓ in' if inside else '✗ out'}")
    head = f"**Point ({point[0, 0]:.3f}, {point[0, 1]:.3f})**"
    return head + "  \n" + " · ".join(marks)


# -- one computed frame -------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Layer:
    """One region ready to draw: its fill mesh and its boundary segments.

    Attributes
    ----------
    name : str
    vertices : ndarray, shape (V, 3)
    faces : ndarray, shape (F, 3)
    segments : ndarray, shape (N, 2, 3)
    """

    name: str
    vertices: npt.NDArray[np.float32]
    faces: npt.NDArray[np.uint32]
    segments: npt.NDArray[np.float32]


@dataclass(frozen=True)
class UpdateRequest:
    """What a GUI event asks the worker for.

    Attributes
    ----------
    design : Design
    note : str
        Shown in the status line with the result (e.g. what was clamped).
    candidates : bool
        Also convert the candidate arcs (only needed while they are shown).
    """

    design: Design
    note: str = ""
    candidates: bool = True


@dataclass(frozen=True, eq=False)
class Frame:
    """Everything one redraw sends, computed off the event thread.

    Attributes
    ----------
    request : UpdateRequest
    workspace : Workspace
    layers : dict of str to Layer
        Keyed by region name. With a :class:`LayerCache`, a region the engine
        did not recompute keeps the previous frame's ``Layer`` object.
    candidates : ndarray, shape (N, 2, 3)
        Candidate arcs of W0-W3 as segments (none unless ``request.candidates``).
        With a :class:`LayerCache`, the same array object while W0-W3 are unchanged.
    arm : ndarray, shape (4, 3)
        Base, elbows and tool point of the arm at :func:`arm_q_deg`.
    readout : str
        Markdown from :func:`readout_markdown`.
    compute_s : float
        Seconds spent in :func:`ftws.compute` and the conversion.
    engine_s : float
        The part of ``compute_s`` spent in :func:`ftws.compute`.
    """

    request: UpdateRequest
    workspace: Workspace
    layers: dict[str, Layer]
    candidates: npt.NDArray[np.float32]
    arm: npt.NDArray[np.float64]
    readout: str
    compute_s: float
    engine_s: float = 0.0

    @property
    def design(self) -> Design:
        """The design this frame shows."""
        return self.request.design


class LayerCache:
    """Drawing data of each region, kept while the engine returns the same ``Region`` object.

    :func:`ftws.compute` caches regions by the inputs each one depends on, so
    a region whose inputs did not change comes back as the *same Python
    object* (dragging A3 rebuilds only W0, W3 and WF). This cache keys the
    derived data (the :class:`Layer` with its fill mesh and boundary
    segments, and the candidate-arc segments) by that identity: an unchanged
    region costs nothing and gives back the very same arrays, which also
    tells the sender that its scene node is already up to date.

    Every entry holds a reference to its region, so its ``id`` cannot be
    reused by another object while the entry lives. Use one cache per worker
    (it is thread-safe, but two writers would only evict each other's data).

    Parameters
    ----------
    max_regions : int
        Regions remembered (least recently used first out).

    Attributes
    ----------
    builds : int
        Items computed (a mesh and segments of a region, or its candidate segments).
    hits : int
        Items served from the cache.

    Examples
    --------
    >>> cache = LayerCache()
    >>> ws = compute(**PRESETS["Fig. 1"].compute_kwargs())
    >>> cache.layer(ws, "W0") is cache.layer(ws, "W0"), cache.builds, cache.hits
    (True, 1, 1)
    """

    def __init__(self, max_regions: int = _LAYER_CACHE_SIZE) -> None:
        if max_regions < 1:
            raise ValueError(f"max_regions must be >= 1, got {max_regions!r}")
        self._max_regions = max_regions
        self._lock = threading.Lock()
        # id(region) -> (region, {what: value}); the region keeps the id valid.
        self._entries: OrderedDict[int, tuple[Region, dict[str, object]]] = OrderedDict()
        # The last candidate array, with the regions and resolution it joins.
        self._joined: tuple[tuple[Region, ...], float, npt.NDArray[np.float32]] | None = None
        self.builds = 0
        self.hits = 0

    def __len__(self) -> int:
        return len(self._entries)

    def _get(self, region: Region, what: str, build: Callable[[], object]) -> object:
        with self._lock:
            entry = self._entries.get(id(region))
            if entry is not None and entry[0] is region:
                self._entries.move_to_end(id(region))
                if what in entry[1]:
                    self.hits += 1
                    return entry[1][what]
        value = build()
        with self._lock:
            self.builds += 1
            entry = self._entries.get(id(region))
            if entry is None or entry[0] is not region:
                entry = (region, {})
                self._entries[id(region)] = entry
            entry[1][what] = value
            self._entries.move_to_end(id(region))
            while len(self._entries) > self._max_regions:
                self._entries.popitem(last=False)
        return value

    def layer(self, ws: Workspace, name: str) -> Layer:
        """The fill mesh and boundary segments of region ``name`` of ``ws``."""
        region = ws.regions[name]

        def build() -> Layer:
            vertices, faces = mesh_from_geometry(region.geometry)
            segments = segments_from_polylines(ws.boundary_polylines(name))
            return Layer(name, vertices, faces, segments)

        return self._get(region, "layer", build)  # type: ignore[return-value]

    def candidates(self, ws: Workspace, names: Sequence[str]) -> npt.NDArray[np.float32]:
        """Candidate arcs of the regions ``names`` of ``ws``, joined into one segment array.

        The same array object comes back while none of those regions changed.
        """
        regions = tuple(ws.regions[name] for name in names)
        with self._lock:
            joined = self._joined
        if (
            joined is not None
            and joined[1] == ws.max_error
            and len(joined[0]) == len(regions)
            and all(a is b for a, b in zip(joined[0], regions))
        ):
            return joined[2]
        # Candidate polylines are sampled at the workspace's resolution, which is
        # part of every region's engine cache key; keying on it too is only a guard.
        what = f"candidates:{ws.max_error!r}"
        parts = [
            self._get(
                region,
                what,
                lambda name=name: segments_from_polylines(ws.candidate_polylines(name)),
            )
            for name, region in zip(names, regions)
        ]
        out = np.concatenate([np.zeros((0, 2, 3), np.float32), *parts])  # type: ignore[list-item]
        with self._lock:
            self._joined = (regions, ws.max_error, out)
        return out


def build_frame(request: UpdateRequest, cache: LayerCache | None = None) -> Frame:
    """Compute a design and convert every region for drawing.

    Layer heights (``z``) are fractions of the reach so that WF draws above
    the others; the sender places each node at its height, so the layers
    themselves do not depend on the reach.

    Parameters
    ----------
    request : UpdateRequest
    cache : LayerCache, optional
        Reuse the drawing data of regions the engine did not recompute; the
        layers (and the candidate array) of those are then the same objects
        as in the previous frame. Without one, everything is converted.

    Raises
    ------
    ValueError
        From :func:`ftws.compute`, for a design the engine rejects.

    Examples
    --------
    >>> frame = build_frame(UpdateRequest(PRESETS["Fig. 1"]))
    >>> frame.layers["WF"].faces.shape[1], frame.arm.shape
    (3, (4, 3))
    """
    t0 = time.perf_counter()
    if cache is None:
        cache = LayerCache()
    design = request.design
    ws = compute(**design.compute_kwargs())  # type: ignore[arg-type]
    t1 = time.perf_counter()
    layers = {name: cache.layer(ws, name) for name in REGION_NAMES}
    if request.candidates:
        candidates = cache.candidates(ws, ("W0", "W1", "W2", "W3"))
    else:
        candidates = np.zeros((0, 2, 3), np.float32)
    q = np.deg2rad(np.asarray(arm_q_deg(design)))
    joints = np.asarray(joint_positions(np.asarray(design.links), q), dtype=float)
    arm = np.column_stack([joints, np.zeros(len(joints))])
    return Frame(
        request=request,
        workspace=ws,
        layers=layers,
        candidates=candidates,
        arm=arm,
        readout=readout_markdown(ws),
        compute_s=time.perf_counter() - t0,
        engine_s=t1 - t0,
    )


def layer_height(name: str, reach: float) -> float:
    """Height above the plane at which a layer is drawn (WF highest)."""
    if name == CANDIDATES_LAYER:
        return _CANDIDATE_Z * reach
    return _LAYER_Z[name] * reach


# -- the coalescing worker -------------------------------------------------------------


def percentile(values: Sequence[float], q: float) -> float:
    """Return the ``q``-th percentile (0-100) of ``values``; NaN when there are none.

    Examples
    --------
    >>> percentile([3.0, 1.0, 2.0], 50)
    2.0
    >>> percentile([], 95)
    nan
    """
    if len(values) == 0:
        return float("nan")
    return float(np.percentile(np.asarray(values, dtype=float), q))


@dataclass
class WorkerStats:
    """Counts and per-update timings of a :class:`LatestWorker` (seconds).

    Attributes
    ----------
    events : int
        Requests submitted.
    computations : int
        Requests actually computed (the others were superseded and dropped).
    errors : int
        Computations that raised (their message went to ``on_error``).
    latency_s : list of float
        Per published update: from the arrival of the *oldest* event it answers
        (a dropped event is answered by the next computation) to the end of
        publishing. This is what a user waits for.
    newest_latency_s : list of float
        Per published update: from the arrival of the request computed to the end
        of publishing.
    compute_s : list of float
        Per computation: time in ``compute``.
    publish_s : list of float
        Per computation: time in ``publish`` (or ``on_error``).
    """

    events: int = 0
    computations: int = 0
    errors: int = 0
    latency_s: list[float] = field(default_factory=list)
    newest_latency_s: list[float] = field(default_factory=list)
    compute_s: list[float] = field(default_factory=list)
    publish_s: list[float] = field(default_factory=list)

    @property
    def dropped(self) -> int:
        """Events superseded before they were computed."""
        return self.events - self.computations

    def median_latency(self) -> float:
        """Median of :attr:`latency_s`."""
        return percentile(self.latency_s, 50)

    def p95_latency(self) -> float:
        """95th percentile of :attr:`latency_s`."""
        return percentile(self.latency_s, 95)

    def summary(self) -> str:
        """Return a one-line report, times in milliseconds."""
        return (
            f"events={self.events} computations={self.computations} dropped={self.dropped} "
            f"errors={self.errors} latency median={1e3 * self.median_latency():.1f} ms "
            f"p95={1e3 * self.p95_latency():.1f} ms compute median="
            f"{1e3 * percentile(self.compute_s, 50):.1f} ms"
        )


Req = TypeVar("Req")
Res = TypeVar("Res")


class LatestWorker(Generic[Req, Res]):
    """One thread that always computes the newest request and drops stale ones.

    :meth:`submit` only stores the request and wakes the thread (a condition
    variable, no polling), so GUI callbacks return at once. While a
    computation runs, newer submissions overwrite each other in a single slot:
    after it finishes, only the newest is computed, and nothing queues behind
    a fast drag. Every result is published (the newest completed state is
    shown while dragging). Exceptions in ``compute`` or ``publish`` never end
    the thread: their message goes to ``on_error``.

    Parameters
    ----------
    compute : callable
        ``request -> result``, run on the worker thread.
    publish : callable
        ``result -> None``, run on the worker thread after ``compute``.
    on_error : callable
        ``(request, message) -> None`` when ``compute`` or ``publish`` raised.
    on_busy : callable, optional
        ``bool -> None``: ``True`` once a computation has run ``busy_delay_s``,
        ``False`` when that computation ends. One long-lived watchdog thread
        times it, so a computation starts no thread of its own.
    busy_delay_s : float
        See ``on_busy``; default :data:`BUSY_DELAY_S`.
    name : str
        Name of the thread.
    max_samples : int
        Timings kept per list in :attr:`stats` (the newest ones).

    Examples
    --------
    >>> out = []
    >>> worker = LatestWorker(lambda x: x * x, out.append, on_error=print)
    >>> worker.submit(3)
    >>> worker.wait_idle(5.0), out
    (True, [9])
    >>> worker.close()
    """

    def __init__(
        self,
        compute: Callable[[Req], Res],
        publish: Callable[[Res], None],
        *,
        on_error: Callable[[Req, str], None],
        on_busy: Callable[[bool], None] | None = None,
        busy_delay_s: float = BUSY_DELAY_S,
        name: str = "ftws-gui-worker",
        max_samples: int = _MAX_SAMPLES,
    ) -> None:
        self._compute = compute
        self._publish = publish
        self._on_error = on_error
        self._on_busy = on_busy
        self._busy_delay_s = busy_delay_s
        self._max_samples = max_samples
        self._cond = threading.Condition()
        self._pending: Req | None = None
        self._has_pending = False
        self._first_arrival = 0.0
        self._last_arrival = 0.0
        self._running = False
        self._closed = False
        self._stats = WorkerStats()
        # The computation in progress (numbered from 1; 0 when idle) and when it
        # started, for the busy watchdog; _busy_job is the one showing "busy".
        self._job = 0
        self._active_job = 0
        self._job_start = 0.0
        self._busy_lock = threading.Lock()
        self._busy_job = 0
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)
        self._watchdog: threading.Thread | None = None
        if on_busy is not None:
            self._watchdog = threading.Thread(
                target=self._watch_busy, name=f"{name}-busy", daemon=True
            )
            self._watchdog.start()
        self._thread.start()

    def submit(self, request: Req, arrival: float | None = None) -> None:
        """Make ``request`` the newest one (thread-safe, returns at once).

        Parameters
        ----------
        request : object
        arrival : float, optional
            ``time.perf_counter()`` when the event arrived; now by default.
        """
        now = time.perf_counter() if arrival is None else arrival
        with self._cond:
            if self._closed:
                return
            if not self._has_pending:
                self._first_arrival = now
            self._pending = request
            self._has_pending = True
            self._last_arrival = now
            self._stats.events += 1
            self._cond.notify_all()

    def wait_idle(self, timeout: float | None = None) -> bool:
        """Block until nothing is pending or running; ``False`` on timeout."""
        with self._cond:
            return self._cond.wait_for(
                lambda: not self._has_pending and not self._running, timeout=timeout
            )

    @property
    def stats(self) -> WorkerStats:
        """A copy of the counts and timings so far."""
        with self._cond:
            s = self._stats
            return WorkerStats(
                events=s.events,
                computations=s.computations,
                errors=s.errors,
                latency_s=list(s.latency_s),
                newest_latency_s=list(s.newest_latency_s),
                compute_s=list(s.compute_s),
                publish_s=list(s.publish_s),
            )

    def latency_summary(self) -> tuple[float, float, int]:
        """Median and 95th percentile of the update latency (seconds) and their count.

        Cheaper than ``stats`` (no copy of the timings), for a status line per update.
        """
        with self._cond:
            samples = np.asarray(self._stats.latency_s, dtype=float)
        if len(samples) == 0:
            return float("nan"), float("nan"), 0
        median, p95 = np.percentile(samples, [50, 95])
        return float(median), float(p95), len(samples)

    def reset_stats(self) -> None:
        """Forget counts and timings (for a benchmark's warm-up)."""
        with self._cond:
            self._stats = WorkerStats()

    def close(self, timeout: float = 5.0) -> None:
        """Stop the thread after the computation in progress, if any."""
        with self._cond:
            self._closed = True
            self._cond.notify_all()
        for thread in (self._thread, self._watchdog):
            if thread is not None and threading.current_thread() is not thread:
                thread.join(timeout)

    def _run(self) -> None:
        while True:
            with self._cond:
                self._cond.wait_for(lambda: self._has_pending or self._closed)
                if self._closed:
                    self._cond.notify_all()
                    return
                request = self._pending
                first, last = self._first_arrival, self._last_arrival
                self._pending = None
                self._has_pending = False
                self._running = True
                self._job += 1
                job = self._active_job = self._job
                self._job_start = time.perf_counter()
                if self._watchdog is not None:
                    self._cond.notify_all()
            self._process(request, first, last, job)  # type: ignore[arg-type]
            with self._cond:
                self._running = False
                self._cond.notify_all()

    def _process(self, request: Req, first: float, last: float, job: int) -> None:
        t0 = time.perf_counter()
        failed = False
        try:
            result = self._compute(request)
        except Exception as err:  # noqa: BLE001 - any engine error must reach the status line
            failed = True
            t1 = time.perf_counter()
            self._report(request, err)
        else:
            t1 = time.perf_counter()
            try:
                self._publish(result)
            except Exception as err:  # noqa: BLE001
                failed = True
                self._report(request, err)
        t2 = time.perf_counter()
        with self._busy_lock:
            with self._cond:
                self._active_job = 0
            if self._busy_job == job:
                self._busy_job = 0
                assert self._on_busy is not None
                self._safe_call(self._on_busy, False)
        with self._cond:
            s = self._stats
            s.computations += 1
            s.compute_s.append(t1 - t0)
            s.publish_s.append(t2 - t1)
            if failed:
                s.errors += 1
            else:
                s.latency_s.append(t2 - first)
                s.newest_latency_s.append(t2 - last)
            for samples in (s.compute_s, s.publish_s, s.latency_s, s.newest_latency_s):
                if len(samples) > self._max_samples:
                    del samples[: len(samples) - self._max_samples]

    def _watch_busy(self) -> None:
        """Show "busy" for a computation still running ``busy_delay_s`` after its start."""
        watched = 0  # the last job this thread has dealt with
        while True:
            with self._cond:
                while True:
                    if self._closed:
                        return
                    if self._active_job and self._active_job != watched:
                        remaining = self._job_start + self._busy_delay_s - time.perf_counter()
                        if remaining <= 0:
                            job = watched = self._active_job
                            break
                        self._cond.wait(remaining)
                    else:
                        self._cond.wait()  # woken when a computation starts or on close
            # Under _busy_lock, "still running" and the call to on_busy happen before
            # (or after) the worker's end-of-job check, so True never follows False.
            with self._busy_lock:
                with self._cond:
                    still_running = self._active_job == job
                if still_running:
                    self._busy_job = job
                    assert self._on_busy is not None
                    self._safe_call(self._on_busy, True)

    def _report(self, request: Req, err: Exception) -> None:
        if isinstance(err, ValueError):
            message = str(err)
        else:
            traceback.print_exception(err)
            message = f"{type(err).__name__}: {err}"
        self._safe_call(self._on_error, request, message)

    @staticmethod
    def _safe_call(func: Callable[..., None], *args: object) -> None:
        try:
            func(*args)
        except Exception:  # noqa: BLE001 - a broken sink must not end the worker
            traceback.print_exc()
