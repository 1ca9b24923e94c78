"""Writing frames into a viser scene: the region layers, candidate arcs, arm, marker and grid.

Used by :class:`ftws.app.Session`; the geometry and the styles come from
:mod:`ftws.gui` (:mod:`~ftws.gui.layout`, :mod:`~ftws.gui.style`), so this
module only creates and updates scene nodes.

A redraw only writes what changed. The engine hands back the same region
while its inputs are unchanged, the session's :class:`ftws.gui.layers.LayerCache`
then hands back the same drawing arrays, and :class:`SceneWriter` skips every
node whose arrays are the ones already sent. A node that did change is
updated in place (its vertex, face or point arrays) rather than created
again, which costs viser a fraction of a new node; line nodes keep their row
count for that (:func:`ftws.gui.meshes.segment_capacity`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import numpy.typing as npt

from .gui import layout, style
from .gui.constants import REACH_TOL
from .gui.layers import Layer
from .gui.meshes import padded_segments, segment_capacity
from .gui.style import CANDIDATES_LAYER, TOLERANCE_LAYER, TOLERANCE_STYLE, LayerStyle, hex_to_rgb
from .gui.tolerance_map import ToleranceLayer
from .names import N_JOINTS

__all__ = ["SceneWriter"]


class SceneWriter:
    """The scene nodes of one session and what each shows.

    Not thread-safe: the session calls it under its lock.

    Parameters
    ----------
    scene : viser.SceneApi
        The scene of the session's tab (or the server's).
    styles : dict of str to LayerStyle
        The style of each layer (:func:`ftws.gui.style.layer_styles`).

    Attributes
    ----------
    nodes : dict of str to scene handle
        The nodes this writer made, by name.
    nodes_written : int
        Nodes written (created or updated) by all redraws so far.
    """

    def __init__(self, scene: Any, styles: dict[str, LayerStyle]) -> None:
        self.scene = scene
        self.styles = styles
        self.nodes: dict[str, Any] = {}
        # Per node: the data it shows (compared by identity) and its height.
        self._sent: dict[str, tuple[object, float]] = {}
        self.nodes_written = 0
        self.grid_reach = 0.0
        # The arm's points and reach as last drawn.
        self._arm: tuple[npt.NDArray[np.float64], float] | None = None
        # The colour of each tolerance-map fill node (a node's colour is set when made).
        self._fill_colors: dict[str, str] = {}

    def setup(self, reach: float, on_click: Callable[[Any], None]) -> None:
        """Flat, unshaded colours (one ambient light), the click handler and the grid."""
        scene = self.scene
        scene.configure_environment_map(None)
        scene.configure_default_lights(enabled=False, cast_shadow=False)
        scene.add_light_ambient("/light", intensity=style.AMBIENT_INTENSITY)
        scene.on_click()(on_click)
        self.draw_grid(reach)

    def shown(self, key: str) -> object | None:
        """The data node ``key`` shows now (``None`` for a node never drawn).

        For a layer's node, the array it was sent; for ``"/arm/links"``, the arm's points.
        """
        if key == "/arm/links":
            return None if self._arm is None else self._arm[0]
        sent = self._sent.get(key)
        return None if sent is None else sent[0]

    def set_visible(self, layer: str, visible: bool) -> None:
        """Show or hide every node of ``layer`` (its fill and edge)."""
        for key, node in self.nodes.items():
            if key.split("/")[1] == layer:
                node.visible = visible

    # -- the static scene --------------------------------------------------------------

    def draw_grid(self, reach: float) -> None:
        """Grid in link-length units (1 per square, fine lines at 0.5), axes and tick labels."""
        scene = self.scene
        extent = layout.grid_extent(reach)
        scene.add_grid(
            "/grid",
            width=2 * extent,
            height=2 * extent,
            plane="xy",
            cell_size=layout.GRID_CELL,
            cell_color=style.GRID_CELL_RGB,
            section_size=layout.GRID_SECTION,
            section_color=style.GRID_SECTION_RGB,
            shadow_opacity=0.0,
            position=(0.0, 0.0, layout.GRID_Z * reach),
        )
        axes = np.array(
            [[[-extent, 0, 0], [extent, 0, 0]], [[0, -extent, 0], [0, extent, 0]]], dtype=float
        )
        scene.add_line_segments(
            "/axes", axes, style.AXIS_RGB, thickness=style.AXIS_PX, thickness_units="screen"
        )
        for old in [n for n in self.nodes if n.startswith("/ticks/")]:
            self.nodes.pop(old).remove()
        offset = layout.TICK_OFFSET * reach
        for k in range(1, extent + 1):
            ticks = (
                (f"/ticks/x{k}", (k, -offset, 0.0), "top-center"),
                (f"/ticks/y{k}", (-offset, k, 0.0), "center-right"),
            )
            for name, pos, anchor in ticks:
                self.nodes[name] = scene.add_label(
                    name,
                    f"{k}",
                    position=pos,
                    anchor=anchor,
                    font_screen_scale=style.TICK_LABEL_SCALE,
                )
        scene.add_label("/ticks/x", "x", position=(extent, 0.0, 0.0), anchor="bottom-right")
        scene.add_label("/ticks/y", "y", position=(0.0, extent, 0.0), anchor="top-left")
        base = layout.BASE_SIZE * reach
        tip = -layout.BASE_ASPECT * base
        tri = np.array([[0, 0, 0], [-base, tip, 0], [base, tip, 0]])
        scene.add_mesh_simple(
            "/base",
            tri,
            np.array([[0, 1, 2]]),
            color=style.ARM_RGB,
            side="double",
            cast_shadow=False,
            receive_shadow=False,
            position=(0.0, 0.0, layout.BASE_Z * reach),
        )
        scene.add_label("/base_label", "base", position=(base, tip, 0.0))
        self.grid_reach = reach

    def fit_grid(self, reach: float) -> None:
        """Redraw the grid when the reach has changed by more than the refit ratio."""
        if abs(self.grid_reach - reach) > REACH_TOL and layout.needs_refit(reach, self.grid_reach):
            self.draw_grid(reach)

    # -- the frame's layers ---------------------------------------------------------------

    def _unchanged(self, key: str, data: object, z: float) -> bool:
        """Whether node ``key`` already shows ``data`` (the same object) at height ``z``."""
        sent = self._sent.get(key)
        return sent is not None and sent[0] is data and sent[1] == z and key in self.nodes

    def _place(self, key: str, node: Any, z: float) -> None:
        """Move node ``key`` to height ``z`` unless it is there (a drag rarely changes it)."""
        sent = self._sent.get(key)
        if sent is None or sent[1] != z:
            node.position = (0.0, 0.0, z)

    def _drop(self, key: str) -> None:
        self._sent.pop(key, None)
        self._fill_colors.pop(key, None)
        if key in self.nodes:
            self.nodes.pop(key).remove()

    def draw_layer(self, layer: Layer, reach: float, visible: bool) -> None:
        """A region's fill mesh and boundary, at its height."""
        layer_style = self.styles[layer.name]
        z = layout.layer_height(layer.name, reach)
        key = f"/{layer.name}/fill"
        if len(layer.faces) == 0:
            self._drop(key)
        elif not self._unchanged(key, layer.vertices, z):
            node = self.nodes.get(key)
            if node is None:
                self._add_fill(
                    key,
                    (layer.vertices, layer.faces),
                    layer_style.color,
                    layer_style.fill_opacity,
                    z,
                    visible,
                )
            else:  # inside atomic(): the browser applies both arrays at once
                node.vertices = layer.vertices
                node.faces = layer.faces
                self._place(key, node, z)
            self._sent[key] = (layer.vertices, z)
            self.nodes_written += 1
        self._draw_lines(
            f"/{layer.name}/edge",
            layer.segments,
            layer_style,
            z + layout.EDGE_LIFT * reach,
            visible,
        )

    def _add_fill(
        self,
        key: str,
        mesh: tuple[np.ndarray, np.ndarray],
        color: str,
        opacity: float,
        z: float,
        visible: bool,
    ) -> None:
        """A new flat fill node: a mesh (vertices, faces) in one colour at height ``z``."""
        vertices, faces = mesh
        self.nodes[key] = self.scene.add_mesh_simple(
            key,
            vertices,
            faces,
            color=hex_to_rgb(color),
            opacity=opacity,
            side="double",
            material="standard",
            flat_shading=True,
            cast_shadow=False,
            receive_shadow=False,
            position=(0.0, 0.0, z),
            visible=visible,
        )

    def draw_tolerance(self, layer: ToleranceLayer, reach: float, visible: bool) -> None:
        """The tolerance map: a fill per number of failures survived, and the cells' edges."""
        z = layout.layer_height(TOLERANCE_LAYER, reach)
        for k in range(N_JOINTS + 1):
            key = f"/{TOLERANCE_LAYER}/fill{k}"
            if k >= len(layer.fills) or len(layer.fills[k][1]) == 0:
                self._drop(key)
                continue
            vertices, faces = layer.fills[k]
            color = layer.colors[k]
            if self._unchanged(key, vertices, z) and self._fill_colors.get(key) == color:
                continue
            node = self.nodes.get(key)
            if node is not None and self._fill_colors.get(key) == color:
                node.vertices = vertices  # inside atomic(): applied with the faces
                node.faces = faces
                self._place(key, node, z)
            else:
                self._add_fill(
                    key, (vertices, faces), color, TOLERANCE_STYLE.fill_opacity, z, visible
                )
                self._fill_colors[key] = color
            self._sent[key] = (vertices, z)
            self.nodes_written += 1
        self._draw_lines(
            f"/{TOLERANCE_LAYER}/edge",
            layer.edges,
            TOLERANCE_STYLE,
            z + layout.TOLERANCE_EDGE_LIFT * reach,
            visible,
        )

    def draw_candidates(
        self, segments: npt.NDArray[np.float32], reach: float, visible: bool
    ) -> None:
        """The candidate boundary arcs, above every region."""
        self._draw_lines(
            f"/{CANDIDATES_LAYER}/edge",
            segments,
            self.styles[CANDIDATES_LAYER],
            layout.layer_height(CANDIDATES_LAYER, reach),
            visible,
        )

    def _draw_lines(
        self,
        key: str,
        segments: npt.NDArray[np.float32],
        line_style: LayerStyle,
        z: float,
        visible: bool,
    ) -> None:
        if len(segments) == 0:
            self._drop(key)
            return
        if self._unchanged(key, segments, z):
            return
        node = self.nodes.get(key)
        rows = 0 if node is None else len(node.points)
        capacity = segment_capacity(len(segments), rows)
        points = padded_segments(segments, capacity)
        if node is None or capacity != rows:
            self.nodes[key] = self.scene.add_line_segments(
                key,
                points,
                hex_to_rgb(line_style.edge_color),
                thickness=line_style.line_px,
                thickness_units="screen",
                position=(0.0, 0.0, z),
                visible=visible,
            )
        else:  # same row count: only the points change (colors updates render wrong)
            node.points = points
            self._place(key, node, z)
        self._sent[key] = (segments, z)
        self.nodes_written += 1

    # -- the arm and the clicked point -----------------------------------------------------

    def draw_arm(self, arm: npt.NDArray[np.float64], reach: float) -> None:
        """The arm through ``arm`` (base to tool): its links, then its joints as dots in rims."""
        shown = self._arm
        if shown is not None and shown[1] == reach and np.array_equal(shown[0], arm):
            return  # e.g. a symmetric A3 drag keeps the arm at q3 = 0
        scene = self.scene
        arm_z = layout.ARM_Z * reach
        links = np.stack([arm[:-1], arm[1:]], axis=1)
        node = self.nodes.get("/arm/links")
        if node is None:
            self.nodes["/arm/links"] = scene.add_line_segments(
                "/arm/links",
                links,
                style.ARM_RGB,
                thickness=style.ARM_PX,
                thickness_units="screen",
                position=(0.0, 0.0, arm_z),
            )
        else:
            node.points = links
            node.position = (0.0, 0.0, arm_z)
        for name, color, size, lift in (
            ("/arm/joint_rims", style.ARM_RGB, style.JOINT_RIM_SIZE, layout.JOINT_RIM_LIFT),
            ("/arm/joints", style.JOINT_RGB, style.JOINT_SIZE, layout.JOINT_LIFT),
        ):
            node = self.nodes.get(name)
            if node is None:
                self.nodes[name] = scene.add_point_cloud(
                    name,
                    arm[1:],
                    color,
                    point_size=size * reach,
                    point_shape="circle",
                    point_shading="flat",
                    position=(0.0, 0.0, arm_z * lift),
                )
            else:
                node.points = arm[1:]
                node.point_size = size * reach
                node.position = (0.0, 0.0, arm_z * lift)
        self._arm = (arm.copy(), reach)
        self.nodes_written += 3

    def draw_marker(self, point: tuple[float, float], reach: float) -> None:
        """A cross at the clicked point."""
        x, y = point
        size = style.MARKER_SIZE * reach
        cross = np.array(
            [[[x - size, y, 0], [x + size, y, 0]], [[x, y - size, 0], [x, y + size, 0]]]
        )
        self.scene.add_line_segments(
            "/marker",
            cross,
            style.MARKER_RGB,
            thickness=style.MARKER_PX,
            thickness_units="screen",
            position=(0.0, 0.0, layout.MARKER_Z * reach),
        )
