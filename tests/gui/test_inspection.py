"""ftws.gui.inspection: the inspector's computation and the rules its controls follow."""

from __future__ import annotations

import math

import numpy as np
import pytest

import ftws
from ftws import gui as gs

from ._helpers import FIG1, design


def test_inspection_agrees_with_the_workspace() -> None:
    ws = ftws.compute(**FIG1.compute_kwargs())
    point = (0.0, 2.1)  # in WF (the band of radii about 2 to 2.23)
    request = gs.InspectionRequest(ws, point, (0.0, 0.0, 0.0), 2, math.radians(40.0))
    view = gs.inspect(request)
    for name in ftws.REGION_NAMES:
        assert view.verdicts[name].member == bool(ws.contains(name, [point])[0])
    assert view.segments.shape == (len(view.inside), 2, 3)
    assert view.what_if is not None and view.what_if.joint == 2 and view.what_if.reached
    path = gs.what_if_path(view.what_if)
    assert path is not None and len(path) == gs.ANIMATION_FRAMES
    np.testing.assert_allclose(path[0], view.what_if.locked_q, atol=1e-12)
    np.testing.assert_allclose(path[-1], view.what_if.post_q, atol=1e-12)
    assert gs.build_inspection(ws, point, (0, 0, 0), None, 0.0).what_if is None


def test_pose_is_kept_inside_the_artificial_limits() -> None:
    q, pose = gs.clamp_pose_deg(FIG1, (50.0, -120.0, 170.0))
    assert pose == pytest.approx((11.0, -100.0, 150.0))
    np.testing.assert_allclose(q, np.deg2rad(pose), atol=1e-15)
    limits = gs.artificial_limits(FIG1)
    expect = np.deg2rad(FIG1.artificial)
    np.testing.assert_allclose([(a.lower, a.upper) for a in limits], expect, atol=1e-15)


def test_slider_and_lock_ranges_are_never_empty() -> None:
    d = design(artificial=[(-11, 11), (30, 30), (-150, 150)])
    assert gs.lock_range(d, 1) == (-11.0, 11.0)
    assert gs.lock_range(d, 2) == (30.0, 30.0 + gs.ANGLE_STEP_DEG)
    assert gs.lock_range(d, None) == gs.lock_range(d, 1)
    assert gs.slider_range(-5.0, 5.0) == (-5.0, 5.0)


def test_the_handle_sits_on_the_tool_point() -> None:
    q = np.deg2rad([10.0, -20.0, 30.0])
    x, y, z = gs.tool_position(FIG1.links, q)
    np.testing.assert_allclose((x, y), ftws.forward_kinematics(FIG1.links, q), atol=1e-12)
    assert z == pytest.approx(gs.HANDLE_Z * FIG1.reach)


def test_cube_axes_run_from_the_corner_along_each_joint() -> None:
    cube = gs.cube_frame(4.0)
    axes, labels = gs.cube_axes(cube)
    corner = np.asarray(cube.center) - cube.half
    for k in range(3):
        np.testing.assert_allclose(axes[k, 0], corner, rtol=1e-6)  # float32
        step = np.zeros(3)
        step[k] = 2 * cube.half
        np.testing.assert_allclose(axes[k, 1] - axes[k, 0], step, atol=1e-5)
    assert [label.text for label in labels] == [
        "−180°",
        "q1 = 180°",
        "q2 = 180°",
        "q3 = 180°",
        "joint space",
    ]
