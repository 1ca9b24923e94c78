"""``ftws-gui``: explore failure-tolerant workspaces live in the browser (viser).

This is the only module that imports viser. It wires GUI handles to the pure
logic of :mod:`ftws.gui_state` and writes scene nodes; the geometry, the
clamping, the texts and the coalescing worker all live there.

Every browser tab gets its own :class:`Session`: its own design, GUI, scene
and worker thread. GUI callbacks only edit the session's design and submit it;
the worker computes the newest request and pushes the redraw inside one
``atomic()`` block.

A redraw only writes what changed. The engine returns the same ``Region``
object for a region whose inputs did not change, the session's
:class:`ftws.gui_state.LayerCache` then returns the same drawing arrays, and
:meth:`Session._publish` skips every node whose arrays are the ones already
sent. A node that did change is updated in place (its vertex, face or point
arrays) rather than created again, which costs viser a fraction of a new node;
line nodes keep their row count for that (:func:`ftws.gui_state.segment_capacity`).
"""

from __future__ import annotations

import argparse
import math
import threading
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import viser

from . import gui_state as gs
from .app_inspector import InspectorPanel, cube_frame
from .app_studies import StudiesPanel
from .export import figure_bytes
from .robot import N_JOINTS, REGION_NAMES

__all__ = ["Session", "main", "make_server"]

#: Default robot: the paper's Fig. 1.
DEFAULT_PRESET = "Fig. 1"
#: Half of the camera's vertical field of view is fitted to this many reaches.
_FIT_MARGIN = 1.12
_FOV_RAD = math.radians(50.0)
#: The view is refitted when the reach changes by more than this factor.
_REFIT_RATIO = 1.25
_AMBIENT = math.pi  # three.js divides Lambert diffuse by pi
_ARM_COLOR = (34, 34, 34)
_ARM_PX = 6.0
_JOINT_COLOR = (255, 255, 255)
_MARKER_COLOR = (0, 0, 0)
_AXIS_COLOR = (110, 110, 110)
_EXPORT_LOCK = threading.Lock()  # matplotlib's font cache is shared by all sessions


def _rgb(color: str) -> tuple[int, int, int]:
    return gs.hex_to_rgb(color)


