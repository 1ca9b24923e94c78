"""The GUI's point inspector, failure what-if and arm posing.

A panel of :class:`ftws.app.Session`, used through
:class:`ftws.gui.session.SessionInterface` only. Clicking the workspace plane
opens the inspector panel for that point: its verdict for every region, its
self-motion manifolds drawn in a joint-space cube beside the plane (the
parts inside the artificial-limit box ``C_A`` in colour, the physical box
``C_B`` and ``C_A`` as wire boxes), and the projections of the pre-image onto
each joint axis as bars against ``A_i``, the uncovered lock angles in red.

The what-if tab locks a failure-prone joint at an angle of ``A_i``; the arm is
drawn locked there and then moves, animated, to the post-failure
configuration that reaches the point (or the closest one, when none does).
The arm itself is posed with joint sliders inside the artificial limits, or
by dragging the end-effector handle, which follows the inverse kinematics
(:func:`ftws.whatif.ik_follow`).

The computation and the rules are :mod:`ftws.gui.inspection`; the cube's
geometry comes from :mod:`ftws.gui.cube` and :mod:`ftws.selfmotion`. This
module reads handles, calls them and writes handles and scene nodes.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from .angles import wrap_angle
from .gui import style, texts
from .gui.constants import ANGLE_STEP_DEG
from .gui.cube import box_segments, lock_plane
from .gui.design import arm_q_deg
from .gui.frame import Frame, arm_points
from .gui.inspection import (
    ANIMATION_LEAD_S,
    ANIMATION_S,
    Inspection,
    InspectionRequest,
    artificial_limits,
    clamp_pose_deg,
    cube_axes,
    inspect,
    lock_range,
    slider_range,
    tool_position,
    what_if_path,
)
from .gui.layout import (
    FOV_RAD,
    HANDLE_SCALE,
    LOCKED_JOINT_Z,
    VIEWS,
    CubeFrame,
    camera_view,
    cube_frame,
)
from .gui.session import SessionInterface
from .gui.worker import LatestWorker
from .names import JOINTS, N_JOINTS
from .robot import JointLimits
from .whatif import ik_follow

__all__ = ["InspectorPanel"]


class InspectorPanel:
    """One session's inspector panel, joint-space cube, what-if and arm pose.

    Parameters
    ----------
    session : SessionInterface
        The owner: its GUI, scene, camera, lock, design, frames and arm drawing are used.
    """

    def __init__(self, session: SessionInterface) -> None:
        self.session = session
        design = session.design
        #: The arm's pose (degrees, inside the artificial limits).
        self.pose_deg: tuple[float, float, float] = arm_q_deg(design)
        #: The configuration drawn (radians): the pose, or a what-if's frame.
        self.shown_q = np.deg2rad(np.asarray(self.pose_deg))
        self.point: tuple[float, float] | None = None
        self.view: Inspection | None = None
        self.joint: int | None = design.failures[0] if design.failures else None
        self.lock_deg = 0.0 if self.joint is None else sum(design.artificial[self.joint - 1]) / 2
        #: The scene nodes this panel made, by name.
        self.nodes: dict[str, Any] = {}
        self._animation = 0  # generation of the running animation
        self._showing_what_if = False  # the arm shows a what-if, not the pose
        self._closed = False
        #: The camera preset last chosen with the View buttons.
        self.camera_view = VIEWS[0]
        self._cube: CubeFrame | None = None
        self._cube_key: object = None
        self.worker: LatestWorker[InspectionRequest, Inspection] = LatestWorker(
            inspect,
            self._publish,
            on_error=self._on_error,
            name=f"ftws-inspector-{session.name}",
        )
        self._build_pose_controls()
        self._build_panel()
        session.subscribe(self.on_frame)

    # -- controls ----------------------------------------------------------------------
    def _build_pose_controls(self) -> None:
        gui = self.session.gui
        design = self.session.design
        self.gui_pose = []
        with gui.add_folder("Arm pose"):
            for k, j in enumerate(JOINTS):
                lo, hi = slider_range(*design.artificial[k])
                slider = gui.add_slider(
                    f"q{j} (°)",
                    lo,
                    hi,
                    ANGLE_STEP_DEG,
                    self.pose_deg[k],
                    hint=f"Joint {j}, inside its artificial limits A{j}",
                )
                slider.on_update(self._on_pose_slider(k))
                self.gui_pose.append(slider)
            self.gui_drag = gui.add_checkbox(
                "Drag the end effector",
                False,
                hint="Show a handle at the tool point; dragging it moves the arm by IK",
            )
            self.gui_drag.on_update(self._on_drag_toggle)
            self.gui_pose_note = gui.add_markdown("")

    def _build_panel(self) -> None:
        gui = self.session.gui
        self.gui_panel = gui.add_panel(visible=False)
        self.gui_panel.dock_left()
        with self.gui_panel.add_tab("Inspector"):
            self.gui_view = gui.add_button_group("View", VIEWS)
            self.gui_view.on_click(lambda event: self.set_view(str(event.target.value)))
            self.gui_verdict = gui.add_markdown(texts.INSPECTOR_PROMPT)
            self.gui_bars = gui.add_html("")
            self.gui_legend = gui.add_markdown(texts.CUBE_LEGEND)
            self.gui_close = gui.add_button("Close inspector")
            self.gui_close.on_click(lambda event: self.close_inspector())
        with self.gui_panel.add_tab("What-if"):
            self.gui_joint = gui.add_dropdown(
                "Failing joint",
                texts.joint_options(self.session.design.failures),
                initial_value=texts.joint_label(self.joint),
                hint="The joint that locks: one of the failure set F",
                disabled=self.joint is None,
            )
            self.gui_joint.on_update(self._on_joint)
            lo, hi = self._lock_range()
            self.gui_lock = gui.add_slider("Lock angle (°)", lo, hi, ANGLE_STEP_DEG, self.lock_deg)
            self.gui_lock.on_update(self._on_lock)
            self.gui_replay = gui.add_button("Replay")
            self.gui_replay.on_click(lambda event: self._animate_what_if())
            self.gui_what_if = gui.add_markdown("")

    def _lock_range(self) -> tuple[float, float]:
        return lock_range(self.session.design, self.joint)

    # -- events --------------------------------------------------------------------------
    def _on_pose_slider(self, k: int) -> Callable[[Any], None]:
        def callback(event: Any) -> None:
            if event.client is None:
                return
            pose = list(self.pose_deg)
            pose[k] = float(event.target.value)
            self.set_pose(pose)

        return callback

    def set_pose(self, pose_deg: Sequence[float], note: str = "") -> None:
        """Pose the arm (degrees), clamped into the artificial limits."""
        with self.session.locked():
            frame = self.session.frame
            q, self.pose_deg = clamp_pose_deg(self.session.design, pose_deg)
            self._animation += 1  # a pose edit ends any what-if animation
            self._showing_what_if = False
            self.shown_q = q
            for k, slider in enumerate(self.gui_pose):
                slider.value = self.pose_deg[k]
            self.gui_pose_note.content = note
            if frame is not None:
                self._redraw_arm(frame.design.reach)
                self._place_handle()

    def _on_drag_toggle(self, event: Any) -> None:
        with self.session.locked():
            on = bool(self.gui_drag.value)
            handle = self.nodes.get("handle")
            if on and handle is None:
                self._make_handle()
            elif handle is not None:
                handle.visible = on

    def _make_handle(self) -> None:
        frame = self.session.frame
        reach = self.session.design.reach if frame is None else frame.design.reach
        handle = self.session.scene.add_transform_controls(
            "/arm_handle",
            scale=HANDLE_SCALE * reach,
            disable_rotations=True,
            active_axes=(True, True, False),
            depth_test=False,
            position=self._tool_position(),
        )
        handle.on_update(self._on_handle)
        self.nodes["handle"] = handle

    def _tool_position(self) -> tuple[float, float, float]:
        return tool_position(self.session.design.links, self.shown_q)

    def _on_handle(self, handle: Any) -> None:
        target = np.asarray(handle.position, dtype=float)[:2]
        self.drag_to(target)

    def drag_to(self, target: npt.ArrayLike) -> bool:
        """Move the tool toward ``target`` by IK inside the artificial limits; True if reached."""
        with self.session.locked():
            design = self.session.design
            limits = artificial_limits(design)
            start, _ = clamp_pose_deg(design, self.pose_deg)
            q, reached = ik_follow(design.links, limits, start, np.asarray(target))
            self.set_pose(np.degrees(q).tolist(), "" if reached else texts.HANDLE_UNREACHABLE)
            return bool(reached)

    def _place_handle(self) -> None:
        handle = self.nodes.get("handle")
        if handle is not None:
            handle.position = self._tool_position()

    def _on_joint(self, event: Any) -> None:
        if event.client is None:
            return
        joint = texts.joint_from_label(str(event.target.value))
        if joint is None:
            return
        with self.session.locked():
            self.joint = joint
            lo, hi = self._lock_range()
            self.lock_deg = (lo + hi) / 2
            self.gui_lock.min, self.gui_lock.max = lo, hi
            self.gui_lock.value = self.lock_deg
            self._resubmit()

    def _on_lock(self, event: Any) -> None:
        if event.client is None:
            return
        self.set_lock(float(event.target.value))

    def set_lock(self, lock_deg: float, joint: int | None = None) -> None:
        """Set the what-if's failing joint (optional) and lock angle (degrees)."""
        with self.session.locked():
            if joint is not None and joint != self.joint:
                if joint not in self.session.design.failures:
                    raise ValueError(
                        f"joint must be in the failure set {self.session.design.failures}, "
                        f"got {joint!r}"
                    )
                self.joint = joint
                self.gui_joint.value = texts.joint_label(joint)
                lo, hi = self._lock_range()
                self.gui_lock.min, self.gui_lock.max = lo, hi
            lo, hi = self._lock_range()
            self.lock_deg = min(max(float(lock_deg), lo), hi)
            self.gui_lock.value = self.lock_deg
            self._resubmit()

    def set_point(self, point: tuple[float, float]) -> None:
        """Inspect ``point`` (what a click on the plane does)."""
        with self.session.locked():
            self.point = (float(point[0]), float(point[1]))
            self.gui_panel.visible = True
            self.gui_verdict.content = texts.verdict_heading(point)
            self._resubmit()

    def close_inspector(self) -> None:
        """Hide the panel and the cube; the arm returns to its pose."""
        with self.session.locked():
            self.point = None
            self.view = None
            self.gui_panel.visible = False
            for key in [k for k in self.nodes if k.startswith("/joint_space")]:
                self.nodes.pop(key).remove()
            self._cube_key = None
            self._cube = None
            if self.camera_view != VIEWS[0]:  # else leave the user's zoom alone
                self.set_view(VIEWS[0])
            self.set_pose(self.pose_deg)

    def set_view(self, name: str) -> None:
        """Point the camera at the plane, the joint-space cube, or both."""
        if name not in VIEWS:
            raise ValueError(f"view must be one of {', '.join(VIEWS)}, got {name!r}")
        self.camera_view = name
        if name == VIEWS[0]:
            self.session.fit_camera()
            return
        camera = self.session.camera
        if camera is None:
            return
        fov, aspect = FOV_RAD, 1.0  # the joint-space view depends on neither
        if name == VIEWS[2]:  # both side by side: fit their width into the view
            try:
                aspect = camera.image_width / max(1, camera.image_height)
            except (AssertionError, ValueError):  # the browser has not reported its size yet
                aspect = 1.0
            fov = float(camera.fov)
        pose = camera_view(name, self.session.design.reach, fov, aspect)
        camera.up_direction = pose.up
        camera.position = pose.position
        camera.look_at = pose.look_at

    # -- the session's frames ------------------------------------------------------------
    def on_frame(self, frame: Frame) -> None:
        """A new design was drawn (under the session's lock): fit pose and what-if to it."""
        design = frame.design
        for k, slider in enumerate(self.gui_pose):
            slider.min, slider.max = slider_range(*design.artificial[k])
        q, pose = clamp_pose_deg(design, self.pose_deg)
        if pose != self.pose_deg or self.view is None:
            self.pose_deg = pose
            self.shown_q = q
            for k, slider in enumerate(self.gui_pose):
                slider.value = pose[k]
        if self.joint not in design.failures:
            self.joint = design.failures[0] if design.failures else None
        options = texts.joint_options(design.failures)
        if tuple(self.gui_joint.options) != options:
            self.gui_joint.options = options
        self.gui_joint.value = texts.joint_label(self.joint)
        self.gui_joint.disabled = self.gui_lock.disabled = self.joint is None
        if self.joint is not None:
            lo, hi = self._lock_range()
            self.gui_lock.min, self.gui_lock.max = lo, hi
            self.lock_deg = min(max(self.lock_deg, lo), hi)
            self.gui_lock.value = self.lock_deg
        self._redraw_arm(design.reach)
        self._place_handle()
        if self.point is not None:
            self._resubmit(frame)

    def arm_q(self) -> npt.NDArray[np.float64]:
        """The configuration drawn now (radians), for export."""
        return np.array(self.shown_q, dtype=float)

    def _resubmit(self, frame: Frame | None = None) -> None:
        frame = frame or self.session.frame
        if frame is None or self.point is None:
            return
        a, b, c = (float(v) for v in np.deg2rad(np.asarray(self.pose_deg)))
        lock = math.radians(self.lock_deg)
        self.worker.submit(
            InspectionRequest(frame.workspace, self.point, (a, b, c), self.joint, lock)
        )

    # -- worker side ---------------------------------------------------------------------
    def _on_error(self, request: InspectionRequest, message: str) -> None:
        with self.session.locked():
            self.gui_verdict.content = texts.inspect_failed(message)

    def _publish(self, view: Inspection) -> None:
        with self.session.locked():
            if self.point is None:
                return  # closed meanwhile
            frame = self.session.frame
            if frame is not None and view.workspace is not frame.workspace:
                return  # a newer design is being inspected
            self.view = view
            with self.session.batch():
                self._draw_cube(view)
                self.gui_verdict.content = texts.verdict_heading(view.point, view.markdown)
                self.gui_bars.content = view.bars_html
                what = view.what_if
                self.gui_what_if.content = texts.NO_WHAT_IF if what is None else what.message
        if view.what_if is not None:
            self._animate_what_if()

    # -- drawing -------------------------------------------------------------------------
    def _redraw_arm(self, reach: float) -> None:
        arm = arm_points(self.session.design.links, self.shown_q)
        self.session.draw_arm(arm, reach)
        what = None if self.view is None else self.view.what_if
        scene = self.session.scene
        if what is not None and self.point is not None and self._showing_what_if:
            locked_at = arm[what.joint - 1]
            self.nodes["/arm/locked"] = scene.add_point_cloud(
                "/arm/locked",
                locked_at[None, :].astype(np.float32),
                style.LOCK_RGB,
                point_size=style.LOCKED_JOINT_SIZE * reach,
                point_shape="circle",
                point_shading="flat",
                position=(0.0, 0.0, LOCKED_JOINT_Z * reach),
            )
        elif "/arm/locked" in self.nodes:
            self.nodes.pop("/arm/locked").remove()
        if self._cube is not None:
            self.nodes["/joint_space/pose"] = scene.add_point_cloud(
                "/joint_space/pose",
                self._cube.to_scene(wrap_angle(self.shown_q))[None, :],
                style.POSE_RGB,
                point_size=style.CUBE_POSE_SIZE * reach,
                point_shape="circle",
                point_shading="flat",
            )

    def _animate_what_if(self) -> None:
        with self.session.locked():
            view = self.view
            path = None if view is None or view.what_if is None else what_if_path(view.what_if)
            if path is None:
                return
            self._animation += 1
            self._showing_what_if = True
            generation = self._animation
        threading.Thread(
            target=self._play, args=(generation, path), name="ftws-what-if", daemon=True
        ).start()

    def _play(self, generation: int, path: npt.NDArray[np.float64]) -> None:
        pause = ANIMATION_S / len(path)
        time.sleep(ANIMATION_LEAD_S)  # show the locked pose first
        for q in path:
            with self.session.locked():
                if generation != self._animation or self.point is None or self._closed:
                    return
                self.shown_q = np.asarray(q, dtype=float)
                self._redraw_arm(self.session.design.reach)
                self._place_handle()
            time.sleep(pause)

    def _draw_cube(self, view: Inspection) -> None:
        scene = self.session.scene
        reach = self.session.design.reach
        cube = cube_frame(reach)
        robot = view.workspace.robot
        key = (reach, robot.artificial, robot.physical)
        if key != self._cube_key:
            self._cube, self._cube_key = cube, key
            full = [JointLimits.full()] * N_JOINTS
            phys = [JointLimits.full() if b is None else b for b in robot.physical]
            for name, limits, rgb, px in (
                ("/joint_space/cube", full, style.CUBE_BOX_RGB, style.CUBE_BOX_PX),
                ("/joint_space/C_B", phys, style.CUBE_CB_RGB, style.CUBE_CB_PX),
                ("/joint_space/C_A", list(robot.artificial), style.CUBE_CA_RGB, style.CUBE_CA_PX),
            ):
                self._lines(name, cube.to_scene(box_segments(limits)), rgb, px)
            axes, labels = cube_axes(cube)
            self._lines("/joint_space/axes", axes, style.POSE_RGB, style.CUBE_AXES_PX)
            for label in labels:
                self.nodes[label.name] = scene.add_label(
                    label.name,
                    label.text,
                    position=label.position,
                    anchor=label.anchor,
                    font_screen_scale=style.CUBE_LABEL_SCALE,
                )
        segs = view.segments
        for name, mask, rgb, px in (
            ("/joint_space/inside", view.inside, style.INSIDE_RGB, style.INSIDE_PX),
            ("/joint_space/outside", ~view.inside, style.OUTSIDE_RGB, style.OUTSIDE_PX),
        ):
            chosen = segs[mask]
            if len(chosen):
                self._lines(name, cube.to_scene(chosen), rgb, px)
            elif name in self.nodes:
                self.nodes.pop(name).remove()
        what = view.what_if
        if what is not None:
            verts, faces = lock_plane(what.joint, what.lock)
            self.nodes["/joint_space/lock_plane"] = scene.add_mesh_simple(
                "/joint_space/lock_plane",
                cube.to_scene(verts),
                faces,
                color=style.LOCK_RGB,
                opacity=style.LOCK_PLANE_OPACITY,
                side="double",
                cast_shadow=False,
                receive_shadow=False,
            )
            if what.post_q is not None:
                self.nodes["/joint_space/post"] = scene.add_point_cloud(
                    "/joint_space/post",
                    cube.to_scene(wrap_angle(what.post_q))[None, :],
                    style.POST_RGB,
                    point_size=style.CUBE_POST_SIZE * reach,
                    point_shape="circle",
                    point_shading="flat",
                )
        else:
            for name in ("/joint_space/lock_plane", "/joint_space/post"):
                if name in self.nodes:
                    self.nodes.pop(name).remove()

    def _lines(self, name: str, segs: npt.NDArray[np.float32], rgb: Any, px: float) -> None:
        self.nodes[name] = self.session.scene.add_line_segments(
            name, segs, rgb, thickness=px, thickness_units="screen"
        )

    def close(self) -> None:
        """Stop the worker and any animation (the tab closed)."""
        with self.session.locked():
            self._closed = True
            self._animation += 1
        self.worker.close()
