"""Tests of ftws.objectives and optimize(objective=...): WF's area, the expected surviving area."""

from __future__ import annotations

import math

import numpy as np
import pytest

import ftws
from ftws.objectives import Evaluation, ExpectedArea, Objective, WFArea, make_objective

EQUAL = (1.0, 1.0, 1.0)
PAPER_LINKS = (1.0, 2.0, 1.0)
PAPER = [(-11.0, 11.0), (-100.0, 100.0), (-150.0, 150.0)]
# Cheap search settings: these tests are about the objective, not the optimum.
QUICK = dict(maxiter=2, popsize=3, polish_evals=10)
P = (0.5, 0.3, 0.2)


def test_wf_objective_scores_the_area_and_pieces() -> None:
    ws = ftws.compute(PAPER_LINKS, [(-11, 11), (-100, 100), (-40, 40)])  # WF in two pieces
    assert ws.components("WF") == 2
    split = WFArea().evaluate(ws)
    assert (split.score, split.acceptable, split.merit) == (ws.area("WF"), False, 0.0)
    assert split.fallback == (ws.area("WF"),)
    anyway = WFArea(connected=False).evaluate(ws)
    assert anyway.acceptable and anyway.merit == ws.area("WF")
    assert isinstance(WFArea(), Objective) and isinstance(ExpectedArea(P), Objective)


def test_expected_objective_is_the_tolerance_modules_expected_area() -> None:
    ws = ftws.compute(PAPER_LINKS, PAPER)
    weights = ftws.failure_weights(ws.robot.failures, P)
    e = ExpectedArea(weights).evaluate(ws)
    # Same sum of the same exact intersection areas, in the same order: equal floats.
    assert e.score == ws.expected_area(P)
    assert e.record["WF"] == ws.area("WF") and e.acceptable


def test_optimize_expected_reports_the_expected_area_of_its_design() -> None:
    r = ftws.optimize(
        PAPER_LINKS, fixed={1: (-11, 11)}, objective="expected", failure_probability=P, **QUICK
    )
    assert r.objective == "expected" and r.success
    ws = r.workspace()
    # The score is exactly what the tolerance module gives for the reported design,
    # and area / components still describe WF, as for objective="WF".
    assert r.score == ws.expected_area(P) == r.record["expected"]
    assert (r.area, r.components) == (ws.area("WF"), ws.components("WF"))
    assert r.history[-1] == r.score
    assert all(b >= a for a, b in zip(r.history, r.history[1:]))
    data = r.to_dict()
    assert data["objective"] == "expected" and data["score"] == r.score


def test_wf_objective_reports_its_area_as_score() -> None:
    r = ftws.optimize(
        PAPER_LINKS, fixed={1: (-11, 11), 2: (-100, 100)}, maxiter=1, popsize=3, polish_evals=5
    )
    assert r.objective == "WF" and r.score == r.area


def test_expected_optimum_beats_the_wf_optimum_on_its_own_objective() -> None:
    """Warm-started from the WF optimum, the expected-area search can only gain."""
    fixed = {1: (-11.0, 11.0)}
    wf = ftws.optimize(PAPER_LINKS, fixed=fixed, **QUICK)
    p = (0.05, 0.03, 0.02)  # the base joint fails most often
    start = ftws.compute(PAPER_LINKS, wf.artificial).expected_area(p)
    r = ftws.optimize(
        PAPER_LINKS,
        fixed=fixed,
        objective="expected",
        failure_probability=p,
        initial=[wf.artificial],
        **QUICK,
    )
    assert r.history[0] == start  # the start is evaluated first
    assert r.score >= start
    # A different objective has a different optimum: not WF's limits.
    assert r.artificial != wf.artificial


def test_expected_search_finds_the_grid_maximum_of_one_joint() -> None:
    """Only A3 searched: a 2-degree grid of its half-width finds nothing better than the search."""
    fixed = {1: (-11.0, 11.0), 2: (-100.0, 100.0)}
    p = (0.2, 0.2, 0.6)
    r = ftws.optimize(
        PAPER_LINKS,
        fixed=fixed,
        objective="expected",
        failure_probability=p,
        maxiter=4,
        popsize=5,
        polish_evals=40,
    )
    grid = []
    for a in np.arange(0.0, 181.0, 2.0):
        ws = ftws.compute(PAPER_LINKS, [fixed[1], fixed[2], (-a, a)])
        if ws.components("WF") <= 1:
            grid.append(ws.expected_area(p))
    # The search polishes far below the grid's step, so it must reach the grid's best;
    # 1e-9 relative allows for the grid landing on the optimum itself (rounding).
    assert r.score >= max(grid) * (1.0 - 1e-9)


def test_failure_rates_with_mission_time() -> None:
    fixed = {1: (-11, 11), 2: (-100, 100)}
    rates, t = (1e-3, 2e-3, 5e-3), 100.0
    r = ftws.optimize(
        PAPER_LINKS,
        fixed=fixed,
        objective="expected",
        failure_rates=rates,
        mission_time=t,
        maxiter=1,
        popsize=3,
        polish_evals=5,
    )
    assert r.score == r.workspace().expected_area(failure_rates=rates, mission_time=t)


def test_failed_designs_count_as_empty() -> None:
    assert WFArea().failed == Evaluation(0.0, False, 0.0, (0.0,))
    assert ExpectedArea(P).failed.acceptable is False


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(objective="area"), r"objective must be one of WF, expected .*got 'area'"),
        (dict(objective="expected"), r"objective='expected' needs failure_probability"),
        (dict(failure_probability=P), r"go with objective='expected', got objective='WF'"),
        (
            dict(objective="expected", failure_probability=(0.1, -0.1, 0.1)),
            r"failure_probability\[1\] \(joint 2\) must be >= 0, got -0.1",
        ),
        (
            dict(objective="expected", failure_probability=(0.1, math.nan, 0.1)),
            r"failure_probability\[1\] \(joint 2\) must be a finite number, got nan",
        ),
        (
            dict(objective="expected", failure_probability=(0.1, 0.1)),
            r"failure_probability must have 3 entries \(one per joint\), got 2",
        ),
        (
            dict(objective="expected", failure_probability=(0.3, 0.0, 0.0), failures=(2, 3)),
            r"failure_probability must be positive for at least one joint of the failure set",
        ),
        (
            dict(objective="expected", failure_probability=(0.1, 1.5, 0.1)),
            r"failure_probability\[1\] \(joint 2\) must be <= 1, got 1.5",
        ),
        (
            dict(objective="expected", failure_rates=(1e-3, 1e-3, 1e-3)),
            r"failure_rates need a mission_time",
        ),
        (
            dict(objective="expected", failure_rates=(1e-3, 1e-3, 1e-3), mission_time=-1),
            r"mission_time must be a positive finite number, got -1.0",
        ),
        (dict(mission_time=3.0), r"go with objective='expected'"),
    ],
)
def test_bad_objectives_raise_value_error(kwargs: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        ftws.optimize(EQUAL, **{**QUICK, **kwargs})


def test_make_objective_passes_an_objective_through() -> None:
    goal = WFArea(connected=False)
    assert make_objective(goal, (1, 2, 3)) is goal
    with pytest.raises(ValueError, match="go with objective='expected'"):
        make_objective(goal, (1, 2, 3), failure_probability=P)
