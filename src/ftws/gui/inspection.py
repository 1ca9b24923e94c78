"""The pure part of the point inspector, the failure what-if and the arm pose.

Clicking the plane inspects a point: :func:`build_inspection` computes its
verdict for every region (:meth:`ftws.Workspace.explain`), its self-motion
manifolds cut by the artificial-limit box ``C_A``, the per-joint projection
bars and the what-if of the chosen failing joint. The rest are the small
rules the inspector's controls follow (slider ranges, the pose kept inside
``C_A``, the tool point, the what-if animation's path) and the decoration of
the joint-space cube. The viser side is :mod:`ftws.app_inspector`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..kinematics import forward_kinematics
from ..names import JOINTS, post_failure_region
from ..robot import Design, JointLimits
from ..selfmotion import SelfMotionManifold, preimage
from ..whatif import WhatIf, clamp_pose, interpolate, what_if
from ..workspace import Verdict, Workspace
from .constants import ANGLE_STEP_DEG
from .cube import covered_intervals, manifold_segments
from .inspector_texts import projection_bars_html, verdict_markdown
from .layout import HANDLE_Z, CubeFrame

__all__ = [
    "ANIMATION_FRAMES",
    "ANIMATION_LEAD_S",
    "ANIMATION_S",
    "CubeLabel",
    "Inspection",
    "InspectionRequest",
    "artificial_limits",
    "build_inspection",
    "clamp_pose_deg",
    "cube_axes",
    "inspect",
    "lock_range",
    "slider_range",
    "tool_position",
    "what_if_path",
]

#: Frames and seconds of the what-if animation (locked pose -> post-failure pose).
ANIMATION_FRAMES = 24
ANIMATION_S = 0.9
#: Seconds the locked pose is shown before the animation starts.
ANIMATION_LEAD_S = 0.25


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
        The verdicts, from :func:`ftws.gui.inspector_texts.verdict_markdown`.
    bars_html : str
        Projection bars, from :func:`ftws.gui.inspector_texts.projection_bars_html`.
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
    what_if: WhatIf | None


@dataclass(frozen=True, eq=False)
class InspectionRequest:
    """What the inspector's worker is asked to compute (see :func:`build_inspection`).

    Attributes
    ----------
    workspace : Workspace
    point : tuple of 2 float
    pose : tuple of 3 float
        The arm's pose, radians.
    joint : int or None
        The what-if's failing joint.
    lock : float
        Its lock angle, radians.
    """

    workspace: Workspace
    point: tuple[float, float]
    pose: tuple[float, float, float]
    joint: int | None
    lock: float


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
    segments, inside = manifold_segments(manifolds, robot.artificial, links=robot.links)
    covered = [covered_intervals(manifolds, j) for j in JOINTS]
    uncovered = [
        list(verdicts[post_failure_region(j)].uncovered_locks) if j in robot.failures else []
        for j in JOINTS
    ]
    bars = projection_bars_html(robot.artificial, covered, uncovered, robot.failures)
    what = None
    if joint is not None:
        what = what_if(robot, point, joint, lock, np.asarray(pose, dtype=float))
    return Inspection(
        point=(float(point[0]), float(point[1])),
        workspace=ws,
        manifolds=manifolds,
        verdicts=verdicts,
        segments=segments,
        inside=inside,
        markdown=verdict_markdown(verdicts, robot.failures),
        bars_html=bars,
        what_if=what,
    )


def inspect(request: InspectionRequest) -> Inspection:
    """:func:`build_inspection` of a request (what the inspector's worker runs)."""
    return build_inspection(
        request.workspace, request.point, request.pose, request.joint, request.lock
    )


def artificial_limits(design: Design) -> list[JointLimits]:
    """The artificial limits of ``design`` in radians, one per joint.

    Examples
    --------
    >>> d = Design.from_values([1, 2, 1], [(-180, 180), (0, 0), (0, 90)])
    >>> round(artificial_limits(d)[2].upper, 6)
    1.570796
    """
    return [JointLimits(math.radians(lo), math.radians(hi)) for lo, hi in design.artificial]


def slider_range(lo: float, hi: float) -> tuple[float, float]:
    """The range of a slider over ``[lo, hi]`` degrees: one step wide when ``lo == hi``.

    Examples
    --------
    >>> slider_range(-11, 11), slider_range(20, 20)
    ((-11, 11), (20, 20.5))
    """
    return (lo, hi if hi > lo else lo + ANGLE_STEP_DEG)


def lock_range(design: Design, joint: int | None) -> tuple[float, float]:
    """The lock-angle slider's range for ``joint`` (joint 1's when ``None``): its ``A_i``.

    Examples
    --------
    >>> lock_range(Design.from_values([1, 2, 1], [(-11, 11), (-100, 100), (5, 5)]), 3)
    (5.0, 5.5)
    """
    lo, hi = design.artificial[(joint or JOINTS[0]) - 1]
    return slider_range(lo, hi)


def clamp_pose_deg(
    design: Design, pose_deg: npt.ArrayLike
) -> tuple[npt.NDArray[np.float64], tuple[float, float, float]]:
    """A pose (degrees) moved into the artificial limits: in radians, and in degrees.

    Examples
    --------
    >>> d = Design.from_values([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> clamp_pose_deg(d, (50, -120, 0))[1]
    (11.0, -100.0, 0.0)
    """
    q = clamp_pose(np.deg2rad(np.asarray(pose_deg, dtype=float)), artificial_limits(design))
    a, b, c = (float(v) for v in np.degrees(q))
    return q, (a, b, c)


def tool_position(links: Sequence[float], q: npt.ArrayLike) -> tuple[float, float, float]:
    """Where the end-effector handle sits: the tool point of ``q`` (radians), just above the plane.

    Examples
    --------
    >>> tool_position((1.0, 2.0, 1.0), (0.0, 0.0, 0.0))[:2]
    (4.0, 0.0)
    """
    xy = forward_kinematics(list(links), np.asarray(q, dtype=float))
    return (float(xy[0]), float(xy[1]), HANDLE_Z * float(sum(links)))


def what_if_path(what: WhatIf) -> npt.NDArray[np.float64] | None:
    """The configurations of the what-if animation, locked pose to post-failure pose.

    ``None`` when no post-failure configuration reaches the point's neighbourhood.
    """
    if what.post_q is None:
        return None
    return interpolate(what.locked_q, what.post_q, ANIMATION_FRAMES)


@dataclass(frozen=True)
class CubeLabel:
    """One label of the joint-space cube.

    Attributes
    ----------
    name : str
        Scene node name.
    text : str
    position : tuple of 3 float
    anchor : str
        viser's label anchor (e.g. ``"top-right"``).
    """

    name: str
    text: str
    position: tuple[float, float, float]
    anchor: str


_AXIS_ANCHORS = ("top-center", "center-left", "bottom-center")


def _xyz(values: npt.ArrayLike) -> tuple[float, float, float]:
    x, y, z = (float(v) for v in np.asarray(values, dtype=float))
    return (x, y, z)


def cube_axes(cube: CubeFrame) -> tuple[npt.NDArray[np.float32], list[CubeLabel]]:
    """The cube's q1, q2, q3 axes from its ``(-180, -180, -180)`` corner, and its labels.

    Returns
    -------
    axes : ndarray, shape (3, 2, 3), float32
        One segment per joint axis.
    labels : list of CubeLabel
        The corner, each axis's far end and the cube's title.

    Examples
    --------
    >>> from ftws.gui.layout import cube_frame
    >>> axes, labels = cube_axes(cube_frame(4.0))
    >>> axes.shape, [label.text for label in labels][:2]
    ((3, 2, 3), ['−180°', 'q1 = 180°'])
    """
    h = cube.half
    c = np.asarray(cube.center)
    corner = c - h  # q = (-180, -180, -180) degrees
    axes = np.repeat(corner[None, None, :], 3, axis=0).astype(np.float32)
    axes = np.concatenate([axes, axes], axis=1)
    labels = [CubeLabel("/joint_space/origin", "−180°", _xyz(corner), "top-right")]
    for k, (j, anchor) in enumerate(zip(JOINTS, _AXIS_ANCHORS)):
        axes[k, 1, k] += 2 * h
        tip = corner.copy()
        tip[k] += 2 * h
        labels.append(CubeLabel(f"/joint_space/label_q{j}", f"q{j} = 180°", _xyz(tip), anchor))
    top = (c[0], c[1] + h, c[2] + h)
    labels.append(CubeLabel("/joint_space/title", "joint space", _xyz(top), "bottom-center"))
    return axes, labels
