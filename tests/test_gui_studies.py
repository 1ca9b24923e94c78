"""Pure logic of the GUI's design studies (ftws.gui_studies), without viser."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from ftws import compute
from ftws import gui_state as gs
from ftws import gui_studies as st

FIG1 = gs.PRESETS["Fig. 1"]


@pytest.mark.parametrize("vary", st.PARAMETERS)
def test_with_parameter_round_trips(vary: str) -> None:
    lo, hi = st.parameter_range(FIG1, vary)
    value = lo + 0.3 * (hi - lo)
    d = st.with_parameter(FIG1, vary, value)
    assert st.parameter_value(d, vary) == pytest.approx(value)
    # Only that parameter moved, so a drag to it is reported as that parameter
    # (a half-width drag of a symmetric range included).
    assert st.changed_parameter(FIG1, d) == vary
    assert st.changed_parameter(FIG1, FIG1) is None


def test_changed_parameter_none_for_several_or_other_changes() -> None:
    two = st.with_parameter(st.with_parameter(FIG1, "A3", 100), "L1", 1.5)
    assert st.changed_parameter(FIG1, two) is None
    both_ends = gs.with_artificial(FIG1, 3, (-140.0, 120.0))
    assert st.changed_parameter(FIG1, both_ends) is None
    assert st.changed_parameter(FIG1, gs.with_physical(FIG1, 2, (-170, 170))) is None


def test_parameter_range_respects_physical_limits() -> None:
    d = gs.with_physical(FIG1, 2, (-120.0, 150.0))
    assert st.parameter_range(d, "A2") == (0.0, 120.0)
    assert st.parameter_range(d, "A2.lo") == (-120.0, 100.0)
    assert st.parameter_range(d, "A2.hi") == (-100.0, 150.0)
    assert st.parameter_range(d, "L3") == gs.LINK_RANGE
    grid = st.sweep_grid(d, "A2", 13)
    assert grid[0] == 0.0 and grid[-1] == 120.0 and len(grid) == 13


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: st.parameter_value(FIG1, "A4"), "parameter must be one of"),
        (lambda: st.with_parameter(FIG1, "L1", float("nan")), "value of L1 must be finite"),
        (lambda: st.sweep_grid(FIG1, "A3", 1), "count must be an integer >= 2"),
        (lambda: st.AreaCurve(follow="B1"), "parameter must be one of"),
        (
            lambda: st.optimise_kwargs(FIG1, st.OptimiseOptions(fixed=(0,))),
            "fixed: unknown joint 0",
        ),
    ],
)
def test_bad_input_names_the_field(call, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        call()


def test_curve_follows_the_dragged_slider_and_restarts_for_other_changes() -> None:
    curve = st.AreaCurve()
    assert curve.observe(FIG1, 1.0, 1)
    d = st.with_parameter(FIG1, "A3", 120)
    assert not curve.observe(d, 2.0, 1, dragged="A3")
    assert len(curve) == 2 and curve.vary == "A3"
    # The same value again replaces the point instead of adding one.
    assert not curve.observe(d, 2.5, 1, dragged="A3")
    assert curve.arrays()[1].tolist() == [2.5, 1.0]
    # A link drag moves the curve to that link.
    e = st.with_parameter(d, "L1", 1.2)
    assert curve.observe(e, 3.0, 1, dragged="L1")
    assert curve.vary == "L1" and len(curve) == 1
    # A preset (no single parameter) on another family restarts the curve.
    assert curve.observe(gs.PRESETS["Equal links"], 4.0, 1, dragged=None)
    assert len(curve) == 1


def test_curve_pinned_to_a_parameter_ignores_other_drags() -> None:
    curve = st.AreaCurve(follow="A2")
    curve.observe(FIG1, 1.0, 1)
    curve.observe(st.with_parameter(FIG1, "A2", 90), 2.0, 1, dragged="A2")
    assert len(curve) == 2
    # Dragging A3 keeps the plot on A2 but starts a new A2 curve (another family).
    curve.observe(st.with_parameter(FIG1, "A3", 90), 3.0, 2, dragged="A3")
    assert curve.vary == "A2" and len(curve) == 1
    assert curve.accepts(st.with_parameter(FIG1, "A3", 90))
    assert not curve.accepts(FIG1)


def test_curve_of_an_asymmetric_range_keeps_its_centre() -> None:
    d = gs.with_artificial(FIG1, 3, (-100.0, 140.0))  # centre 20
    curve = st.AreaCurve(follow="A3")
    curve.observe(d, 1.0, 1)
    assert not curve.accepts(FIG1)  # centre 0: another family


def test_curve_summary_reports_peak_and_split() -> None:
    curve = st.AreaCurve()
    rows = [(150, 1.8, 1), (110, 5.0, 1), (100, 5.3, 1), (95, 5.0, 2), (80, 4.0, 2)]
    for a, area, n in rows:
        curve.observe(st.with_parameter(FIG1, "A3", a), area, n)
    text = st.curve_summary(curve, st.with_parameter(FIG1, "A3", 80), 4.0, 2)
    assert "Peak so far 5.3000 at 100.0°" in text
    assert "2 → 1 pieces between 95.0° and 100.0°" in text
    assert "Press Sweep" not in text


def test_uplot_layout_matches_the_data() -> None:
    curve = st.AreaCurve()
    curve.observe(FIG1, 1.0, 1)
    layout = st.uplot_layout(curve.vary, 4)
    assert len(layout["series"]) == len(curve.arrays())
    assert layout["scales"]["pieces"]["range"] == (0.0, 5.0)


def test_sweep_job_computes_every_value_and_reports_progress() -> None:
    values = [150.0, 100.0, 90.0]
    points: list[tuple[float, float, int, float]] = []
    done: list[bool] = []
    job = st.SweepJob(
        FIG1,
        "A3",
        values,
        on_point=lambda d, a, n, f: points.append((st.parameter_value(d, "A3"), a, n, f)),
        on_done=done.append,
        on_error=pytest.fail,
    ).start()
    assert job.join(60.0) and done == [False]
    assert [p[0] for p in points] == values
    assert [p[3] for p in points] == pytest.approx([1 / 3, 2 / 3, 1.0])
    for value, area, pieces, _ in points:
        ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-value, value)])
        assert area == ws.area("WF") and pieces == ws.components("WF")
    assert [p[2] for p in points] == [1, 1, 2]


def test_sweep_job_cancel_and_error() -> None:
    gate = threading.Event()
    done: list[bool] = []

    def slow(*args: object) -> None:
        gate.wait(10.0)

    job = st.SweepJob(
        FIG1, "A3", [150.0, 140.0, 130.0], on_point=slow, on_done=done.append, on_error=pytest.fail
    ).start()
    job.cancel()
    gate.set()
    assert job.join(60.0) and done == [True]
    errors: list[str] = []
    bad = st.SweepJob(  # A3.lo above A3.hi = 150
        FIG1, "A3.lo", [160.0], on_point=slow, on_done=done.append, on_error=errors.append
    ).start()
    assert bad.join(60.0)
    assert len(errors) == 1 and errors[0].startswith("sweep A3.lo = 160:")
    with pytest.raises(ValueError, match="values must not be empty"):
        st.SweepJob(FIG1, "A3", [], on_point=slow, on_done=done.append, on_error=errors.append)


def test_optimise_kwargs_and_result_round_trip() -> None:
    options = st.OptimiseOptions(symmetric=False, optimize_links=True, fixed=(2,), maxiter=3)
    kw = st.optimise_kwargs(FIG1, options)
    assert kw["total_length"] == 4.0 and kw["fixed"] == {2: (-100.0, 100.0)}
    assert kw["bounds"] == {f"L{k}": (gs.LINK_RANGE[0], 4.0) for k in (1, 2, 3)}
    assert kw["physical"] is None and kw["failures"] == (1, 2, 3) and not kw["symmetric"]


def test_optimise_job_runs_in_a_process_and_returns_the_optimum() -> None:
    kw = st.optimise_kwargs(FIG1, st.OptimiseOptions(fixed=(1, 2), maxiter=1))
    progress: list[float] = []
    results: list[object] = []
    job = st.OptimiseJob(
        kw,
        on_progress=lambda f, b: progress.append(f),
        on_done=results.append,
        on_error=pytest.fail,
    ).start()
    assert job.join(180.0)
    (result,) = results
    assert progress and progress[-1] == 1.0 and np.all(np.diff(progress) >= 0)
    design = st.design_from_result(FIG1, result)  # type: ignore[arg-type]
    assert design.artificial[:2] == FIG1.artificial[:2]
    ws = compute(**design.compute_kwargs())  # type: ignore[arg-type]
    assert ws.area("WF") == result.area and ws.components("WF") == 1  # type: ignore[attr-defined]


def test_optimise_job_reports_invalid_options_from_the_process() -> None:
    kw = st.optimise_kwargs(FIG1, st.OptimiseOptions())
    kw["maxiter"] = -1
    errors: list[str] = []
    job = st.OptimiseJob(
        kw, on_progress=lambda f, b: None, on_done=pytest.fail, on_error=errors.append
    ).start()
    assert job.join(120.0)
    assert errors == ["maxiter must be an integer >= 0, got -1"]
    with pytest.raises(ValueError, match="must not hold 'progress'"):
        st.OptimiseJob({"progress": None}, on_progress=print, on_done=print, on_error=print)
