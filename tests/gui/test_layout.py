"""ftws.gui.layout: where the camera, the layers, the grid and the joint-space cube go."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ftws import gui as gs


def test_the_top_view_fits_the_whole_reach_with_the_margin() -> None:
    fov = math.radians(60.0)
    for aspect in (0.5, 1.0, 2.0):
        height = gs.camera_height(4.0, fov, aspect)
        # Half the narrower side of the view at the plane is FIT_MARGIN reaches.
        half = height * math.tan(fov / 2) * min(1.0, aspect)
        assert half == pytest.approx(gs.FIT_MARGIN * 4.0, rel=1e-12)  # rounding only
        pose = gs.camera_view("Workspace", 4.0, fov, aspect)
        assert pose.position == (0.0, 0.0, height)
        assert pose.look_at == (0.0, 0.0, 0.0) and pose.up == (0.0, 1.0, 0.0)


def test_the_cube_views_look_at_the_cube_and_at_both() -> None:
    reach = 4.0
    cube = gs.cube_frame(reach)
    cube_pose = gs.camera_view("Joint space", reach, math.radians(50.0))
    assert cube_pose.look_at == pytest.approx(cube.center)
    assert cube_pose.up == (0.0, 0.0, 1.0)
    both = gs.camera_view("Both", reach, math.radians(50.0), 1.6)
    # Halfway between the plane's left edge and the cube's right side.
    middle = (-gs.FIT_MARGIN * reach + cube.center[0] + cube.half) / 2
    assert both.look_at[0] == pytest.approx(middle)
    assert both.position[1] < 0 < both.position[2]  # in front and above
    with pytest.raises(ValueError, match="view must be one of Workspace, Joint space, Both"):
        gs.camera_view("Top", reach, 1.0)


def test_refit_only_beyond_the_ratio() -> None:
    assert not gs.needs_refit(4.0, 4.0)
    assert not gs.needs_refit(4.0 * 0.99 * gs.REFIT_RATIO, 4.0)
    assert gs.needs_refit(4.0 * 1.01 * gs.REFIT_RATIO, 4.0)
    assert gs.needs_refit(4.0 / (1.01 * gs.REFIT_RATIO), 4.0)
    assert gs.needs_refit(4.0, 0.0)  # never fitted


def test_the_cube_stands_on_the_plane_right_of_the_fitted_view() -> None:
    reach = 3.0
    cube = gs.cube_frame(reach)
    assert cube.center[2] == pytest.approx(cube.half)  # resting on z = 0
    assert gs.plane_edge(reach) == pytest.approx(cube.center[0] - cube.half)
    assert gs.plane_edge(reach) == pytest.approx((gs.FIT_MARGIN + gs.CUBE_GAP) * reach)
    corners = cube.to_scene(np.array([[-np.pi] * 3, [np.pi] * 3]))
    np.testing.assert_allclose(corners[1] - corners[0], 2 * cube.half, rtol=1e-6)  # float32


def test_layers_stack_in_order_and_the_grid_covers_the_view() -> None:
    heights = [gs.layer_height(n, 2.0) for n in gs.LAYER_NAMES]
    assert heights == sorted(heights) and len(set(heights)) == len(heights)
    assert gs.GRID_Z < 0 < gs.ARM_Z
    for reach in (0.3, 4.0, 15.0):
        assert gs.grid_extent(reach) >= gs.FIT_MARGIN * reach


def test_a_click_ray_meets_the_plane_once_or_never() -> None:
    assert gs.plane_point((1.0, -2.0, 4.0), (0.5, 0.0, -1.0)) == pytest.approx((3.0, -2.0))
    assert gs.plane_point((1.0, -2.0, 4.0), (0.5, 0.0, 1.0)) is None  # away from the plane
    assert gs.plane_point((1.0, -2.0, 4.0), (1.0, 0.0, 0.0)) is None  # along it
    assert gs.plane_point((0.0, 0.0, 0.0), (0.0, 1.0, -1.0)) == (0.0, 0.0)  # on it already
