"""How the GUI draws things: the layers and their styles, colours, line widths, point sizes.

Region colours come from :mod:`ftws.palette` through ``export.REGION_STYLE``
(so the browser and the PNG/SVG figures agree); nothing here re-declares
them. Sizes given "in reaches" are multiplied by the robot's reach
``l1 + l2 + l3``; line widths are in screen pixels. Where things sit (heights,
the camera, the joint-space cube) is :mod:`ftws.gui.layout`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..names import FAILURE_TOLERANT, PRE_FAILURE, REGION_NAMES
from ..palette import (
    CANDIDATE_COLOR,
    REGION_COLORS,
    TASK_COLORS,
    TOLERANCE_EDGE_COLOR,
    WF_COLOR,
)

__all__ = [
    "AMBIENT_INTENSITY",
    "ARM_PX",
    "ARM_RGB",
    "AXIS_PX",
    "AXIS_RGB",
    "BAR_COVERED_COLOR",
    "BAR_OUTLINE_COLOR",
    "BAR_TRACK_COLOR",
    "BAR_UNCOVERED_COLOR",
    "CANDIDATES_LAYER",
    "CUBE_AXES_PX",
    "CUBE_BOX_PX",
    "CUBE_BOX_RGB",
    "CUBE_CA_PX",
    "CUBE_CA_RGB",
    "CUBE_CB_PX",
    "CUBE_CB_RGB",
    "CUBE_LABEL_SCALE",
    "CUBE_POSE_SIZE",
    "CUBE_POST_SIZE",
    "GRID_CELL_RGB",
    "GRID_SECTION_RGB",
    "INSIDE_PX",
    "INSIDE_RGB",
    "JOINT_RGB",
    "JOINT_RIM_SIZE",
    "JOINT_SIZE",
    "LAYER_NAMES",
    "LOCKED_JOINT_SIZE",
    "LOCK_PLANE_OPACITY",
    "LOCK_RGB",
    "LayerStyle",
    "MARKER_PX",
    "MARKER_RGB",
    "MARKER_SIZE",
    "OUTSIDE_PX",
    "OUTSIDE_RGB",
    "PIECES_COLOR",
    "POSE_RGB",
    "POST_RGB",
    "TASK_BREAK_PX",
    "TASK_BREAK_RGB",
    "TASK_DRAFT_RGB",
    "TASK_FILL_IN_OPACITY",
    "TASK_FILL_OUT_OPACITY",
    "TASK_HALO_PX",
    "TASK_HALO_RGB",
    "TASK_INSIDE_RGB",
    "TASK_LINE_PX",
    "TASK_OUTSIDE_RGB",
    "TASK_POINT_HALO_SIZE",
    "TASK_POINT_SIZE",
    "TICK_LABEL_SCALE",
    "TOLERANCE_LAYER",
    "TOLERANCE_STYLE",
    "WF_COLOR",
    "hex_to_rgb",
    "layer_styles",
]

#: The toggleable layer of candidate boundary arcs (drawn after the regions).
CANDIDATES_LAYER = "candidates"
#: The toggleable layers: the regions, then the candidate arcs.
LAYER_NAMES: tuple[str, ...] = (*REGION_NAMES, CANDIDATES_LAYER)
#: The tolerance-map layer (its own switch, drawn over the region fills).
TOLERANCE_LAYER = "map"

RGB = tuple[int, int, int]


def hex_to_rgb(color: str) -> RGB:
    """``"#RRGGBB"`` to an ``(r, g, b)`` tuple of ints.

    Examples
    --------
    >>> hex_to_rgb("#ff8000")
    (255, 128, 0)
    >>> hex_to_rgb("#fff")
    Traceback (most recent call last):
    ...
    ValueError: color must be '#RRGGBB', got '#fff'
    """
    text = color.lstrip("#")
    if len(text) != 6:
        raise ValueError(f"color must be '#RRGGBB', got {color!r}")
    return (int(text[0:2], 16), int(text[2:4], 16), int(text[4:6], 16))


# -- the workspace plane ------------------------------------------------------------

#: Browser fills are the export's ``fill_alpha`` times this (capped at 1): a lit
#: plane looks paler than paper.
_FILL_BOOST = 1.5
#: Boundary thickness in screen pixels: regions, WF, candidate arcs.
_LINE_PX = 2.0
_WF_LINE_PX = 3.5
_CANDIDATE_LINE_PX = 1.0
#: Fill opacity when the export's style names none.
_DEFAULT_FILL_ALPHA = 0.1

#: Intensity of the one ambient light: three.js divides Lambert diffuse by pi,
#: so pi shows every fill in its own sRGB colour.
AMBIENT_INTENSITY = math.pi
#: The arm's links and the rims of its joints.
ARM_RGB: RGB = (34, 34, 34)
#: Thickness of the arm's links (pixels).
ARM_PX = 6.0
#: The arm's joints (white dots in dark rims).
JOINT_RGB: RGB = (255, 255, 255)
#: Diameters of a joint's rim and dot, in reaches.
JOINT_RIM_SIZE = 0.032
JOINT_SIZE = 0.018
#: The clicked point's cross, its thickness (pixels) and half-size (reaches).
MARKER_RGB: RGB = (0, 0, 0)
MARKER_PX = 3.0
MARKER_SIZE = 0.04
#: The x and y axes and their thickness (pixels).
AXIS_RGB: RGB = (110, 110, 110)
AXIS_PX = 1.5
#: Grid lines: every 0.5 (cells) and every 1 (sections) link-length units.
GRID_CELL_RGB: RGB = (225, 225, 225)
GRID_SECTION_RGB: RGB = (175, 175, 175)
#: Scale of the grid's tick labels.
TICK_LABEL_SCALE = 0.8

# -- the joint-space cube and the what-if ---------------------------------------------

#: The cube of all configurations (+-180 degrees per joint) and its thickness.
CUBE_BOX_RGB: RGB = (200, 200, 200)
CUBE_BOX_PX = 1.0
#: The physical-limit box C_B.
CUBE_CB_RGB: RGB = (150, 150, 150)
CUBE_CB_PX = 2.0
#: The artificial-limit box C_A, in W0's colour (W0 is the image of C_A).
CUBE_CA_RGB: RGB = hex_to_rgb(REGION_COLORS[PRE_FAILURE])
CUBE_CA_PX = 3.0
#: Manifold parts inside C_A (purple) and outside it (grey).
INSIDE_RGB: RGB = (117, 41, 160)
INSIDE_PX = 4.0
OUTSIDE_RGB: RGB = (120, 120, 120)
OUTSIDE_PX = 2.0
#: The cube's q1, q2, q3 axes and the arm's pose in it.
POSE_RGB: RGB = (20, 20, 20)
CUBE_AXES_PX = 2.5
#: The locked joint, the lock plane and the post-failure configuration (red).
LOCK_RGB: RGB = (214, 39, 40)
POST_RGB: RGB = (214, 39, 40)
LOCK_PLANE_OPACITY = 0.18
#: Diameters, in reaches: the locked joint on the arm; the pose and the
#: post-failure configuration in the cube.
LOCKED_JOINT_SIZE = 0.05
CUBE_POSE_SIZE = 0.045
CUBE_POST_SIZE = 0.05
#: Scale of the cube's labels.
CUBE_LABEL_SCALE = 0.9

# -- the inspector's projection bars ---------------------------------------------------

#: The bar's track, the covered projection (green), the uncovered lock angles
#: (red) and the outline of A_i.
BAR_TRACK_COLOR = "#e6e6e6"
BAR_COVERED_COLOR = "#2ca02c"
BAR_UNCOVERED_COLOR = "#d62728"
BAR_OUTLINE_COLOR = "#222222"

# -- a task drawn over the regions (ftws.app_task) ---------------------------------------

#: Colours of the task's parts inside and outside WF, of a path's breaking
#: stretches, and of a task not checked yet (``ftws.palette.TASK_COLORS``, as
#: the figures of ``export.plot_task``), and of the white halo under them (the
#: figures' halo too: it keeps a black line visible on WF's dark edge).
TASK_INSIDE_RGB: RGB = hex_to_rgb(TASK_COLORS["inside"])
TASK_OUTSIDE_RGB: RGB = hex_to_rgb(TASK_COLORS["outside"])
TASK_BREAK_RGB: RGB = hex_to_rgb(TASK_COLORS["break"])
TASK_DRAFT_RGB: RGB = hex_to_rgb(TASK_COLORS["draft"])
TASK_HALO_RGB: RGB = (255, 255, 255)
#: Thickness (pixels) of a path (or an area's outline), of a breaking stretch
#: (over it, thicker), and of the halo under both.
TASK_LINE_PX = 3.5
TASK_BREAK_PX = 7.0
TASK_HALO_PX = 10.0
#: Diameter of a task point (and of a vertex) in reaches, and of its halo.
TASK_POINT_SIZE = 0.014
TASK_POINT_HALO_SIZE = 0.021
#: Opacity of an area's parts inside WF and outside it (the figures': 0.12, 0.55).
TASK_FILL_IN_OPACITY = 0.15
TASK_FILL_OUT_OPACITY = 0.5

# -- the design-studies plot -----------------------------------------------------------

#: The dashed curve of WF's number of pieces (WF's area is drawn in ``WF_COLOR``).
PIECES_COLOR = "#444444"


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
    from ..export import REGION_STYLE  # plain data; keeps this module light to import

    styles = {}
    for name in REGION_NAMES:
        style = REGION_STYLE[name]
        alpha = float(style.get("fill_alpha", _DEFAULT_FILL_ALPHA))
        styles[name] = LayerStyle(
            color=str(style["color"]),
            edge_color=str(style.get("edge_color", style["color"])),
            fill_opacity=min(1.0, alpha * _FILL_BOOST),
            line_px=_WF_LINE_PX if name == FAILURE_TOLERANT else _LINE_PX,
            label=str(style.get("label", name)),
        )
    styles[CANDIDATES_LAYER] = LayerStyle(
        color=CANDIDATE_COLOR,
        edge_color=CANDIDATE_COLOR,
        fill_opacity=0.0,
        line_px=_CANDIDATE_LINE_PX,
        label="candidate arcs",
    )
    return styles


#: The tolerance map: opaque cells (their colours are the ramp's, read exactly
#: against the legend) with thin dark edges between them.
TOLERANCE_STYLE = LayerStyle(
    color=TOLERANCE_EDGE_COLOR,
    edge_color=TOLERANCE_EDGE_COLOR,
    fill_opacity=1.0,
    line_px=1.0,
    label="tolerance map",
)
