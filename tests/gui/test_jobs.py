"""ftws.gui.jobs: Sweep on a thread and Optimise in a process."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from ftws import compute
from ftws import gui as gs

from ._helpers import FIG1


def test_sweep_job_computes_every_value_and_reports_progress() -> None:
    values = [150.0, 100.0, 90.0]
    points: list[tuple[float, float, int, float]] = []
    done: list[bool] = []
    job = gs.SweepJob(
        FIG1,
        "A3",
        values,
        on_point=lambda d, a, n, f: points.append((gs.parameter_value(d, "A3"), a, n, f)),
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

    job = gs.SweepJob(
        FIG1, "A3", [150.0, 140.0, 130.0], on_point=slow, on_done=done.append, on_error=pytest.fail
    ).start()
    job.cancel()
    gate.set()
    assert job.join(60.0) and done == [True]
    errors: list[str] = []
    bad = gs.SweepJob(  # A3.lo above A3.hi = 150
        FIG1, "A3.lo", [160.0], on_point=slow, on_done=done.append, on_error=errors.append
    ).start()
    assert bad.join(60.0)
    assert len(errors) == 1 and errors[0].startswith("sweep A3.lo = 160:")
    with pytest.raises(ValueError, match="values must not be empty"):
        gs.SweepJob(FIG1, "A3", [], on_point=slow, on_done=done.append, on_error=errors.append)


def test_optimise_kwargs_and_result_round_trip() -> None:
    options = gs.OptimiseOptions(symmetric=False, optimize_links=True, fixed=(2,), maxiter=3)
    kw = gs.optimise_kwargs(FIG1, options)
    assert kw["total_length"] == 4.0 and kw["fixed"] == {2: (-100.0, 100.0)}
    assert kw["bounds"] == {f"L{k}": (gs.LINK_RANGE[0], 4.0) for k in (1, 2, 3)}
    assert kw["physical"] is None and kw["failures"] == (1, 2, 3) and not kw["symmetric"]


def test_optimise_job_runs_in_a_process_and_returns_the_optimum() -> None:
    kw = gs.optimise_kwargs(FIG1, gs.OptimiseOptions(fixed=(1, 2), maxiter=1))
    progress: list[float] = []
    results: list[object] = []
    job = gs.OptimiseJob(
        kw,
        on_progress=lambda f, b: progress.append(f),
        on_done=results.append,
        on_error=pytest.fail,
    ).start()
    assert job.join(180.0)
    (result,) = results
    assert progress and progress[-1] == 1.0 and np.all(np.diff(progress) >= 0)
    design = gs.design_from_result(FIG1, result)  # type: ignore[arg-type]
    assert design.artificial[:2] == FIG1.artificial[:2]
    ws = compute(**design.compute_kwargs())  # type: ignore[arg-type]
    assert ws.area("WF") == result.area and ws.components("WF") == 1  # type: ignore[attr-defined]


def test_optimise_job_reports_invalid_options_from_the_process() -> None:
    kw = gs.optimise_kwargs(FIG1, gs.OptimiseOptions())
    kw["maxiter"] = -1
    errors: list[str] = []
    job = gs.OptimiseJob(
        kw, on_progress=lambda f, b: None, on_done=pytest.fail, on_error=errors.append
    ).start()
    assert job.join(120.0)
    assert errors == ["maxiter must be an integer >= 0, got -1"]
    with pytest.raises(ValueError, match="must not hold 'progress'"):
        gs.OptimiseJob({"progress": None}, on_progress=print, on_done=print, on_error=print)


def test_optimise_kwargs_for_the_expected_area() -> None:
    options = gs.OptimiseOptions(objective="expected", failure_probability=(0.2, 0.1, 0.0))
    kwargs = gs.optimise_kwargs(FIG1, options)
    assert kwargs["objective"] == "expected"
    assert kwargs["failure_probability"] == (0.2, 0.1, 0.0)
    assert "objective" not in gs.optimise_kwargs(FIG1, gs.OptimiseOptions())  # WF, as before
    with pytest.raises(ValueError, match=r"failure_probability\[0\] \(joint 1\) must be <= 1"):
        gs.optimise_kwargs(
            FIG1, gs.OptimiseOptions(objective="expected", failure_probability=(2.0, 0.1, 0.1))
        )
    with pytest.raises(ValueError, match="give exactly one of failure_probability"):
        gs.optimise_kwargs(FIG1, gs.OptimiseOptions(objective="expected"))
    with pytest.raises(ValueError, match="objective must be one of WF, expected, got 'margin'"):
        gs.optimise_kwargs(FIG1, gs.OptimiseOptions(objective="margin"))
    assert set(gs.OPTIMISE_OBJECTIVES.values()) == {"WF", "expected"}
