"""``ftws-gui``: explore failure-tolerant workspaces live in the browser (viser).

The viser application: :func:`main`, :func:`make_server` and :class:`Session`,
one per browser tab. Viser is imported by the ``app*`` modules only; all the
logic they wire to handles lives in :mod:`ftws.gui`.

The GUI's loop: a control's callback edits the session's design (clamped,
:mod:`ftws.gui.design`) and submits it; the session's coalescing worker
(:class:`ftws.gui.worker.LatestWorker`) computes the newest request into a
:class:`ftws.gui.frame.Frame` and publishes it inside one ``atomic()`` block:
the scene (:class:`ftws.app_scene.SceneWriter`), the readout and status, then
the panels subscribed to frames. The panels (:mod:`ftws.app_studies`,
:mod:`ftws.app_inspector`) use the session only through
:class:`ftws.gui.session.SessionInterface`, which :class:`Session` implements.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import viser

from .app_inspector import InspectorPanel
from .app_scene import SceneWriter
from .app_studies import StudiesPanel
from .app_task import TaskPanel
from .export import figure_bytes
from .gui import texts
from .gui.atlas import FIGURE_LOCK
from .gui.constants import (
    ANGLE_RANGE_DEG,
    ANGLE_STEP_DEG,
    FAILURE_PROBABILITY,
    FAILURE_PROBABILITY_STEP,
    LINK_RANGE,
    LINK_STEP,
    LINK_TYPED_STEP,
)
from .gui.design import (
    Design,
    clamp_design,
    default_physical,
    with_artificial,
    with_failure,
    with_link,
    with_physical,
)
from .gui.design_file import design_from_json
from .gui.frame import Frame, UpdateRequest, build_frame, warm_engine_imports
from .gui.frame_process import DEFAULT_FRAME_PROCESSES, FrameProcess
from .gui.layers import LayerCache
from .gui.layout import FOV_RAD, camera_view, needs_refit, plane_edge, plane_point
from .gui.presets import DEFAULT_PRESET, PRESETS
from .gui.style import CANDIDATES_LAYER, LAYER_NAMES, TOLERANCE_LAYER, layer_styles
from .gui.tolerance_map import point_survival, probability_error
from .gui.worker import LatestWorker, WorkerStats
from .names import JOINTS, REGION_NAMES

__all__ = ["Session", "main", "make_server"]

_EXPORT_LOCK = FIGURE_LOCK  # matplotlib's font cache is shared by all sessions


class Session:
    """One browser tab (or the server's shared view): design, GUI handles, scene, worker.

    Implements :class:`ftws.gui.session.SessionInterface` for its panels.

    Parameters
    ----------
    target : viser.ClientHandle or viser.ViserServer
        Where the GUI and scene go: a client for a per-tab session (what the
        app does), or the server itself (the benchmark, without a browser).
    design : Design
        The design shown first.
    frame_processes : int
        Extra lanes of the worker, each computing frames in a process of its own
        (:class:`ftws.gui.frame_process.FrameProcess`): while one frame is being
        computed, the next starts at once on another core. 0 (default) computes
        on the worker's thread only; ``ftws-gui`` uses
        :data:`~ftws.gui.frame_process.DEFAULT_FRAME_PROCESSES`.
    """

    def __init__(self, target: Any, design: Design, *, frame_processes: int = 0) -> None:
        if frame_processes < 0:
            raise ValueError(f"frame_processes must be >= 0, got {frame_processes!r}")
        self.target = target
        # Guards design, point, visibility and scene writes. Re-entrant because
        # writing handle.value runs that handle's callbacks synchronously.
        self._state_lock = threading.RLock()
        self.design = design
        self.frame: Frame | None = None
        self.point: tuple[float, float] | None = None
        self.visible = {name: name != CANDIDATES_LAYER for name in LAYER_NAMES}
        #: The tolerance-map layer: shown or not, and each joint's failure probability.
        self.map_on = False
        self._failure_probability: tuple[float, float, float] = FAILURE_PROBABILITY
        self.styles = layer_styles()
        #: The scene nodes this session writes, and what each shows.
        self.scene_writer = SceneWriter(target.scene, self.styles)
        #: Drawing data per engine region, reused while a region is unchanged.
        self.layer_cache = LayerCache()
        self._fitted_reach = design.reach  # the server's initial camera fits it
        self._subscribers: list[Callable[[Frame], None]] = []
        # A panel's handler that takes the plane's clicks (task mode), and its status note.
        self._click_handler: Callable[[tuple[float, float]], None] | None = None
        self._click_mode = ""
        self._status_text = texts.STARTING
        self._frame_lanes = [FrameProcess(self.layer_cache) for _ in range(frame_processes)]
        self.worker: LatestWorker[UpdateRequest, Frame] = LatestWorker(
            self._build_frame,
            self._publish,
            on_error=self._publish_error,
            on_busy=self._set_busy,
            name=f"ftws-gui-{self.name}",
            lanes=self._frame_lanes,
        )
        self._build_gui()
        self.scene_writer.setup(design.reach, self._on_click)
        self._submit(design, "", time.perf_counter())

    # -- the session interface (ftws.gui.session.SessionInterface) --------------------
    @property
    def gui(self) -> Any:
        """The GUI of this session's tab."""
        return self.target.gui

    @property
    def scene(self) -> Any:
        """The scene of this session's tab."""
        return self.target.scene

    @property
    def camera(self) -> Any | None:
        """The tab's camera; ``None`` on the server's shared view."""
        return getattr(self.target, "camera", None)

    @property
    def name(self) -> str:
        """The client id, or ``"server"``."""
        return str(getattr(self.target, "client_id", "server"))

    def locked(self) -> contextlib.AbstractContextManager[bool]:
        """The session's (re-entrant) lock, to hold while using its state or handles."""
        return self._state_lock

    @contextlib.contextmanager
    def batch(self) -> Iterator[None]:
        """Hold the lock and send the block's GUI and scene writes at once."""
        with self._state_lock:
            with self.target.atomic():
                yield
            self.target.flush()

    def submit(self, design: Design, note: str = "") -> None:
        """Make ``design`` current: move the controls to it and compute and draw it."""
        self._submit(design, note, time.perf_counter())

    def subscribe(self, on_frame: Callable[[Frame], None]) -> None:
        """Call ``on_frame(frame)`` after each frame is drawn (worker thread, under the lock)."""
        self._subscribers.append(on_frame)

    def draw_arm(self, points: npt.NDArray[np.float64], reach: float) -> None:
        """Draw the arm through ``points`` (base to tool)."""
        with self._state_lock:
            self.scene_writer.draw_arm(points, reach)

    def fit_camera(self) -> None:
        """Look straight down at the plane, the current design's whole reach in view."""
        self._fit_view(self.design.reach)

    @property
    def failure_probability(self) -> tuple[float, float, float]:
        """Each joint's failure probability as the tolerance map's boxes show it (unchecked)."""
        return self._failure_probability

    def set_click_handler(
        self, handler: Callable[[tuple[float, float]], None] | None, mode: str = ""
    ) -> None:
        """Send the plane's clicks to ``handler`` instead of the inspector (``None``: back)."""
        with self._state_lock:
            self._click_handler = handler
            self._click_mode = mode if handler is not None else ""
            self._set_status(self._status_text)

    # -- GUI construction (generated from data) ----------------------------------
    def _build_gui(self) -> None:
        gui = self.target.gui
        gui.configure_theme(control_width="large", show_share_button=False)
        gui.set_panel_label("ftws · failure-tolerant workspace")
        gui.main_panel.dock_right()
        self.gui_status = gui.add_markdown(texts.status_markdown(texts.STARTING))
        self.gui_busy = gui.add_progress_bar(100.0, animated=True, visible=False)

        with gui.add_folder("Presets"):
            self.gui_presets = gui.add_button_group("Preset", tuple(PRESETS))
            self.gui_presets.on_click(self._on_preset)

        lo_len, hi_len = LINK_RANGE
        self.gui_links = []
        self.gui_link_numbers = []
        with gui.add_folder("Link lengths"):
            for k, j in enumerate(JOINTS):
                slider = gui.add_slider(
                    f"Link {j}", lo_len, hi_len, LINK_STEP, self.design.links[k]
                )
                number = gui.add_number(
                    f"l{j} =", self.design.links[k], min=lo_len, max=hi_len, step=LINK_TYPED_STEP
                )
                slider.on_update(self._guarded(self._on_link, j))
                number.on_update(self._guarded(self._on_link_typed, (j, number)))
                self.gui_links.append(slider)
                self.gui_link_numbers.append(number)

        lo_deg, hi_deg = ANGLE_RANGE_DEG
        self.gui_artificial = []
        self.gui_has_physical = []
        self.gui_physical = []
        with gui.add_folder("Joint limits (degrees)"):
            for k, j in enumerate(JOINTS):
                art = gui.add_multi_slider(
                    f"A{j} artificial",
                    lo_deg,
                    hi_deg,
                    ANGLE_STEP_DEG,
                    self.design.artificial[k],
                    min_range=0.0,
                    hint=f"Artificial limits of joint {j}, imposed before any failure",
                )
                phys = self.design.physical[k]
                has = gui.add_checkbox(f"Physical limits {j}", phys is not None)
                bounds = gui.add_multi_slider(
                    f"B{j} physical",
                    lo_deg,
                    hi_deg,
                    ANGLE_STEP_DEG,
                    phys if phys is not None else default_physical(self.design.artificial[k]),
                    min_range=0.0,
                    visible=phys is not None,
                    hint=f"Physical limits of joint {j}; artificial limits stay inside",
                )
                art.on_update(self._guarded(self._on_artificial, j))
                has.on_update(self._guarded(self._on_physical, j))
                bounds.on_update(self._guarded(self._on_physical, j))
                self.gui_artificial.append(art)
                self.gui_has_physical.append(has)
                self.gui_physical.append(bounds)

        self.gui_failures = []
        with gui.add_folder("Failure set F"):
            for j in JOINTS:
                box = gui.add_checkbox(f"Joint {j} may fail", j in self.design.failures)
                box.on_update(self._guarded(self._on_failure, j))
                self.gui_failures.append(box)

        self.gui_layers = {}
        with gui.add_folder("Layers"):
            for name in LAYER_NAMES:
                label = "Candidate arcs" if name == CANDIDATES_LAYER else f"Show {name}"
                box = gui.add_checkbox(label, self.visible[name])
                box.on_update(self._guarded(self._on_layer, name))
                self.gui_layers[name] = box
            colors = {name: style.color for name, style in self.styles.items()}
            self.gui_legend = gui.add_markdown(texts.legend_markdown(colors))
            self.gui_fit = gui.add_button("Fit view")
            self.gui_fit.on_click(lambda event: self.fit_camera())

        self._build_tolerance_controls()

        with gui.add_folder("Readout"):
            self.gui_readout = gui.add_markdown(texts.READOUT_PENDING)
            self.gui_map_readout = gui.add_markdown(texts.TOLERANCE_OFF, visible=False)
            self.gui_point = gui.add_markdown(texts.POINT_PROMPT)

        with gui.add_folder("Design file and export"):
            self.gui_save = gui.add_button("Save design (JSON)")
            self.gui_save.on_click(self._on_save)
            self.gui_load = gui.add_upload_button("Load design (JSON)", mime_type=".json")
            self.gui_load.on_upload(self._on_load)
            self.gui_export_png = gui.add_button("Export PNG")
            self.gui_export_png.on_click(lambda event: self._on_export("png"))
            self.gui_export_svg = gui.add_button("Export SVG")
            self.gui_export_svg.on_click(lambda event: self._on_export("svg"))
            self.gui_export_geojson = gui.add_button(
                "Export GeoJSON", hint="Every region and tolerance-map cell as a FeatureCollection"
            )
            self.gui_export_geojson.on_click(self._on_export_geojson)

        #: WF area against the dragged parameter, Sweep and Optimise.
        self.studies = StudiesPanel(self)
        #: Arm pose, point inspector (joint-space cube) and failure what-if.
        self.inspector = InspectorPanel(self)
        #: The task folder: points, a path or an area checked against every frame.
        self.task = TaskPanel(self)

    # -- the tolerance map (issue 12) ---------------------------------------------------
    def _build_tolerance_controls(self) -> None:
        gui = self.target.gui
        with gui.add_folder("Tolerance map"):
            self.gui_map = gui.add_checkbox(
                "Show tolerance map",
                self.map_on,
                hint="Colour W0 by how many failures of F each point survives",
            )
            self.gui_map.on_update(self._guarded(self._on_map, None))
            self.gui_map_legend = gui.add_markdown("", visible=self.map_on)
            self.gui_probability = []
            for k, j in enumerate(JOINTS):
                box = gui.add_number(
                    f"p{j} (joint {j} fails)",
                    self._failure_probability[k],
                    step=FAILURE_PROBABILITY_STEP,
                    hint=f"Probability that joint {j} fails (only the joints of F count)",
                )
                box.on_update(self._guarded(self._on_probability, j))
                self.gui_probability.append(box)

    def _on_map(self, key: object, value: bool, arrival: float) -> None:
        with self._state_lock:
            self.map_on = bool(value)
            self.scene_writer.set_visible(TOLERANCE_LAYER, self.map_on)
            self.gui_map_legend.visible = self.map_on
            self.gui_map_readout.visible = self.map_on
            frame = self.frame
            if self.map_on and frame is not None and frame.tolerance is None:
                self._submit(self.design, "", arrival)  # the map was skipped while hidden
            elif frame is not None:
                self._draw_point(frame)

    def _on_probability(self, joint: int, value: object, arrival: float) -> None:
        # A cleared box sends no number: NaN, which the core's check then names.
        number = float(value) if isinstance(value, int | float) else math.nan
        with self._state_lock:
            p = list(self._failure_probability)
            p[joint - 1] = number
            self._failure_probability = (p[0], p[1], p[2])
            if self.map_on:
                self._submit(self.design, "", arrival)  # the engine and the map are cached

    def show_tolerance_map(self, on: bool = True) -> None:
        """Switch the tolerance-map layer on or off, as its checkbox does."""
        with self._state_lock:
            self.gui_map.value = bool(on)
            self._on_map(None, bool(on), time.perf_counter())

    def set_failure_probability(self, failure_probability: Sequence[float]) -> None:
        """Type each joint's failure probability into its box (checked where it is used)."""
        with self._state_lock:
            for j, (box, value) in enumerate(zip(self.gui_probability, failure_probability), 1):
                box.value = float(value)
                self._on_probability(j, float(value), time.perf_counter())

    def _on_export_geojson(self, event: Any) -> None:
        frame = self.frame
        if frame is None:
            self._set_status(texts.NOTHING_TO_EXPORT)
            return
        ws = frame.workspace
        p = self._failure_probability
        error = probability_error(ws.robot.failures, p)
        if error:
            self._set_status(texts.geojson_failed(error))
            return
        data = json.dumps(ws.to_geojson(p)).encode()
        self.target.send_file_download("ftws-workspace.geojson", data, save_immediately=True)

    def _guarded(self, handler: Callable[..., None], key: object) -> Callable[[Any], None]:
        """Wrap a per-control handler: ignore programmatic updates, stamp the arrival."""

        def callback(event: Any) -> None:
            if event.client is None:  # our own handle.value writes
                return
            handler(key, event.target.value, time.perf_counter())

        return callback

    # -- editing the design (callbacks) ------------------------------------------------
    def _on_link(self, joint: int, value: float, arrival: float) -> None:
        self._edit(lambda d: with_link(d, joint, value), arrival)

    def _on_link_typed(self, key: tuple[int, Any], value: float, arrival: float) -> None:
        # Leave the box being typed in alone: writing a clamped value back into it
        # would fight the keystrokes (it fires on every one).
        joint, box = key
        self._edit(lambda d: with_link(d, joint, value), arrival, keep=box)

    def _on_artificial(self, joint: int, value: Sequence[float], arrival: float) -> None:
        self._edit(lambda d: with_artificial(d, joint, value), arrival)

    def _on_physical(self, joint: int, value: object, arrival: float) -> None:
        enabled = bool(self.gui_has_physical[joint - 1].value)
        self.gui_physical[joint - 1].visible = enabled
        limits = tuple(self.gui_physical[joint - 1].value) if enabled else None
        self._edit(lambda d: with_physical(d, joint, limits), arrival)

    def _on_failure(self, joint: int, value: bool, arrival: float) -> None:
        self._edit(lambda d: with_failure(d, joint, bool(value)), arrival)

    def set_link(self, joint: int, value: float) -> None:
        """Set link ``joint`` as if its slider moved (the benchmark's entry point)."""
        self._on_link(joint, value, time.perf_counter())

    def set_artificial(self, joint: int, value: Sequence[float]) -> None:
        """Set the artificial limits of ``joint`` in degrees, as if its slider moved."""
        self._on_artificial(joint, value, time.perf_counter())

    def set_physical(self, joint: int, value: Sequence[float] | None) -> None:
        """Set (or, with ``None``, clear) the physical limits of ``joint``, as its controls do."""
        with self._state_lock:
            self.gui_has_physical[joint - 1].value = value is not None
            if value is not None:
                self.gui_physical[joint - 1].value = tuple(value)
            self._on_physical(joint, value, time.perf_counter())

    def _edit(self, change: Callable[[Design], Design], arrival: float, keep: Any = None) -> None:
        with self._state_lock:
            design, note = clamp_design(change(self.design))
            self._submit(design, note, arrival, keep=keep)

    def _submit(
        self, design: Design, note: str, arrival: float, refit: bool = False, keep: Any = None
    ) -> None:
        with self._state_lock:
            self.design = design
            self._sync_handles(design, keep)
            if refit:
                self._fitted_reach = 0.0
        candidates = self.visible[CANDIDATES_LAYER]
        request = UpdateRequest(
            design,
            note,
            candidates,
            tolerance=self.map_on,
            failure_probability=self._failure_probability,
        )
        self.worker.submit(request, arrival)

    def _sync_handles(self, design: Design, keep: Any = None) -> None:
        """Make every control but ``keep`` show ``design`` (unchanged values send nothing)."""
        for k, j in enumerate(JOINTS):
            self.gui_links[k].value = design.links[k]
            if self.gui_link_numbers[k] is not keep:
                self.gui_link_numbers[k].value = design.links[k]
            self.gui_artificial[k].value = design.artificial[k]
            phys = design.physical[k]
            self.gui_has_physical[k].value = phys is not None
            self.gui_physical[k].visible = phys is not None
            if phys is not None:
                self.gui_physical[k].value = phys
            self.gui_failures[k].value = j in design.failures

    def _on_preset(self, event: Any) -> None:
        self.load_preset(str(event.target.value))

    def load_preset(self, name: str) -> None:
        """Show preset ``name`` (what its button does) and refit the view."""
        self._submit(PRESETS[name], texts.preset_note(name), time.perf_counter(), refit=True)

    def _on_layer(self, name: str, value: bool, arrival: float) -> None:
        with self._state_lock:
            self.visible[name] = bool(value)
            self.scene_writer.set_visible(name, bool(value))
            frame = self.frame
            if name == CANDIDATES_LAYER and value and frame and not frame.request.candidates:
                self._submit(self.design, "", arrival)  # the arcs were skipped while hidden

    # -- files -----------------------------------------------------------------------
    def _on_save(self, event: Any) -> None:
        with self._state_lock:
            text = self.design.to_json()
        event.client.send_file_download("ftws-design.json", text.encode(), save_immediately=True)

    def _on_load(self, event: Any) -> None:
        upload = event.target.value
        try:
            design = design_from_json(upload.content)
        except ValueError as err:
            self._set_status(texts.load_failed(upload.name, err))
            return
        design, note = clamp_design(design)
        self._submit(design, texts.loaded_note(upload.name, note), time.perf_counter(), True)

    def _on_export(self, fmt: str) -> None:
        frame = self.frame
        if frame is None:
            self._set_status(texts.NOTHING_TO_EXPORT)
            return
        with self._state_lock:
            layers = tuple(n for n in REGION_NAMES if self.visible[n])
            candidates = self.visible[CANDIDATES_LAYER]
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
        hit = plane_point(event.ray_origin, event.ray_direction)
        if hit is None or hit[0] > plane_edge(self.design.reach):
            return  # missed the plane, or the joint-space cube's side of the scene
        self.click(hit)

    def click(self, point: tuple[float, float]) -> None:
        """Test and inspect ``point`` of the plane (what a click there does).

        In a panel's click mode (:meth:`set_click_handler`) the point goes to that panel.
        """
        handler = self._click_handler
        if handler is not None:
            handler((float(point[0]), float(point[1])))
            return
        with self._state_lock:
            self.point = (float(point[0]), float(point[1]))
            frame = self.frame
            if frame is not None:
                self._draw_point(frame)
            self.inspector.set_point(self.point)

    def _draw_point(self, frame: Frame) -> None:
        if self.point is None:
            return
        self.scene_writer.draw_marker(self.point, frame.design.reach)
        text = texts.membership_markdown(frame.workspace, self.point)
        if self.map_on:
            survival = point_survival(frame.workspace, self.point, self._failure_probability)
            text += "  \n" + texts.survival_markdown(survival)
        self.gui_point.content = text

    # -- the worker's side ---------------------------------------------------------------
    def _build_frame(self, request: UpdateRequest) -> Frame:
        return build_frame(request, self.layer_cache)

    def _publish(self, frame: Frame) -> None:
        reach = frame.design.reach
        writer = self.scene_writer
        with self._state_lock, self.target.atomic():
            for name in REGION_NAMES:
                writer.draw_layer(frame.layers[name], reach, self.visible[name])
            writer.draw_candidates(frame.candidates, reach, self.visible[CANDIDATES_LAYER])
            self.gui_readout.content = frame.readout
            if frame.tolerance is not None:
                writer.draw_tolerance(frame.tolerance, reach, self.map_on)
                self.gui_map_readout.content = frame.tolerance_readout
                self.gui_map_legend.content = texts.tolerance_legend(frame.tolerance.colors)
            self._draw_point(frame)
            writer.fit_grid(reach)
            if needs_refit(reach, self._fitted_reach):
                self._fit_view(reach)
            self.frame = frame
            for on_frame in self._subscribers:
                on_frame(frame)
            self._status_line(frame)
        self.target.flush()

    def _status_line(self, frame: Frame) -> None:
        latency = self.worker.latency_summary()
        self._set_status(texts.ready_status(frame.request.note, frame.compute_s, latency))

    def _publish_error(self, request: UpdateRequest, message: str) -> None:
        self._set_status(texts.invalid_design(message))

    def _set_status(self, text: str) -> None:
        self._status_text = text
        mode = f"  \n{self._click_mode}" if self._click_mode else ""
        self.gui_status.content = texts.status_markdown(text) + mode

    def _set_busy(self, busy: bool) -> None:
        self.gui_busy.visible = busy

    def _fit_view(self, reach: float) -> None:
        """Look straight down at the plane, up = +y, the whole reach in view."""
        self._fitted_reach = reach
        camera = self.camera
        if camera is None:
            return
        try:
            aspect = camera.image_width / max(1, camera.image_height)
            pose = camera_view("Workspace", reach, FOV_RAD, aspect)
            camera.fov = FOV_RAD
            camera.up_direction = pose.up
            camera.position = pose.position
            camera.look_at = pose.look_at
        except (AssertionError, ValueError):  # the browser has not reported its camera yet
            self._fitted_reach = 0.0

    @property
    def nodes_written(self) -> int:
        """Scene nodes written (created or updated) by all redraws so far."""
        return self.scene_writer.nodes_written

    def close(self) -> None:
        """Stop the worker thread and any design-study job."""
        self.task.close()
        self.studies.close()
        self.inspector.close()
        for lane in self._frame_lanes:
            lane.close()  # first: a frame waiting on a lane's process ends at once
        self.worker.close()

    @property
    def stats(self) -> WorkerStats:
        """Per-update timings of this session (see :class:`ftws.gui.worker.WorkerStats`)."""
        return self.worker.stats


def make_server(
    host: str, port: int, design: Design, *, frame_processes: int = 0
) -> tuple[viser.ViserServer, dict[int, Session]]:
    """Start a viser server that gives every new tab its own :class:`Session`.

    ``frame_processes`` is each session's (see :class:`Session`).

    Returns
    -------
    server : viser.ViserServer
    sessions : dict of int to Session
        The live sessions by client id.
    """
    server = viser.ViserServer(host=host, port=port, verbose=False)
    server.scene.world_axes.visible = False
    pose = camera_view("Workspace", design.reach, FOV_RAD)
    server.initial_camera.fov = FOV_RAD
    server.initial_camera.position = pose.position
    server.initial_camera.look_at = pose.look_at
    server.initial_camera.up = pose.up
    sessions: dict[int, Session] = {}

    @server.on_client_connect
    def _(client: viser.ClientHandle) -> None:
        sessions[client.client_id] = Session(client, design, frame_processes=frame_processes)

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
    parser.add_argument(
        "--frame-processes",
        type=int,
        default=DEFAULT_FRAME_PROCESSES,
        metavar="N",
        help="processes per tab that compute frames while another is being computed, so that "
        "a dragged slider waits less (default: %(default)s on this machine; 0: the worker "
        "thread only)",
    )
    args = parser.parse_args(argv)
    if args.frame_processes < 0:
        parser.error(f"--frame-processes must be >= 0, got {args.frame_processes}")
    design = PRESETS[DEFAULT_PRESET]
    if args.design is not None:
        try:
            design, note = clamp_design(design_from_json(args.design.read_bytes()))
        except (OSError, ValueError) as err:
            parser.error(f"--design {args.design}: {err}")
        if note:
            print(note)
    server, _sessions = make_server(
        args.host, args.port, design, frame_processes=args.frame_processes
    )
    # The engine's lazy imports, once now rather than in the middle of a drag.
    threading.Thread(target=warm_engine_imports, name="ftws-warm-imports", daemon=True).start()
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
