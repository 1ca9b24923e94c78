"""The GUI's design-studies wiring, on a real viser server without a browser.

The pure logic (curves, parameters, the jobs) is tested in tests/gui/ (test_studies,
test_jobs, test_parameters); here a :class:`ftws.app.Session` is built on a server,
as the benchmark does, and driven through the same methods its buttons and sliders call.
"""

from __future__ import annotations

import numpy as np
import pytest

from ftws import compute
from ftws import gui as gs
from ftws.app import Session

from ._helpers import wait_for_progress, wait_until


def test_curve_fills_as_a3_is_dragged(session: Session) -> None:
    panel = session.studies
    assert len(panel.curve) == 1
    for a in (140, 130, 120):
        session.set_artificial(3, (-a, a))
        assert session.worker.wait_idle(30.0)
    x, area, pieces = (np.asarray(v) for v in panel.gui_plot.data)
    assert panel.curve.vary == "A3"
    assert set(x.tolist()) >= {120.0, 150.0}
    expect = compute((1, 2, 1), [(-11, 11), (-100, 100), (-120, 120)]).area("WF")
    assert area[x.tolist().index(120.0)] == pytest.approx(expect, rel=1e-12)
    assert "A3 = 120.0°" in panel.gui_story.content
    # Dragging a link switches the curve to that link, starting afresh.
    session.set_link(2, 1.9)
    assert session.worker.wait_idle(30.0)
    assert panel.curve.vary == "L2" and len(panel.curve) == 1
    assert panel.gui_plot.series[0]["label"] == "link length l2"


def test_sweep_tells_the_story_of_fig2(session: Session) -> None:
    panel = session.studies
    job = panel.start_sweep()
    assert job is not None and panel.start_sweep() is None  # one job at a time
    assert job.join(120.0)
    x, area, pieces = (np.asarray(v) for v in panel.gui_plot.data)
    assert len(x) >= 73 and np.all(np.diff(x) > 0)
    # Narrow at +-150, larger near +-100, two pieces below about +-98.
    at = {round(float(v), 1): (a, n) for v, a, n in zip(x, area, pieces)}
    assert at[150.0][0] < at[100.0][0]
    assert at[100.0][1] == 1 and at[90.0][1] == 2
    assert "2 → 1 pieces between" in panel.gui_story.content
    assert "Sweep done" in panel.gui_job.content and not panel.gui_cancel.visible


def test_optimise_moves_only_free_sliders(session: Session) -> None:
    panel = session.studies
    panel.gui_fixed[0].value = True
    panel.gui_fixed[1].value = True
    panel.gui_maxiter.value = 1
    before = session.design
    job = panel.start_optimise()
    assert job is not None and panel.gui_cancel.visible
    assert job.join(180.0)
    result = panel.last_result
    assert result is not None and not result.stopped and result.success
    wait_until(lambda: session.design.artificial[2] == result.artificial[2])
    assert session.design.artificial[:2] == before.artificial[:2]
    assert session.worker.wait_idle(30.0)
    assert session.frame.workspace.area("WF") == pytest.approx(result.area, rel=1e-12)
    assert "Optimum" in panel.gui_job.content
    assert session.gui_artificial[2].value == pytest.approx(result.artificial[2])


def test_optimise_cancel_keeps_the_design(session: Session) -> None:
    panel = session.studies
    before = session.design
    job = panel.start_optimise()
    assert job is not None
    wait_for_progress(job)
    panel.cancel()
    assert job.join(60.0)
    assert panel.last_result is not None and panel.last_result.stopped
    assert session.design == before
    assert "Cancelled" in panel.gui_job.content and "Sliders unchanged" in panel.gui_job.content


def test_optimise_reports_bad_options(session: Session) -> None:
    panel = session.studies
    design, _ = gs.clamp_design(gs.with_physical(session.design, 3, (10.0, 170.0)))
    session.submit(design)
    # Symmetric limits +-a need 0 inside B3; optimize says so from its process.
    job = panel.start_optimise()
    assert job is not None and job.join(120.0)
    assert panel.gui_job.content.startswith("⚠") and "symmetric" in panel.gui_job.content
    assert panel.last_result is None and not panel.gui_cancel.visible
    assert session.design == design


def test_optimise_the_expected_area_with_the_maps_probabilities(session: Session) -> None:
    panel = session.studies
    p = (0.5, 0.25, 0.25)
    session.set_failure_probability(p)
    for k in (0, 1):
        panel.gui_fixed[k].value = True
    panel.gui_maxiter.value = 1
    label = next(k for k, v in gs.OPTIMISE_OBJECTIVES.items() if v == "expected")
    panel.gui_objective.value = label
    assert panel.options().objective == "expected" and panel.options().failure_probability == p
    job = panel.start_optimise()
    assert job is not None and job.kwargs["objective"] == "expected"
    assert job.join(180.0)
    result = panel.last_result
    assert result is not None and result.objective == "expected" and result.success
    wait_until(lambda: session.design.artificial[2] == result.artificial[2])
    assert session.worker.wait_idle(30.0)
    ws = session.frame.workspace
    assert result.score == pytest.approx(ws.expected_area(p), rel=1e-12)
    assert f"expected area {result.score:.4f}, WF {result.area:.4f}" in panel.gui_job.content


def test_optimise_the_expected_area_refuses_bad_probabilities(session: Session) -> None:
    panel = session.studies
    session.set_failure_probability((0.0, 0.0, 0.0))
    panel.gui_objective.value = next(
        k for k, v in gs.OPTIMISE_OBJECTIVES.items() if v == "expected"
    )
    assert panel.start_optimise() is None
    assert panel.gui_job.content.startswith("⚠ **Optimise:** failure_probability must be positive")
