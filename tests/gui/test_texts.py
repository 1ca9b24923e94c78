"""ftws.gui.texts (and the colours of ftws.gui.style): what the GUI writes."""

from __future__ import annotations

import pytest
import shapely

import ftws
from ftws import gui as gs
from ftws.names import JOINTS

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


def test_joint_labels_round_trip() -> None:
    for joint in JOINTS:
        assert gs.joint_from_label(gs.joint_label(joint)) == joint
    assert gs.joint_from_label(gs.NO_JOINT) is None
    assert gs.joint_options(()) == (gs.NO_JOINT,)
    with pytest.raises(ValueError, match="joint label must be one of Joint 1, Joint 2"):
        gs.joint_from_label("Joint 4")


def test_status_lines() -> None:
    ready = gs.ready_status("", 0.0123, (0.0, 0.0, 0))
    assert ready.startswith("✓ Ready.") and "computed in 12 ms" in ready
    assert "latency" not in ready  # no timings yet
    noted = gs.ready_status("Preset Fig. 1 loaded.", 0.01, (0.02, 0.04, 7))
    assert noted.startswith("ℹ Preset Fig. 1 loaded.") and "p95 40 ms over 7" in noted
    assert gs.status_markdown(gs.invalid_design("x")) == "**Status:** ⚠ **Invalid design:** x"
    assert gs.loaded_note("a.json", "Joint 3: clamped.") == "Loaded a.json. Joint 3: clamped."


def test_optimiser_texts() -> None:
    from types import SimpleNamespace

    result = SimpleNamespace(
        area=5.29,
        components=1,
        artificial=((-11.0, 11.0), (-100.0, 100.0), (-99.5, 99.5)),
        links=(1.0, 2.0, 1.0),
        evaluations=40,
        seconds=2.5,
        stopped=False,
        success=True,
        objective="WF",
        score=5.29,
    )
    summary = gs.optimum_summary(result, (1.0, 2.0, 1.0))  # type: ignore[arg-type]
    assert summary == (
        "WF 5.2900 in 1 piece with A1 = [-11.00, 11.00]°, A2 = [-100.00, 100.00]°, "
        "A3 = [-99.50, 99.50]°"
    )
    moved = gs.optimum_summary(result, (1.0, 1.0, 1.0))  # type: ignore[arg-type]
    assert moved.endswith(", L = 1.000, 2.000, 1.000")
    done = gs.optimise_ended(result, summary)  # type: ignore[arg-type]
    assert done == f"Optimum (40 designs in 2.5 s): {summary}."
    result.stopped = True
    assert gs.optimise_ended(result, summary).endswith("Sliders unchanged.")  # type: ignore[arg-type]
    result.stopped, result.success = False, False
    assert gs.optimise_ended(result, summary).startswith("No design with WF in one piece")  # type: ignore[arg-type]
    result.objective, result.score = "expected", 7.5
    assert gs.optimum_summary(result, (1.0, 2.0, 1.0)).startswith(  # type: ignore[arg-type]
        "expected area 7.5000, WF 5.2900 in 1 piece with A1 = [-11.00, 11.00]°"
    )


def test_colours_come_from_the_palette() -> None:
    styles = gs.layer_styles()
    for name in ftws.REGION_NAMES:
        assert styles[name].color == ftws.palette.REGION_COLORS[name]
    assert styles[gs.CANDIDATES_LAYER].color == ftws.palette.CANDIDATE_COLOR
    assert gs.WF_COLOR == ftws.palette.WF_COLOR
    assert gs.CUBE_CA_RGB == gs.hex_to_rgb(ftws.palette.REGION_COLORS["W0"])
