"""ftws.gui.studies: the WF-area curve and its plot (bad study input included)."""

from __future__ import annotations

import pytest

from ftws import gui as gs

from ._helpers import FIG1


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: gs.parameter_value(FIG1, "A4"), "parameter must be one of"),
        (lambda: gs.with_parameter(FIG1, "L1", float("nan")), "value of L1 must be a finite"),
        (lambda: gs.sweep_grid(FIG1, "A3", 1), "count must be an integer >= 2"),
        (lambda: gs.AreaCurve(follow="B1"), "parameter must be one of"),
        (
            lambda: gs.optimise_kwargs(FIG1, gs.OptimiseOptions(fixed=(0,))),
            "fixed: unknown joint 0",
        ),
    ],
)
def test_bad_input_names_the_field(call, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        call()


def test_curve_follows_the_dragged_slider_and_restarts_for_other_changes() -> None:
    curve = gs.AreaCurve()
    assert curve.observe(FIG1, 1.0, 1)
    d = gs.with_parameter(FIG1, "A3", 120)
    assert not curve.observe(d, 2.0, 1, dragged="A3")
    assert len(curve) == 2 and curve.vary == "A3"
    # The same value again replaces the point instead of adding one.
    assert not curve.observe(d, 2.5, 1, dragged="A3")
    assert curve.arrays()[1].tolist() == [2.5, 1.0]
    # A link drag moves the curve to that link.
    e = gs.with_parameter(d, "L1", 1.2)
    assert curve.observe(e, 3.0, 1, dragged="L1")
    assert curve.vary == "L1" and len(curve) == 1
    # A preset (no single parameter) on another family restarts the curve.
    assert curve.observe(gs.PRESETS["Equal links"], 4.0, 1, dragged=None)
    assert len(curve) == 1


def test_curve_pinned_to_a_parameter_ignores_other_drags() -> None:
    curve = gs.AreaCurve(follow="A2")
    curve.observe(FIG1, 1.0, 1)
    curve.observe(gs.with_parameter(FIG1, "A2", 90), 2.0, 1, dragged="A2")
    assert len(curve) == 2
    # Dragging A3 keeps the plot on A2 but starts a new A2 curve (another family).
    curve.observe(gs.with_parameter(FIG1, "A3", 90), 3.0, 2, dragged="A3")
    assert curve.vary == "A2" and len(curve) == 1
    assert curve.accepts(gs.with_parameter(FIG1, "A3", 90))
    assert not curve.accepts(FIG1)


def test_curve_of_an_asymmetric_range_keeps_its_centre() -> None:
    d = gs.with_artificial(FIG1, 3, (-100.0, 140.0))  # centre 20
    curve = gs.AreaCurve(follow="A3")
    curve.observe(d, 1.0, 1)
    assert not curve.accepts(FIG1)  # centre 0: another family


def test_curve_summary_reports_peak_and_split() -> None:
    curve = gs.AreaCurve()
    rows = [(150, 1.8, 1), (110, 5.0, 1), (100, 5.3, 1), (95, 5.0, 2), (80, 4.0, 2)]
    for a, area, n in rows:
        curve.observe(gs.with_parameter(FIG1, "A3", a), area, n)
    text = gs.curve_summary(curve, gs.with_parameter(FIG1, "A3", 80), 4.0, 2)
    assert "Peak so far 5.3000 at 100.0°" in text
    assert "2 → 1 pieces between 95.0° and 100.0°" in text
    assert "Press Sweep" not in text


def test_uplot_layout_matches_the_data() -> None:
    curve = gs.AreaCurve()
    curve.observe(FIG1, 1.0, 1)
    layout = gs.uplot_layout(curve.vary, 4)
    assert len(layout["series"]) == len(curve.arrays())
    assert layout["scales"]["pieces"]["range"] == (0.0, 5.0)
