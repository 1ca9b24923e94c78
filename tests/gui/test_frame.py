"""ftws.gui.frame (one redraw) and the layers' heights and styles."""

from __future__ import annotations

import numpy as np

import ftws
from ftws import gui as gs

from ._helpers import design as _design


def test_frame_has_every_layer_and_the_arm_at_mid_limits() -> None:
    design = _design(artificial=[(0, 20), (-100, 100), (-150, 150)])
    frame = gs.build_frame(gs.UpdateRequest(design, "note"))
    assert set(frame.layers) == set(ftws.REGION_NAMES)
    for name, layer in frame.layers.items():
        n_segments = sum(len(p) - 1 for p in frame.workspace.boundary_polylines(name))
        assert layer.segments.shape == (n_segments, 2, 3)
    q = np.deg2rad([10.0, 0.0, 0.0])
    expected = ftws.joint_positions(design.links, q)
    # float64 kinematics on both sides; 1e-12 is rounding only.
    np.testing.assert_allclose(frame.arm[:, :2], expected, atol=1e-12)
    assert frame.readout == gs.readout_markdown(frame.workspace)
    assert frame.request.note == "note" and frame.compute_s > 0


def test_wf_is_drawn_above_the_other_regions() -> None:
    heights = {n: gs.layer_height(n, 4.0) for n in ftws.REGION_NAMES}
    assert heights["WF"] == max(heights.values())
    styles = gs.layer_styles()
    others = [styles[n] for n in ("W0", "W1", "W2", "W3")]
    assert styles["WF"].fill_opacity > max(s.fill_opacity for s in others)
    assert styles["WF"].line_px > max(s.line_px for s in others)