class Session:
    """One browser tab (or the server's shared view): design, GUI handles, scene, worker.

    Parameters
    ----------
    target : viser.ClientHandle or viser.ViserServer
        Where the GUI and scene go: a client for a per-tab session (what the
        app does), or the server itself (the benchmark, without a browser).
    design : Design
        The design shown first.
    """

    def __init__(self, target: Any, design: gs.Design) -> None:
        self.target = target
        # Guards design, point, visibility and scene writes. Re-entrant because
        # writing handle.value runs that handle's callbacks synchronously.
        self._lock = threading.RLock()
        self.design = design
        self.frame: gs.Frame | None = None
        self.point: tuple[float, float] | None = None
        self.visible = {name: name != gs.CANDIDATES_LAYER for name in gs.LAYER_NAMES}
        self.styles = gs.layer_styles()
        self._nodes: dict[str, Any] = {}
        # Per scene node: the data it shows (compared by identity) and its height.
        self._sent: dict[str, tuple[object, float]] = {}
        #: Drawing data per engine region, reused while a region is unchanged.
        self.layer_cache = gs.LayerCache()
        #: Scene nodes written (created or updated) by all redraws so far.
        self.nodes_written = 0
        self._fitted_reach = design.reach  # the server's initial camera fits it
        self._grid_reach = 0.0
        self._status_prefix = ""
        self.worker: gs.LatestWorker[gs.UpdateRequest, gs.Frame] = gs.LatestWorker(
            self._build_frame,
            self._publish,
            on_error=self._publish_error,
            on_busy=self._set_busy,
            name=f"ftws-gui-{getattr(target, 'client_id', 'server')}",
        )
        self._build_gui()
        self._build_scene()
        self._submit(design, "", time.perf_counter())

    # -- GUI construction (generated from data) ----------------------------------
    def _build_gui(self) -> None:
        gui = self.target.gui
        gui.configure_theme(control_width="large", show_share_button=False)
        gui.set_panel_label("ftws · failure-tolerant workspace")
        gui.main_panel.dock_right()
        self.gui_status = gui.add_markdown("**Status:** starting…")
        self.gui_busy = gui.add_progress_bar(100.0, animated=True, visible=False)

        with gui.add_folder("Presets"):
            self.gui_presets = gui.add_button_group("Preset", tuple(gs.PRESETS))
            self.gui_presets.on_click(self._on_preset)

        lo_len, hi_len = gs.LINK_RANGE
        self.gui_links = []
        self.gui_link_numbers = []
        with gui.add_folder("Link lengths"):
            for k in range(N_JOINTS):
                slider = gui.add_slider(
                    f"Link {k + 1}", lo_len, hi_len, gs.LINK_STEP, self.design.links[k]
                )
                number = gui.add_number(
                    f"l{k + 1} =", self.design.links[k], min=lo_len, max=hi_len, step=0.001
                )
                slider.on_update(self._guarded(self._on_link, k + 1))
                number.on_update(self._guarded(self._on_link_typed, (k + 1, number)))
                self.gui_links.append(slider)
                self.gui_link_numbers.append(number)

        lo_deg, hi_deg = gs.ANGLE_RANGE_DEG
        self.gui_artificial = []
        self.gui_has_physical = []
        self.gui_physical = []
        with gui.add_folder("Joint limits (degrees)"):
            for k in range(N_JOINTS):
                art = gui.add_multi_slider(
                    f"A{k + 1} artificial",
                    lo_deg,
                    hi_deg,
                    gs.ANGLE_STEP_DEG,
                    self.design.artificial[k],
                    min_range=0.0,
                    hint=f"Artificial limits of joint {k + 1}, imposed before any failure",
                )
                phys = self.design.physical[k]
                has = gui.add_checkbox(f"Physical limits {k + 1}", phys is not None)
                bounds = gui.add_multi_slider(
                    f"B{k + 1} physical",
                    lo_deg,
                    hi_deg,
                    gs.ANGLE_STEP_DEG,
                    phys if phys is not None else gs.default_physical(self.design.artificial[k]),
                    min_range=0.0,
                    visible=phys is not None,
                    hint=f"Physical limits of joint {k + 1}; artificial limits stay inside",
                )
                art.on_update(self._guarded(self._on_artificial, k + 1))
                has.on_update(self._guarded(self._on_physical, k + 1))
                bounds.on_update(self._guarded(self._on_physical, k + 1))
                self.gui_artificial.append(art)
                self.gui_has_physical.append(has)
                self.gui_physical.append(bounds)

        self.gui_failures = []
        with gui.add_folder("Failure set F"):
            for k in range(N_JOINTS):
                box = gui.add_checkbox(f"Joint {k + 1} may fail", k + 1 in self.design.failures)
                box.on_update(self._guarded(self._on_failure, k + 1))
                self.gui_failures.append(box)

        self.gui_layers = {}
        with gui.add_folder("Layers"):
            for name in gs.LAYER_NAMES:
                label = "Candidate arcs" if name == gs.CANDIDATES_LAYER else f"Show {name}"
                box = gui.add_checkbox(label, self.visible[name])
                box.on_update(self._guarded(self._on_layer, name))
                self.gui_layers[name] = box
            colors = {name: style.color for name, style in self.styles.items()}
            self.gui_legend = gui.add_markdown(gs.legend_markdown(colors))
            self.gui_fit = gui.add_button("Fit view")
            self.gui_fit.on_click(lambda event: self._fit_camera(self.design.reach))

        with gui.add_folder("Readout"):
            self.gui_readout = gui.add_markdown("…")
            self.gui_point = gui.add_markdown("Click the plane to test a point.")

        with gui.add_folder("Design file and export"):
            self.gui_save = gui.add_button("Save design (JSON)")
            self.gui_save.on_click(self._on_save)
            self.gui_load = gui.add_upload_button("Load design (JSON)", mime_type=".json")
            self.gui_load.on_upload(self._on_load)
            self.gui_export_png = gui.add_button("Export PNG")
            self.gui_export_png.on_click(lambda event: self._on_export("png"))
            self.gui_export_svg = gui.add_button("Export SVG")
            self.gui_export_svg.on_click(lambda event: self._on_export("svg"))

        #: WF area against the dragged parameter, Sweep and Optimise.
        self.studies = StudiesPanel(self)
        #: Arm pose, point inspector (joint-space cube) and failure what-if.
        self.inspector = InspectorPanel(self)

    def _guarded(self, handler: Callable[..., None], key: object) -> Callable[[Any], None]:
        """Wrap a per-control handler: ignore programmatic updates, stamp the arrival."""

        def callback(event: Any) -> None:
            if event.client is None:  # our own handle.value writes
                return
            handler(key, event.target.value, time.perf_counter())

        return callback

    # -- static scene ------------------------------------------------------------------
    def _build_scene(self) -> None:
        scene = self.target.scene
        # Flat, unshaded colours: no environment map or default lights, one ambient light.
        scene.configure_environment_map(None)
        scene.configure_default_lights(enabled=False, cast_shadow=False)
        scene.add_light_ambient("/light", intensity=_AMBIENT)
        scene.on_click()(self._on_click)
        self._draw_grid(self.design.reach)

    def _draw_grid(self, reach: float) -> None:
        """Grid in link-length units (1 per square, fine lines at 0.5), axes and tick labels."""
        scene = self.target.scene
        extent = math.ceil(reach * _FIT_MARGIN)
        scene.add_grid(
            "/grid",
            width=2 * extent,
            height=2 * extent,
            plane="xy",
            cell_size=0.5,
            cell_color=(225, 225, 225),
            section_size=1.0,
            section_color=(175, 175, 175),
            shadow_opacity=0.0,
            position=(0.0, 0.0, -0.002 * reach),
        )
        axes = np.array(
            [[[-extent, 0, 0], [extent, 0, 0]], [[0, -extent, 0], [0, extent, 0]]], dtype=float
        )
        scene.add_line_segments("/axes", axes, _AXIS_COLOR, thickness=1.5, thickness_units="screen")
        for old in [n for n in self._nodes if n.startswith("/ticks/")]:
            self._nodes.pop(old).remove()
        offset = 0.03 * reach
        for k in range(1, extent + 1):
            ticks = (
                (f"/ticks/x{k}", (k, -offset, 0.0), "top-center"),
                (f"/ticks/y{k}", (-offset, k, 0.0), "center-right"),
            )
            for name, pos, anchor in ticks:
                self._nodes[name] = scene.add_label(
                    name, f"{k}", position=pos, anchor=anchor, font_screen_scale=0.8
                )
        scene.add_label("/ticks/x", "x", position=(extent, 0.0, 0.0), anchor="bottom-right")
        scene.add_label("/ticks/y", "y", position=(0.0, extent, 0.0), anchor="top-left")
        base = 0.06 * reach
        tri = np.array([[0, 0, 0], [-base, -1.7 * base, 0], [base, -1.7 * base, 0]])
        scene.add_mesh_simple(
            "/base",
            tri,
            np.array([[0, 1, 2]]),
            color=_ARM_COLOR,
            side="double",
            cast_shadow=False,
            receive_shadow=False,
            position=(0.0, 0.0, 0.008 * reach),
        )
        scene.add_label("/base_label", "base", position=(base, -1.7 * base, 0.0))
        self._grid_reach = reach

    # -- editing the design (callbacks) ------------------------------------------------
    def _on_link(self, joint: int, value: float, arrival: float) -> None:
        self._edit(lambda d: gs.with_link(d, joint, value), arrival)

    def _on_link_typed(self, key: tuple[int, Any], value: float, arrival: float) -> None:
        # Leave the box being typed in alone: writing a clamped value back into it
        # would fight the keystrokes (it fires on every one).
        joint, box = key
        self._edit(lambda d: gs.with_link(d, joint, value), arrival, keep=box)

    def _on_artificial(self, joint: int, value: Sequence[float], arrival: float) -> None:
        self._edit(lambda d: gs.with_artificial(d, joint, value), arrival)

    def _on_physical(self, joint: int, value: object, arrival: float) -> None:
        enabled = bool(self.gui_has_physical[joint - 1].value)
        self.gui_physical[joint - 1].visible = enabled
        limits = tuple(self.gui_physical[joint - 1].value) if enabled else None
        self._edit(lambda d: gs.with_physical(d, joint, limits), arrival)

    def _on_failure(self, joint: int, value: bool, arrival: float) -> None:
        self._edit(lambda d: gs.with_failure(d, joint, bool(value)), arrival)

    def set_link(self, joint: int, value: float) -> None:
        """Set link ``joint`` as if its slider moved (the benchmark's entry point)."""
        self._on_link(joint, value, time.perf_counter())

    def set_artificial(self, joint: int, value: Sequence[float]) -> None:
        """Set the artificial limits of ``joint`` in degrees, as if its slider moved."""
        self._on_artificial(joint, value, time.perf_counter())

    def _edit(
        self, change: Callable[[gs.Design], gs.Design], arrival: float, keep: Any = None
    ) -> None:
        with self._lock:
            design, note = gs.clamp_design(change(self.design))
            self._submit(design, note, arrival, keep=keep)

    def _submit(
        self, design: gs.Design, note: str, arrival: float, refit: bool = False, keep: Any = None
    ) -> None:
        with self._lock:
            self.design = design
            self._sync_handles(design, keep)
            if refit:
                self._fitted_reach = 0.0
        candidates = self.visible[gs.CANDIDATES_LAYER]
        self.worker.submit(gs.UpdateRequest(design, note, candidates), arrival)

    def _sync_handles(self, design: gs.Design, keep: Any = None) -> None:
        """Make every control but ``keep`` show ``design`` (unchanged values send nothing)."""
        for k in range(N_JOINTS):
            self.gui_links[k].value = design.links[k]
            if self.gui_link_numbers[k] is not keep:
                self.gui_link_numbers[k].value = design.links[k]
            self.gui_artificial[k].value = design.artificial[k]
            phys = design.physical[k]
            self.gui_has_physical[k].value = phys is not None
            self.gui_physical[k].visible = phys is not None
            if phys is not None:
                self.gui_physical[k].value = phys
            self.gui_failures[k].value = k + 1 in design.failures

    def _on_preset(self, event: Any) -> None:
        name = str(event.target.value)
        self._submit(gs.PRESETS[name], f"Preset {name} loaded.", time.perf_counter(), refit=True)

    def _on_layer(self, name: str, value: bool, arrival: float) -> None:
        with self._lock:
            self.visible[name] = bool(value)
            for key, node in self._nodes.items():
                if key.split("/")[1] == name:
                    node.visible = bool(value)
            frame = self.frame
            if name == gs.CANDIDATES_LAYER and value and frame and not frame.request.candidates:
                self._submit(self.design, "", arrival)  # the arcs were skipped while hidden

    # -- files -----------------------------------------------------------------------
    def _on_save(self, event: Any) -> None:
        with self._lock:
            text = self.design.to_json()
        event.client.send_file_download("ftws-design.json", text.encode(), save_immediately=True)

    def _on_load(self, event: Any) -> None:
        upload = event.target.value
        try:
            design = gs.design_from_json(upload.content)
        except ValueError as err:
            self._set_status(f"⚠ **Could not load {upload.name}:** {err}")
            return
        design, note = gs.clamp_design(design)
        self._submit(design, f"Loaded {upload.name}. {note}".strip(), time.perf_counter(), True)

    def _on_export(self, fmt: str) -> None:
        frame = self.frame
        if frame is None:
            self._set_status("Nothing to export yet.")
            return
        with self._lock:
            layers = tuple(n for n in REGION_NAMES if self.visible[n])
            candidates = self.visible[gs.CANDIDATES_LAYER]
            point = self.point
        q = self.inspector.arm_q()
        with _EXPORT_LOCK:
            data = figure_bytes(
                frame.workspace,
                fmt,
                layers=layers,
                show_candidates=candidates,
                arm_q=q,
                marker=point,
            )
        self.target.send_file_download(f"ftws-workspace.{fmt}", data, save_immediately=True)

    # -- clicking the plane ------------------------------------------------------------
    def _on_click(self, event: Any) -> None:
        origin = np.asarray(event.ray_origin, dtype=float)
        direction = np.asarray(event.ray_direction, dtype=float)
        if abs(direction[2]) < 1e-12:
            return
        t = -origin[2] / direction[2]
        if t < 0:
            return
        hit = origin + t * direction
        if hit[0] > self._plane_edge():
            return  # the joint-space cube's side of the scene, not the plane
        with self._lock:
            self.point = (float(hit[0]), float(hit[1]))
            frame = self.frame
            if frame is not None:
                self._draw_point(frame)
            self.inspector.set_point(self.point)

    def _plane_edge(self) -> float:
        """Return the x beyond which a click lands on the joint-space cube, not the plane."""
        cube = cube_frame(self.design.reach, _FIT_MARGIN)
        return cube.center[0] - cube.half

    def _draw_point(self, frame: gs.Frame) -> None:
        if self.point is None:
            return
        reach = frame.design.reach
        x, y = self.point
        size = 0.04 * reach
        cross = np.array(
            [[[x - size, y, 0], [x + size, y, 0]], [[x, y - size, 0], [x, y + size, 0]]]
        )
        self.target.scene.add_line_segments(
            "/marker",
            cross,
            _MARKER_COLOR,
            thickness=3.0,
            thickness_units="screen",
            position=(0.0, 0.0, 0.01 * reach),
        )
        self.gui_point.content = gs.membership_markdown(frame.workspace, self.point)

    # -- the worker's side ---------------------------------------------------------------
    def _build_frame(self, request: gs.UpdateRequest) -> gs.Frame:
        return gs.build_frame(request, self.layer_cache)

    def _publish(self, frame: gs.Frame) -> None:
        reach = frame.design.reach
        with self._lock, self.target.atomic():
            for name in REGION_NAMES:
                self._draw_layer(frame.layers[name], reach)
            self._draw_lines(
                f"/{gs.CANDIDATES_LAYER}/edge",
                frame.candidates,
                self.styles[gs.CANDIDATES_LAYER],
                gs.layer_height(gs.CANDIDATES_LAYER, reach),
                self.visible[gs.CANDIDATES_LAYER],
            )
            self.gui_readout.content = frame.readout
            self._draw_point(frame)
            if abs(self._grid_reach - reach) > 1e-9 and not (
                1 / _REFIT_RATIO < reach / self._grid_reach < _REFIT_RATIO
            ):
                self._draw_grid(reach)
            if not 1 / _REFIT_RATIO < reach / max(self._fitted_reach, 1e-9) < _REFIT_RATIO:
                self._fit_camera(reach)
            self.frame = frame
            self.studies.on_frame(frame)
            self.inspector.on_frame(frame)
            self._status_line(frame)
        self.target.flush()

    def _unchanged(self, key: str, data: object, z: float) -> bool:
        """Whether node ``key`` already shows ``data`` (the same object) at height ``z``."""
        sent = self._sent.get(key)
        return sent is not None and sent[0] is data and sent[1] == z and key in self._nodes

    def _drop(self, key: str) -> None:
        self._sent.pop(key, None)
        if key in self._nodes:
            self._nodes.pop(key).remove()

    def _draw_layer(self, layer: gs.Layer, reach: float) -> None:
        style = self.styles[layer.name]
        z = gs.layer_height(layer.name, reach)
        key = f"/{layer.name}/fill"
        if len(layer.faces) == 0:
            self._drop(key)
        elif not self._unchanged(key, layer.vertices, z):
            node = self._nodes.get(key)
            if node is None:
                self._nodes[key] = self.target.scene.add_mesh_simple(
                    key,
                    layer.vertices,
                    layer.faces,
                    color=_rgb(style.color),
                    opacity=style.fill_opacity,
                    side="double",
                    material="standard",
                    flat_shading=True,
                    cast_shadow=False,
                    receive_shadow=False,
                    position=(0.0, 0.0, z),
                    visible=self.visible[layer.name],
                )
            else:  # inside atomic(): the browser applies both arrays at once
                node.vertices = layer.vertices
                node.faces = layer.faces
                node.position = (0.0, 0.0, z)
            self._sent[key] = (layer.vertices, z)
            self.nodes_written += 1
        self._draw_lines(
            f"/{layer.name}/edge",
            layer.segments,
            style,
            z + 0.0005 * reach,
            self.visible[layer.name],
        )

    def _draw_lines(
        self, key: str, segments: np.ndarray, style: gs.LayerStyle, z: float, visible: bool
    ) -> None:
        if len(segments) == 0:
            self._drop(key)
            return
        if self._unchanged(key, segments, z):
            return
        node = self._nodes.get(key)
        rows = 0 if node is None else len(node.points)
        capacity = gs.segment_capacity(len(segments), rows)
        points = gs.padded_segments(segments, capacity)
        if node is None or capacity != rows:
            self._nodes[key] = self.target.scene.add_line_segments(
                key,
                points,
                _rgb(style.edge_color),
                thickness=style.line_px,
                thickness_units="screen",
                position=(0.0, 0.0, z),
                visible=visible,
            )
        else:  # same row count: only the points change (colors updates render wrong)
            node.points = points
            node.position = (0.0, 0.0, z)
        self._sent[key] = (segments, z)
        self.nodes_written += 1

    def _draw_arm(self, arm: np.ndarray, reach: float) -> None:
        """The arm at mid-limits: its links, then its joints as white dots in dark rims."""
        sent = self._sent.get("/arm/links")
        if sent is not None and sent[1] == reach and np.array_equal(sent[0], arm):  # type: ignore[arg-type]
            return  # e.g. a symmetric A3 drag keeps the arm at q3 = 0
        scene = self.target.scene
        arm_z = 0.009 * reach
        links = np.stack([arm[:-1], arm[1:]], axis=1)
        node = self._nodes.get("/arm/links")
        if node is None:
            self._nodes["/arm/links"] = scene.add_line_segments(
                "/arm/links",
                links,
                _ARM_COLOR,
                thickness=_ARM_PX,
                thickness_units="screen",
                position=(0.0, 0.0, arm_z),
            )
        else:
            node.points = links
            node.position = (0.0, 0.0, arm_z)
        for name, color, size, lift in (
            ("/arm/joint_rims", _ARM_COLOR, 0.032, 1.1),
            ("/arm/joints", _JOINT_COLOR, 0.018, 1.2),
        ):
            node = self._nodes.get(name)
            if node is None:
                self._nodes[name] = scene.add_point_cloud(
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
        self._sent["/arm/links"] = (arm.copy(), reach)
        self.nodes_written += 3

    def _status_line(self, frame: gs.Frame) -> None:
        median, p95, count = self.worker.latency_summary()
        timing = f"computed in {1e3 * frame.compute_s:.0f} ms"
        if count:
            timing += (
                f"; update latency median {1e3 * median:.0f} ms, "
                f"p95 {1e3 * p95:.0f} ms over {count}"
            )
        note = frame.request.note
        head = f"ℹ {note}" if note else "✓ Ready."
        self._set_status(f"{head}  \n<small>{timing}</small>")

    def _publish_error(self, request: gs.UpdateRequest, message: str) -> None:
        self._set_status(f"⚠ **Invalid design:** {message}")

    def _set_status(self, text: str) -> None:
        self.gui_status.content = f"**Status:** {text}"

    def _set_busy(self, busy: bool) -> None:
        self.gui_busy.visible = busy

    def _fit_camera(self, reach: float) -> None:
        """Look straight down at the plane, up = +y, the whole reach in view."""
        self._fitted_reach = reach
        camera = getattr(self.target, "camera", None)
        if camera is None:
            return
        try:
            aspect = camera.image_width / max(1, camera.image_height)
            height = gs.camera_height(reach, _FOV_RAD, aspect, _FIT_MARGIN)
            camera.fov = _FOV_RAD
            camera.up_direction = (0.0, 1.0, 0.0)
            camera.position = (0.0, 0.0, height)
            camera.look_at = (0.0, 0.0, 0.0)
        except (AssertionError, ValueError):  # the browser has not reported its camera yet
            self._fitted_reach = 0.0

    def close(self) -> None:
        """Stop the worker thread and any design-study job."""
        self.studies.close()
        self.inspector.close()
        self.worker.close()

    @property
    def stats(self) -> gs.WorkerStats:
        """Per-update timings of this session (see :class:`ftws.gui_state.WorkerStats`)."""
        return self.worker.stats


def make_server(host: str, port: int, design: gs.Design) -> tuple[viser.ViserServer, dict]:
    """Start a viser server that gives every new tab its own :class:`Session`.

    Returns
    -------
    server : viser.ViserServer
    sessions : dict of int to Session
        The live sessions by client id.
    """
    server = viser.ViserServer(host=host, port=port, verbose=False)
    server.scene.world_axes.visible = False
    height = gs.camera_height(design.reach, _FOV_RAD, 1.0, _FIT_MARGIN)
    server.initial_camera.fov = _FOV_RAD
    server.initial_camera.position = (0.0, 0.0, height)
    server.initial_camera.look_at = (0.0, 0.0, 0.0)
    server.initial_camera.up = (0.0, 1.0, 0.0)
    sessions: dict[int, Session] = {}

    @server.on_client_connect
    def _(client: viser.ClientHandle) -> None:
        sessions[client.client_id] = Session(client, design)

    @server.on_client_disconnect
    def _(client: viser.ClientHandle) -> None:
        session = sessions.pop(client.client_id, None)
        if session is not None:
            session.close()

    return server, sessions


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``ftws-gui`` server until interrupted.

    Parameters
    ----------
    argv : sequence of str, optional
        Command-line arguments (default: ``sys.argv[1:]``).
    """
    parser = argparse.ArgumentParser(
        prog="ftws-gui",
        description="Explore the failure-tolerant workspace of a planar 3R arm in the browser.",
    )
    parser.add_argument("--host", default="127.0.0.1", help="address to listen on")
    parser.add_argument("--port", type=int, default=8080, help="port to listen on")
    parser.add_argument("--design", type=Path, help="open a saved design JSON file")
    args = parser.parse_args(argv)
    design = gs.PRESETS[DEFAULT_PRESET]
    if args.design is not None:
        try:
            design, note = gs.clamp_design(gs.design_from_json(args.design.read_bytes()))
        except (OSError, ValueError) as err:
            parser.error(f"--design {args.design}: {err}")
        if note:
            print(note)
    server, _sessions = make_server(args.host, args.port, design)
    print(f"ftws-gui running at http://{args.host}:{server.get_port()}", flush=True)
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        pass
    finally:
        server.stop()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
