"""The GUI's inspector, what-if and arm-pose wiring, on a real viser server (no browser).

The geometry is tested in test_inspector.py; here the session's panel is driven
through the methods its click, sliders and handle call.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from ftws import gui as gs
from ftws.kinematics import forward_kinematics

INSIDE_WF = (0.0, 2.1)  # Fig. 1: WF is the band of radii about 2 to 2.23 around the base
OUTSIDE_WF = (0.0, 3.5)  # in W0 and W1, not in W3


def _wait(predicate, timeout: float = 30.0) -> None:
    deadline = time.monotonic() + timeout
    while not predicate():
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.02)


def _inspect(session, point, joint=None, lock=None):
    panel = session.inspector
    if joint is not None:
        panel.set_lock(lock, joint=joint)
    panel.set_point(point)
    assert panel.worker.wait_idle(30.0)
    _wait(lambda: panel.view is not None and panel.view.point == point)
    return panel.view


def test_clicking_inside_wf_shows_manifolds_inside_ca(session) -> None:
    ws = session.frame.workspace
    assert ws.contains("WF", [INSIDE_WF])[0]
    view = _inspect(session, INSIDE_WF)
    panel = session.inspector
    assert panel.gui_panel.visible
    assert all(view.verdicts[n].member for n in ("W0", "W1", "W2", "W3", "WF"))
    assert "✓ WF" in panel.gui_verdict.content
    # The point is in W0, so part of a manifold lies inside C_A, drawn in colour.
    assert view.inside.any() and "/joint_space/inside" in panel.nodes
    assert "/joint_space/C_A" in panel.nodes and "/joint_space/C_B" in panel.nodes
    # Every drawn manifold point maps back to the clicked point.
    links = np.asarray(session.design.links)
    ends = view.segments.reshape(-1, 3).astype(float)
    xy = forward_kinematics(links, ends)
    assert np.max(np.hypot(*(xy - np.asarray(INSIDE_WF)).T)) < 1e-4  # float32 storage
    assert 'data-uncovered="0"' in panel.gui_bars.content


def test_point_outside_wf_lists_defeating_lock_and_closest_point(session) -> None:
    ws = session.frame.workspace
    assert not ws.contains("WF", [OUTSIDE_WF])[0]
    view = _inspect(session, OUTSIDE_WF)
    assert not view.verdicts["W3"].member and not view.verdicts["WF"].member
    lo, hi = view.verdicts["W3"].uncovered_locks[0]  # radians; the lock slider speaks degrees
    view = _inspect(session, OUTSIDE_WF, joint=3, lock=math.degrees((lo + hi) / 2))
    what = view.what_if
    assert what is not None and what.joint == 3 and not what.reached
    assert what.distance > 0 and "closest" in session.inspector.gui_what_if.content
    assert "/joint_space/lock_plane" in session.inspector.nodes
    assert 'data-uncovered="0"' not in session.inspector.gui_bars.content.split('data-joint="3"')[1]


def test_what_if_animates_the_arm_to_the_post_failure_configuration(session) -> None:
    panel = session.inspector
    view = _inspect(session, INSIDE_WF, joint=2, lock=40.0)
    what = view.what_if
    assert what.reached and what.post_q is not None
    assert what.locked_q[1] == pytest.approx(math.radians(40.0))
    _wait(lambda: np.allclose(panel.shown_q, what.post_q, atol=1e-9), timeout=10.0)
    tool = forward_kinematics(np.asarray(session.design.links), panel.shown_q)
    assert np.allclose(tool, INSIDE_WF, atol=1e-9)
    # The arm's links in the scene show that configuration.
    sent = session.scene_writer.shown("/arm/links")
    assert np.allclose(sent[-1, :2], INSIDE_WF, atol=1e-6)
    # Moving a pose slider ends the what-if: the arm shows the pose again.
    panel.set_pose((0.0, 10.0, 20.0))
    assert np.allclose(np.degrees(panel.shown_q), (0.0, 10.0, 20.0))


def test_pose_sliders_and_handle_stay_inside_the_artificial_limits(session) -> None:
    panel = session.inspector
    panel.set_pose((50.0, -120.0, 170.0))  # A1 = +-11, A2 = +-100, A3 = +-150
    assert panel.pose_deg == pytest.approx((11.0, -100.0, 150.0))
    assert [s.value for s in panel.gui_pose] == pytest.approx([11.0, -100.0, 150.0])
    panel.set_pose((0.0, 0.0, 0.0))
    assert panel.drag_to((2.5, 1.0))
    links = np.asarray(session.design.links)
    assert np.allclose(forward_kinematics(links, np.deg2rad(panel.pose_deg)), (2.5, 1.0))
    # Behind the base: not reachable with |q1| <= 11 degrees; the arm stops inside its limits.
    assert not panel.drag_to((-3.5, 0.0))
    q = np.asarray(panel.pose_deg)
    assert abs(q[0]) <= 11 + 1e-9 and abs(q[1]) <= 100 + 1e-9 and abs(q[2]) <= 150 + 1e-9
    assert "outside what the arm reaches" in panel.gui_pose_note.content


def test_narrower_limits_clamp_the_pose_and_refresh_the_inspection(session) -> None:
    panel = session.inspector
    panel.set_pose((0.0, 90.0, 0.0))
    first = _inspect(session, OUTSIDE_WF)
    session.set_artificial(2, (-60.0, 60.0))
    assert session.worker.wait_idle(30.0)
    assert panel.pose_deg[1] == pytest.approx(60.0)
    assert panel.gui_pose[1].max == pytest.approx(60.0)
    _wait(lambda: panel.view is not first and panel.view.workspace is session.frame.workspace)
    expect = session.frame.workspace.contains("W0", [OUTSIDE_WF])[0]
    assert panel.view.verdicts["W0"].member == expect


def test_failure_set_change_moves_the_what_if_joint(session) -> None:
    panel = session.inspector
    panel.set_lock(0.0, joint=1)
    design = gs.with_failure(session.design, 1, False)
    session.submit(design)
    assert session.worker.wait_idle(30.0)
    assert panel.joint == 2
    assert tuple(panel.gui_joint.options) == ("Joint 2", "Joint 3")
    with pytest.raises(ValueError, match="joint must be in the failure set"):
        panel.set_lock(0.0, joint=1)
    # No joint may fail: nothing to lock, the what-if controls are disabled.
    for j in (2, 3):
        design = gs.with_failure(design, j, False)
    session.submit(design)
    assert session.worker.wait_idle(30.0)
    assert panel.joint is None and panel.gui_joint.disabled and panel.gui_lock.disabled
    view = _inspect(session, INSIDE_WF)
    assert view.what_if is None and "No joint" in panel.gui_what_if.content
    session.submit(gs.with_failure(design, 3, True))
    assert session.worker.wait_idle(30.0)
    assert panel.joint == 3 and not panel.gui_joint.disabled


def test_close_inspector_removes_the_cube(session) -> None:
    panel = session.inspector
    _inspect(session, INSIDE_WF)
    panel.close_inspector()
    assert not panel.gui_panel.visible and panel.point is None
    assert not any(k.startswith("/joint_space") for k in panel.nodes)


def test_clicks_on_the_cube_side_are_not_plane_points(session) -> None:
    reach = session.design.reach
    cube = gs.cube_frame(reach)
    assert gs.plane_edge(reach) == pytest.approx(cube.center[0] - cube.half)
    assert gs.plane_edge(reach) > gs.FIT_MARGIN * reach
