"""The GUI's point inspector, failure what-if and arm posing.

Used by :class:`ftws.app.Session`. Clicking the workspace plane opens the
inspector panel for that point: its verdict for every region
(:meth:`ftws.Workspace.explain`), its self-motion manifolds drawn in a
joint-space cube beside the plane (the parts inside the artificial-limit box
``C_A`` in colour, the physical box ``C_B`` and ``C_A`` as wire boxes), and
the projections of the pre-image onto each joint axis as bars against
``A_i``, the uncovered lock angles in red.

The what-if tab locks a failure-prone joint at an angle of ``A_i``; the arm is
drawn locked there and then moves, animated, to the post-failure
configuration that reaches the point (or the closest one, when none does).
The arm itself is posed with joint sliders inside the artificial limits, or
by dragging the end-effector handle, which follows the inverse kinematics
(:func:`ftws.inspector.ik_follow`).

Like :mod:`ftws.app_studies` this module does not import viser; all the
geometry comes from :mod:`ftws.inspector` and :mod:`ftws.selfmotion`.
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from . import gui_state as gs
from . import inspector as ins
from .angles import wrap_angle
from .kinematics import forward_kinematics, joint_positions
from .robot import N_JOINTS, JointLimits
from .selfmotion import SelfMotionManifold, preimage
from .workspace import Verdict, Workspace

if TYPE_CHECKING:  # pragma: no cover
    from .app import Session

__all__ = ["Inspection", "InspectorPanel", "build_inspection", "cube_frame"]

#: The plane's fitted view, in reaches (as :mod:`ftws.app` fits it).
_FIT_MARGIN = 1.12
#: Half the side of the joint-space cube, in reaches.
CUBE_HALF = 0.85
#: Gap between the plane's fitted reach and the cube, in reaches.
CUBE_GAP = 0.45
#: Frames and seconds of the what-if animation (locked pose -> post-failure pose).
ANIMATION_FRAMES = 24
ANIMATION_S = 0.9
_INSIDE_RGB = (117, 41, 160)  # purple: the part of a manifold inside C_A
_OUTSIDE_RGB = (120, 120, 120)
_CA_RGB = (0, 114, 178)
_CB_RGB = (150, 150, 150)
_LOCK_RGB = (214, 39, 40)
_POSE_RGB = (20, 20, 20)
_POST_RGB = (214, 39, 40)
_VIEWS = ("Workspace", "Joint space", "Both")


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


def cube_frame(reach: float, fit_margin: float = _FIT_MARGIN) -> CubeFrame:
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


@dataclass(frozen=True, eq=False)
class Inspection:
    """Everything the inspector shows for one point, computed off the event thread.

    Attributes
    ----------
    point : tuple of 2 float
    workspace : Workspace
    manifolds : list of SelfMotionManifold
        The point's pre-image within the physical limits.
    verdicts : dict of str to Verdict
    segments : ndarray, shape (M, 2, 3)
        Manifold segments in joint space (radians).
    inside : ndarray of bool, shape (M,)
        Which segments lie inside ``C_A``.
    markdown : str
        The verdicts, from :func:`ftws.inspector.verdict_markdown`.
    bars_html : str
        Projection bars, from :func:`ftws.inspector.projection_bars_html`.
    what_if : WhatIf or None
        The failure what-if for the chosen joint and lock angle (None when no
        joint may fail).
    """

    point: tuple[float, float]
    workspace: Workspace
    manifolds: list[SelfMotionManifold]
    verdicts: dict[str, Verdict]
    segments: npt.NDArray[np.float32]
    inside: npt.NDArray[np.bool_]
    markdown: str
    bars_html: str
    what_if: ins.WhatIf | None


@dataclass(frozen=True, eq=False)
class _Request:
    workspace: Workspace
    point: tuple[float, float]
    pose: tuple[float, float, float]  # radians
    joint: int | None
    lock: float  # radians


def _artificial_deg(ws: Workspace) -> list[tuple[float, float]]:
    return [(math.degrees(a.lower), math.degrees(a.upper)) for a in ws.robot.artificial]


def build_inspection(
    ws: Workspace,
    point: tuple[float, float],
    pose: npt.ArrayLike,
    joint: int | None,
    lock: float,
) -> Inspection:
    """Compute the inspector's contents for ``point`` (pure; the worker runs it).

    Parameters
    ----------
    ws : Workspace
    point : tuple of 2 float
    pose : array_like, shape (3,)
        The arm's pose (radians), where the what-if starts.
    joint : int or None
        The failing joint of the what-if (None: no what-if).
    lock : float
        Its lock angle, radians.

    Examples
    --------
    >>> from ftws import compute
    >>> ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> view = build_inspection(ws, (2.0, 1.0), (0, 0, 0), 3, 0.0)
    >>> view.verdicts["WF"].member == bool(ws.contains("WF", [(2.0, 1.0)])[0])
    True
    >>> view.what_if.reached
    True
    """
    robot = ws.robot
    manifolds = preimage(robot.links, point, physical=list(robot.physical))
    verdicts = ws.explain(point)
    segments, inside = ins.manifold_segments(manifolds, robot.artificial, links=robot.links)
    covered = [ins.covered_intervals(manifolds, j) for j in range(1, N_JOINTS + 1)]
    uncovered = [
        list(verdicts[f"W{j}"].uncovered) if j in robot.failures else []
        for j in range(1, N_JOINTS + 1)
    ]
    bars = ins.projection_bars_html(_artificial_deg(ws), covered, uncovered, robot.failures)
    what = None
    if joint is not None:
        what = ins.what_if(robot, point, joint, lock, np.asarray(pose, dtype=float))
    return Inspection(
        point=(float(point[0]), float(point[1])),
        workspace=ws,
        manifolds=manifolds,
        verdicts=verdicts,
        segments=segments,
        inside=inside,
        markdown=ins.verdict_markdown(verdicts, robot.failures),
        bars_html=bars,
        what_if=what,
    )


#: The what-if dropdown's entry when the failure set is empty.
_NO_JOINT = "(no joint in F)"


def _joint_label(joint: int | None) -> str:
    return _NO_JOINT if joint is None else f"Joint {joint}"


def _joint_options(failures: tuple[int, ...]) -> tuple[str, ...]:
    return tuple(_joint_label(j) for j in failures) or (_NO_JOINT,)


class InspectorPanel:
    """One session's inspector panel, joint-space cube, what-if and arm pose.

    Parameters
    ----------
    session : Session
        The owner: its lock, target, frame and arm drawing are used.
    """

    def __init__(self, session: Session) -> None:
        self.session = session
        design = session.design
        #: The arm's pose (degrees, inside the artificial limits).
        self.pose_deg: tuple[float, float, float] = gs.arm_q_deg(design)
        #: The configuration drawn (radians): the pose, or a what-if's frame.
        self.shown_q = np.deg2rad(np.asarray(self.pose_deg))
        self.point: tuple[float, float] | None = None
        self.view: Inspection | None = None
        self.joint: int | None = design.failures[0] if design.failures else None
        self.lock_deg = 0.0 if self.joint is None else sum(design.artificial[self.joint - 1]) / 2
        self._nodes: dict[str, Any] = {}
        self._animation = 0  # generation of the running animation
        self._showing_what_if = False  # the arm shows a what-if, not the pose
        self._closed = False
        #: The camera preset last chosen with the View buttons.
        self.camera_view = "Workspace"
        self._cube: CubeFrame | None = None
        self._cube_key: object = None
        self._lock = session._lock
        self.worker: gs.LatestWorker[_Request, Inspection] = gs.LatestWorker(
            self._build,
            self._publish,
            on_error=self._on_error,
            name=f"ftws-inspector-{getattr(session.target, 'client_id', 'server')}",
        )
        self._build_pose_controls()
        self._build_panel()

    # -- controls ----------------------------------------------------------------------
    def _build_pose_controls(self) -> None:
        gui = self.session.target.gui
        design = self.session.design
        self.gui_pose = []
        with gui.add_folder("Arm pose"):
            for k in range(N_JOINTS):
                lo, hi = design.artificial[k]
                slider = gui.add_slider(
                    f"q{k + 1} (°)",
                    lo,
                    hi if hi > lo else lo + gs.ANGLE_STEP_DEG,
                    gs.ANGLE_STEP_DEG,
                    self.pose_deg[k],
                    hint=f"Joint {k + 1}, inside its artificial limits A{k + 1}",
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
        gui = self.session.target.gui
        self.gui_panel = gui.add_panel(visible=False)
        self.gui_panel.dock_left()
        with self.gui_panel.add_tab("Inspector"):
            self.gui_view = gui.add_button_group("View", _VIEWS)
            self.gui_view.on_click(lambda event: self.set_view(str(event.target.value)))
            self.gui_verdict = gui.add_markdown("Click the plane to inspect a point.")
            self.gui_bars = gui.add_html("")
            self.gui_legend = gui.add_markdown(
                "<small>Cube: joint space (q1, q2, q3) in [-180°, 180°]; "
                "blue box C_A (artificial), grey box C_B (physical); manifolds purple "
                "inside C_A, grey outside; red plane: the what-if lock.</small>"
            )
            self.gui_close = gui.add_button("Close inspector")
            self.gui_close.on_click(lambda event: self.close_inspector())
        with self.gui_panel.add_tab("What-if"):
            self.gui_joint = gui.add_dropdown(
                "Failing joint",
                _joint_options(self.session.design.failures),
                initial_value=_joint_label(self.joint),
                hint="The joint that locks: one of the failure set F",
                disabled=self.joint is None,
            )
            self.gui_joint.on_update(self._on_joint)
            lo, hi = self._lock_range()
            self.gui_lock = gui.add_slider(
                "Lock angle (°)", lo, hi, gs.ANGLE_STEP_DEG, self.lock_deg
            )
            self.gui_lock.on_update(self._on_lock)
            self.gui_replay = gui.add_button("Replay")
            self.gui_replay.on_click(lambda event: self._animate_what_if())
            self.gui_what_if = gui.add_markdown("")

    def _lock_range(self) -> tuple[float, float]:
        j = self.joint or 1
        lo, hi = self.session.design.artificial[j - 1]
        return (lo, hi if hi > lo else lo + gs.ANGLE_STEP_DEG)

    # -- events --------------------------------------------------------------------------
    def _on_pose_slider(self, k: int):  # noqa: ANN202 - a callback factory
        def callback(event: Any) -> None:
            if event.client is None:
                return
            pose = list(self.pose_deg)
            pose[k] = float(event.target.value)
            self.set_pose(pose)

        return callback

    def set_pose(self, pose_deg: Any, note: str = "") -> None:
        """Pose the arm (degrees), clamped into the artificial limits."""
        with self._lock:
            frame = self.session.frame
            limits = self._artificial(self.session.design)
            q = ins.clamp_pose(np.deg2rad(np.asarray(pose_deg, dtype=float)), limits)
            self.pose_deg = tuple(float(v) for v in np.degrees(q))  # type: ignore[assignment]
            self._animation += 1  # a pose edit ends any what-if animation
            self._showing_what_if = False
            self.shown_q = q
            for k, slider in enumerate(self.gui_pose):
                slider.value = self.pose_deg[k]
            self.gui_pose_note.content = note
            if frame is not None:
                self._draw_arm(frame.design.reach)
                self._place_handle()

    def _on_drag_toggle(self, event: Any) -> None:
        with self._lock:
            on = bool(self.gui_drag.value)
            handle = self._nodes.get("handle")
            if on and handle is None:
                self._make_handle()
            elif handle is not None:
                handle.visible = on

    def _make_handle(self) -> None:
        scene = self.session.target.scene
        frame = self.session.frame
        reach = self.session.design.reach if frame is None else frame.design.reach
        handle = scene.add_transform_controls(
            "/arm_handle",
            scale=0.22 * reach,
            disable_rotations=True,
            active_axes=(True, True, False),
            depth_test=False,
            position=self._tool_position(),
        )
        handle.on_update(self._on_handle)
        self._nodes["handle"] = handle

    def _tool_position(self) -> tuple[float, float, float]:
        links = np.asarray(self.session.design.links)
        xy = forward_kinematics(links, self.shown_q)
        return (float(xy[0]), float(xy[1]), 0.012 * float(links.sum()))

    def _on_handle(self, handle: Any) -> None:
        target = np.asarray(handle.position, dtype=float)[:2]
        self.drag_to(target)

    def drag_to(self, target: npt.ArrayLike) -> bool:
        """Move the tool toward ``target`` by IK inside the artificial limits; True if reached."""
        with self._lock:
            design = self.session.design
            limits = self._artificial(design)
            start = ins.clamp_pose(np.deg2rad(np.asarray(self.pose_deg)), limits)
            q, reached = ins.ik_follow(design.links, limits, start, np.asarray(target))
            note = (
                ""
                if reached
                else "The handle is outside what the arm reaches inside its artificial limits; "
                "the tool stops at the nearest point it can reach from here."
            )
            self.set_pose(np.degrees(q), note)
            return bool(reached)

    def _place_handle(self) -> None:
        handle = self._nodes.get("handle")
        if handle is not None:
            handle.position = self._tool_position()

    def _on_joint(self, event: Any) -> None:
        if event.client is None or str(event.target.value) == _NO_JOINT:
            return
        joint = int(str(event.target.value).split()[-1])
        with self._lock:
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
        with self._lock:
            if joint is not None and joint != self.joint:
                if joint not in self.session.design.failures:
                    raise ValueError(
                        f"joint must be in the failure set {self.session.design.failures}, "
                        f"got {joint!r}"
                    )
                self.joint = joint
                self.gui_joint.value = _joint_label(joint)
                lo, hi = self._lock_range()
                self.gui_lock.min, self.gui_lock.max = lo, hi
            lo, hi = self._lock_range()
            self.lock_deg = min(max(float(lock_deg), lo), hi)
            self.gui_lock.value = self.lock_deg
            self._resubmit()

    def set_point(self, point: tuple[float, float]) -> None:
        """Inspect ``point`` (what a click on the plane does)."""
        with self._lock:
            self.point = (float(point[0]), float(point[1]))
            self.gui_panel.visible = True
            self.gui_verdict.content = f"**Point ({point[0]:.3f}, {point[1]:.3f})** · computing…"
            self._resubmit()

    def close_inspector(self) -> None:
        """Hide the panel and the cube; the arm returns to its pose."""
        with self._lock:
            self.point = None
            self.view = None
            self.gui_panel.visible = False
            for key in [k for k in self._nodes if k.startswith("/joint_space")]:
                self._nodes.pop(key).remove()
            self._cube_key = None
            self._cube = None
            if self.camera_view != "Workspace":  # else leave the user's zoom alone
                self.set_view("Workspace")
            self.set_pose(self.pose_deg)

    def set_view(self, name: str) -> None:
        """Point the camera at the plane, the joint-space cube, or both."""
        if name not in _VIEWS:
            raise ValueError(f"view must be one of {', '.join(_VIEWS)}, got {name!r}")
        self.camera_view = name
        camera = getattr(self.session.target, "camera", None)
        reach = self.session.design.reach
        if name == "Workspace":
            self.session._fit_camera(reach)
            return
        if camera is None:
            return
        cube = cube_frame(reach)
        c = np.asarray(cube.center)
        if name == "Joint space":
            eye = c + cube.half * np.array([2.3, -3.9, 2.7])
            look = c
        else:  # the plane and the cube side by side, seen from the front and above
            left, right = -_FIT_MARGIN * reach, c[0] + cube.half
            look = np.array([(left + right) / 2, 0.0, 0.5 * cube.half])
            try:
                aspect = camera.image_width / max(1, camera.image_height)
            except (AssertionError, ValueError):  # the browser has not reported its size yet
                aspect = 1.0
            fov = float(camera.fov)
            distance = 0.7 * (right - left) / (math.tan(fov / 2) * min(1.0, aspect))
            eye = look + distance * np.array([0.0, -0.8, 0.6])
        camera.up_direction = (0.0, 0.0, 1.0)
        camera.position = tuple(eye)
        camera.look_at = tuple(look)

    # -- the session's hooks -----------------------------------------------------------
    def on_frame(self, frame: gs.Frame) -> None:
        """A new design was drawn (under the session's lock): fit pose and what-if to it."""
        design = frame.design
        limits = self._artificial(design)
        for k, slider in enumerate(self.gui_pose):
            lo, hi = design.artificial[k]
            slider.min, slider.max = lo, (hi if hi > lo else lo + gs.ANGLE_STEP_DEG)
        q = ins.clamp_pose(np.deg2rad(np.asarray(self.pose_deg)), limits)
        pose = tuple(float(v) for v in np.degrees(q))
        if pose != self.pose_deg or self.view is None:
            self.pose_deg = pose  # type: ignore[assignment]
            self.shown_q = q
            for k, slider in enumerate(self.gui_pose):
                slider.value = pose[k]
        if self.joint not in design.failures:
            self.joint = design.failures[0] if design.failures else None
        options = _joint_options(design.failures)
        if tuple(self.gui_joint.options) != options:
            self.gui_joint.options = options
        self.gui_joint.value = _joint_label(self.joint)
        self.gui_joint.disabled = self.gui_lock.disabled = self.joint is None
        if self.joint is not None:
            lo, hi = self._lock_range()
            self.gui_lock.min, self.gui_lock.max = lo, hi
            self.lock_deg = min(max(self.lock_deg, lo), hi)
            self.gui_lock.value = self.lock_deg
        self._draw_arm(design.reach)
        self._place_handle()
        if self.point is not None:
            self._resubmit(frame)

    def arm_q(self) -> npt.NDArray[np.float64]:
        """The configuration drawn now (radians), for export."""
        return np.array(self.shown_q, dtype=float)

    def _resubmit(self, frame: gs.Frame | None = None) -> None:
        frame = frame or self.session.frame
        if frame is None or self.point is None:
            return
        pose = tuple(float(v) for v in np.deg2rad(np.asarray(self.pose_deg)))
        lock = math.radians(self.lock_deg)
        self.worker.submit(_Request(frame.workspace, self.point, pose, self.joint, lock))  # type: ignore[arg-type]

    @staticmethod
    def _artificial(design: gs.Design) -> list[JointLimits]:
        return [JointLimits(math.radians(lo), math.radians(hi)) for lo, hi in design.artificial]

    # -- worker side ---------------------------------------------------------------------
    def _build(self, request: _Request) -> Inspection:
        return build_inspection(
            request.workspace, request.point, request.pose, request.joint, request.lock
        )

    def _on_error(self, request: _Request, message: str) -> None:
        with self._lock:
            self.gui_verdict.content = f"⚠ **Could not inspect the point:** {message}"

    def _publish(self, view: Inspection) -> None:
        with self._lock:
            if self.point is None:
                return  # closed meanwhile
            if (
                self.session.frame is not None
                and view.workspace is not self.session.frame.workspace
            ):
                return  # a newer design is being inspected
            self.view = view
            with self.session.target.atomic():
                self._draw_cube(view)
                self.gui_verdict.content = (
                    f"**Point ({view.point[0]:.3f}, {view.point[1]:.3f})**\n\n{view.markdown}"
                )
                self.gui_bars.content = view.bars_html
                what = view.what_if
                self.gui_what_if.content = (
                    "No joint of the failure set F may fail." if what is None else what.message
                )
            self.session.target.flush()
        if view.what_if is not None:
            self._animate_what_if()

    # -- drawing -------------------------------------------------------------------------
    def _draw_arm(self, reach: float) -> None:
        links = np.asarray(self.session.design.links)
        pts = np.asarray(joint_positions(links, self.shown_q), dtype=float)
        arm = np.column_stack([pts, np.zeros(len(pts))])
        self.session._draw_arm(arm, reach)
        what = None if self.view is None else self.view.what_if
        scene = self.session.target.scene
        if what is not None and self.point is not None and self._showing_what_if:
            locked_at = arm[what.joint - 1]
            self._nodes["/arm/locked"] = scene.add_point_cloud(
                "/arm/locked",
                locked_at[None, :].astype(np.float32),
                _LOCK_RGB,
                point_size=0.05 * reach,
                point_shape="circle",
                point_shading="flat",
                position=(0.0, 0.0, 0.0115 * reach),
            )
        elif "/arm/locked" in self._nodes:
            self._nodes.pop("/arm/locked").remove()
        if self._cube is not None:
            self._nodes["/joint_space/pose"] = scene.add_point_cloud(
                "/joint_space/pose",
                self._cube.to_scene(wrap_angle(self.shown_q))[None, :],
                _POSE_RGB,
                point_size=0.045 * reach,
                point_shape="circle",
                point_shading="flat",
            )

    def _animate_what_if(self) -> None:
        with self._lock:
            view = self.view
            if view is None or view.what_if is None or view.what_if.post_q is None:
                return
            self._animation += 1
            self._showing_what_if = True
            generation = self._animation
            path = ins.interpolate(view.what_if.locked_q, view.what_if.post_q, ANIMATION_FRAMES)
        threading.Thread(
            target=self._play, args=(generation, path), name="ftws-what-if", daemon=True
        ).start()

    def _play(self, generation: int, path: npt.NDArray[np.float64]) -> None:
        pause = ANIMATION_S / len(path)
        time.sleep(0.25)  # show the locked pose first
        for q in path:
            with self._lock:
                if generation != self._animation or self.point is None or self._closed:
                    return
                self.shown_q = np.asarray(q, dtype=float)
                self._draw_arm(self.session.design.reach)
                self._place_handle()
            time.sleep(pause)

    def _draw_cube(self, view: Inspection) -> None:
        scene = self.session.target.scene
        design = self.session.design
        reach = design.reach
        cube = cube_frame(reach)
        robot = view.workspace.robot
        key = (reach, robot.artificial, robot.physical)
        if key != self._cube_key:
            self._cube, self._cube_key = cube, key
            full = [JointLimits.full()] * N_JOINTS
            phys = [JointLimits.full() if b is None else b for b in robot.physical]
            for name, limits, rgb, px in (
                ("/joint_space/cube", full, (200, 200, 200), 1.0),
                ("/joint_space/C_B", phys, _CB_RGB, 2.0),
                ("/joint_space/C_A", list(robot.artificial), _CA_RGB, 3.0),
            ):
                self._lines(name, cube.to_scene(ins.box_segments(limits)), rgb, px)
            h = cube.half
            c = np.asarray(cube.center)
            corner = c - h  # q = (-180, -180, -180) degrees
            axes = np.repeat(corner[None, None, :], 3, axis=0).astype(np.float32)
            axes = np.concatenate([axes, axes], axis=1)
            for k in range(N_JOINTS):
                axes[k, 1, k] += 2 * h
            self._lines("/joint_space/axes", axes, _POSE_RGB, 2.5)
            self._label("/joint_space/origin", "−180°", corner, "top-right")
            for k, anchor in enumerate(("top-center", "center-left", "bottom-center")):
                tip = corner.copy()
                tip[k] += 2 * h
                self._label(f"/joint_space/label_q{k + 1}", f"q{k + 1} = 180°", tip, anchor)
            top = np.array([c[0], c[1] + h, c[2] + h])
            self._label("/joint_space/title", "joint space", top, "bottom-center")
        segs = view.segments
        for name, mask, rgb, px in (
            ("/joint_space/inside", view.inside, _INSIDE_RGB, 4.0),
            ("/joint_space/outside", ~view.inside, _OUTSIDE_RGB, 2.0),
        ):
            chosen = segs[mask]
            if len(chosen):
                self._lines(name, cube.to_scene(chosen), rgb, px)
            elif name in self._nodes:
                self._nodes.pop(name).remove()
        what = view.what_if
        if what is not None:
            verts, faces = ins.lock_plane(what.joint, what.lock)
            self._nodes["/joint_space/lock_plane"] = scene.add_mesh_simple(
                "/joint_space/lock_plane",
                cube.to_scene(verts),
                faces,
                color=_LOCK_RGB,
                opacity=0.18,
                side="double",
                cast_shadow=False,
                receive_shadow=False,
            )
            if what.post_q is not None:
                self._nodes["/joint_space/post"] = scene.add_point_cloud(
                    "/joint_space/post",
                    cube.to_scene(wrap_angle(what.post_q))[None, :],
                    _POST_RGB,
                    point_size=0.05 * reach,
                    point_shape="circle",
                    point_shading="flat",
                )
        else:
            for name in ("/joint_space/lock_plane", "/joint_space/post"):
                if name in self._nodes:
                    self._nodes.pop(name).remove()

    def _label(self, name: str, text: str, at: npt.ArrayLike, anchor: Any) -> None:
        pos = tuple(float(v) for v in np.asarray(at))
        self._nodes[name] = self.session.target.scene.add_label(
            name, text, position=pos, anchor=anchor, font_screen_scale=0.9
        )

    def _lines(self, name: str, segs: npt.NDArray[np.float32], rgb: Any, px: float) -> None:
        self._nodes[name] = self.session.target.scene.add_line_segments(
            name, segs, rgb, thickness=px, thickness_units="screen"
        )

    def close(self) -> None:
        """Stop the worker and any animation (the tab closed)."""
        with self._lock:
            self._closed = True
            self._animation += 1
        self.worker.close()
