"""ftws.gui.texts (and the colours of ftws.gui.style): what the GUI writes."""

from __future__ import annotations

import pytest
import shapely

import ftws
from ftws import gui as gs

from ._helpers import FIG1
from ._helpers import design as _design


def test_readout_lists_every_region_and_wf_share() -> None:
    ws = ftws.compute(**FIG1.compute_kwargs())
    text = gs.readout_markdown(ws)
    for name in ftws.REGION_NAMES:
        assert f"| {name} | {ws.area(name):.3f} | {ws.components(name)} |" in text
    share = 100 * ws.area("WF") / ws.area("W0")
    assert f"WF = {share:.1f} % of W0" in text
    assert "⚠" not in text and "one connected piece" in text


def test_readout_warns_when_wf_is_split() -> None:
    text = gs.readout_markdown(ftws.compute(**gs.PRESETS["Fig. 2(b)"].compute_kwargs()))
    assert "⚠ **WF is split into 2 pieces**" in text
    assert "cannot be planned a priori" in text


def test_readout_warns_when_wf_is_empty() -> None:
    full = _design(artificial=[(-180, 180)] * 3)
    ws = ftws.compute(**full.compute_kwargs())
    assert ws.components("WF") == 0
    text = gs.readout_markdown(ws)
    assert "⚠ **WF is empty**" in text and "WF = 0.0 % of W0" in text


def test_membership_text_matches_contains() -> None:
    ws = ftws.compute(**FIG1.compute_kwargs())
    inside_wf = shapely.get_coordinates(ws.geometry("WF").representative_point())[0]
    text = gs.membership_markdown(ws, inside_wf)
    assert "WF: ✓ in" in text and "W0: ✓ in" in text
    outside = gs.membership_markdown(ws, (10.0, 10.0))
    assert "✓" not in outside and outside.count("✗ out") == 5


def test_legend_has_a_swatch_of_each_layer_colour() -> None:
    styles = gs.layer_styles()
    text = gs.legend_markdown()
    for name in gs.LAYER_NAMES:
        assert f"color:{styles[name].color}" in text
    assert gs.hex_to_rgb(styles["WF"].color) == gs.hex_to_rgb(
        ftws.export.REGION_STYLE["WF"]["color"]  # type: ignore[arg-type]
    )


def test_hex_to_rgb_rejects_bad_colours() -> None:
    with pytest.raises(ValueError, match="color must be '#RRGGBB'"):
        gs.hex_to_rgb("#fff")
