"""ftws.gui.texts (and the colours of ftws.gui.style): what the GUI writes."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import shapely

import ftws
from ftws import gui as gs
from ftws.names import JOINTS

from .._helpers import PAPER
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


def test_colours_come_from_the_palette() -> None:
    styles = gs.layer_styles()
    for name in ftws.REGION_NAMES:
        assert styles[name].color == ftws.palette.REGION_COLORS[name]
    assert styles[gs.CANDIDATES_LAYER].color == ftws.palette.CANDIDATE_COLOR
    assert gs.WF_COLOR == ftws.palette.WF_COLOR
    assert gs.CUBE_CA_RGB == gs.hex_to_rgb(ftws.palette.REGION_COLORS["W0"])


# -- projection_bars_html and verdict_markdown --------------------------------------


def test_projection_bars_html_draws_what_it_is_given():
    ws = ftws.compute(**PAPER)
    point = (3.0, 0.0)
    why = ws.explain(point)
    manifolds = ftws.preimage(ws.robot.links, point)
    covered = [gs.covered_intervals(manifolds, j) for j in (1, 2, 3)]
    uncovered = [list(why[f"W{j}"].uncovered_locks) for j in (1, 2, 3)]
    html = gs.projection_bars_html(ws.robot.artificial, covered, uncovered, (1, 3))
    for bad in ("<script", "src=", "href", "url(", "<link", "@import"):
        assert bad not in html
    root = ET.fromstring(html)  # well-formed markup
    bars = root.findall(".//*[@data-joint]")
    assert [b.get("data-joint") for b in bars] == ["1", "2", "3"]
    assert [b.get("data-uncovered") for b in bars] == ["0", "0", str(len(uncovered[2]))]
    assert len(uncovered[2]) == 2
    ns = "{http://www.w3.org/2000/svg}"
    red = [r for r in bars[2].iter(f"{ns}rect") if r.get("fill") == "#d62728"]
    assert len(red) == 2
    for rect, (lo, hi) in zip(red, uncovered[2]):
        # x is in degrees + 180 on a 360-wide view box, written to 3 decimals.
        lo, hi = math.degrees(lo), math.degrees(hi)
        assert math.isclose(float(rect.get("x")), lo + 180.0, abs_tol=1e-3)
        assert math.isclose(float(rect.get("width")), hi - lo, abs_tol=1e-3)
    assert not [r for r in bars[0].iter(f"{ns}rect") if r.get("fill") == "#d62728"]
    texts = ["".join(b.itertext()) for b in bars]
    assert texts[0] == "q1: projection covers A1 = [-11.0, 11.0]°"
    assert texts[1] == "q2: not failure-prone"
    lo, hi = (math.degrees(v) for v in uncovered[2][1])
    assert texts[2].startswith("q3: A3 uncovered in [-150.0, ")
    assert texts[2].endswith(f"[{lo:.1f}, {hi:.1f}]°")


def test_projection_bars_html_splits_ranges_across_180():
    def rad(*pairs):
        return [(math.radians(lo), math.radians(hi)) for lo, hi in pairs]

    html = gs.projection_bars_html(
        rad((170, 190), (-180, 180), (0, 10)),
        [rad((-180, -175), (160, 180)), [], []],
        [rad((175, 190)), [], []],
        (1,),
    )
    root = ET.fromstring(html)
    ns = "{http://www.w3.org/2000/svg}"
    bar = root.findall(".//*[@data-joint]")[0]
    red = [(float(r.get("x")), float(r.get("width"))) for r in bar.iter(f"{ns}rect")]
    red = [r for r, e in zip(red, bar.iter(f"{ns}rect")) if e.get("fill") == "#d62728"]
    # Written to 3 decimals after the round trip through radians.
    assert np.allclose(red, [(355.0, 5.0), (0.0, 10.0)], atol=1e-3)
    assert bar.get("data-uncovered") == "1"


def test_projection_bars_html_errors():
    art = [(-0.2, 0.2), (-1.7, 1.7), (-2.6, 2.6)]
    with pytest.raises(ValueError, match="failures: unknown joint 4"):
        gs.projection_bars_html(art, [[], [], []], [[], [], []], (4,))
    with pytest.raises(ValueError, match="covered must have 3 entries"):
        gs.projection_bars_html(art, [[], []], [[], [], []], (1,))
    with pytest.raises(ValueError, match=r"uncovered\[0\] lo must be a finite number"):
        gs.projection_bars_html(art, [[], [], []], [[(math.nan, 1.0)], [], []], (1,))
    with pytest.raises(ValueError, match=r"artificial\[1\] \(joint 2\): lower must be <= upper"):
        gs.projection_bars_html([(0, 1), (1, 0), (0, 1)], [[], [], []], [[], [], []], (1,))


def test_verdict_markdown_lines():
    ws = ftws.compute(**PAPER)
    why = ws.explain((3.0, 0.0))
    lines = gs.verdict_markdown(why, (1, 2)).split("  \n")
    assert [line.split()[1] for line in lines] == ["W0", "W1", "W2", "W3", "WF"]
    for line, name in zip(lines, ["W0", "W1", "W2", "W3", "WF"]):
        member = why[name].member
        assert line.startswith(f"{'✓' if member else '✗'} {name} {'in' if member else 'out'} — ")
        assert why[name].reason in line
    q_deg = ", ".join(f"{math.degrees(v):.1f}" for v in why["W0"].configuration)
    assert f"q = ({q_deg})°" in lines[0]
    assert lines[3].startswith("✗ W3 out") and lines[3].endswith(" (joint 3 not in F)")
    assert not lines[1].endswith("not in F)")
    with pytest.raises(ValueError, match="failures: unknown joint 0"):
        gs.verdict_markdown(why, (0,))
