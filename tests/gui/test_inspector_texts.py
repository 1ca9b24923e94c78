"""ftws.gui.inspector_texts: the inspector's verdict lines and projection bars (radians in)."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import ftws
from ftws import gui as gs

from .._helpers import PAPER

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
