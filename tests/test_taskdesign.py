"""Tests of ftws.design_for_task (ftws.taskdesign): limits that make a task failure tolerant."""

from __future__ import annotations

import math
import pickle
import sys
from pathlib import Path

import numpy as np
import pytest

import ftws
from ftws.taskdesign import TaskObjective, check_reachable, reach_range
from ftws.taskfit import task_fit

EQUAL = (1.0, 1.0, 1.0)
# The L = [1, 1, 1] optimum (tests/test_design.py; issue 11): WF area 3.56212.
OPTIMUM = [(-18.20, 18.20), (-111.35, 111.35), (-111.35, 111.35)]
# Small searches: these tests are about what the design is, not about the best design.
QUICK = dict(maxiter=3, popsize=4, polish_evals=20)

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "docs"))
import tasks_figure  # noqa: E402  (docs/tasks.md's path that breaks after a failure)

BREAKING_PATH = ftws.Task(path=tasks_figure.PATH)
BREAKING = dict(failures=tasks_figure.FAILURES, physical=tasks_figure.PHYSICAL_DEG)


@pytest.fixture(scope="module")
def optimum_points() -> ftws.Task:
    """Twelve points drawn inside the L = [1, 1, 1] optimum's WF."""
    ws = ftws.compute(EQUAL, OPTIMUM)
    rng = np.random.default_rng(1)
    xy = rng.uniform(-3.0, 3.0, (3000, 2))
    return ftws.Task(points=xy[ws.contains("WF", xy)][:12])


# -- the reach -----------------------------------------------------------------------------
@pytest.mark.parametrize("links", [(1, 1, 1), (1, 2, 1), (1, 1, 3), (3, 1, 1), (0.5, 2, 0.7)])
def test_reach_range_without_physical_limits_is_the_full_annulus(links: tuple) -> None:
    r_min, r_max = reach_range(links)
    assert r_max == pytest.approx(sum(links), abs=1e-12)
    assert r_min == pytest.approx(max(0.0, 2 * max(links) - sum(links)), abs=1e-7)


@pytest.mark.parametrize("seed", range(6))
def test_reach_range_against_a_dense_grid(seed: int) -> None:
    rng = np.random.default_rng(seed)
    links = tuple(rng.uniform(0.3, 2.0, 3))
    physical = [None]
    for _ in range(2):
        lo = rng.uniform(-180, 150)
        physical.append((lo, lo + rng.uniform(20, 300)))
    r_min, r_max = reach_range(links, physical)
    # |x| over a 601 x 601 grid of (q2, q3) in the box (q1 does not matter).
    q2 = np.radians(np.linspace(*physical[1], 601))[:, None]
    q3 = np.radians(np.linspace(*physical[2], 601))[None, :]
    l1, l2, l3 = links
    r = np.abs(l1 + l2 * np.exp(1j * q2) + l3 * np.exp(1j * (q2 + q3)))
    # The grid can only miss an extreme by the arm's speed times half a step:
    # |d|x|/dq| <= l2 + 2 l3 along either axis, steps below 300/600 degrees.
    step = math.radians(300.0 / 600.0)
    slack = (l2 + 2 * l3) * step
    assert r_min <= r.min() + 1e-12 and r.min() - r_min <= slack
    assert r_max >= r.max() - 1e-12 and r_max - r.max() <= slack


def test_beyond_the_reach_is_refused_naming_the_point() -> None:
    task = ftws.Task(points=[(1.0, 0.5), (0.0, -3.25)])
    with pytest.raises(
        ValueError,
        match=r"task point #1 \(0, -3.25\) is 3.25 from the base, "
        r"beyond the arm's reach 3 \(l1 \+ l2 \+ l3\)",
    ):
        ftws.design_for_task(EQUAL, task)


def test_the_hole_is_refused_also_between_vertices_and_inside_an_area() -> None:
    links = (1.0, 1.0, 3.0)  # the tip never comes nearer the base than 1
    with pytest.raises(
        ValueError,
        match=r"task point #0 \(0.5, 0\) is 0.5 from the base, inside "
        r"the hole of radius 1",
    ):
        ftws.design_for_task(links, ftws.Task(points=[(0.5, 0.0), (2.0, 0.0)]))
    with pytest.raises(ValueError, match=r"between vertices, \(0, 0.2\) is 0.2 from the base"):
        check_reachable(ftws.Task(path=[(-2.0, 0.2), (2.0, 0.2)]), links)
    ring = [(-2.0, -2.0), (2.0, -2.0), (2.0, 2.0), (-2.0, 2.0)]
    with pytest.raises(ValueError, match=r"between vertices, \(0, 0\) is 0 from the base"):
        check_reachable(ftws.Task(area=ring), links)
    hole = [(-0.4, -0.4), (0.4, -0.4), (0.4, 0.4), (-0.4, 0.4)]  # the area's hole holds the base
    with pytest.raises(ValueError, match=r"between vertices, \(0.4, -?0\) is 0.4 from the base"):
        check_reachable(
            ftws.Task(area=ftws.Task(area=ring).geometry.difference(ftws.Task(area=hole).geometry)),
            links,
        )
    check_reachable(ftws.Task(points=[(1.0, 0.0), (5.0, 0.0)]), links)  # both ends: not refused


def test_physical_limits_shrink_the_reach() -> None:
    physical = [None, (-90, 90), (-90, 90)]  # folded at most 90 degrees: never nearer than 1
    with pytest.raises(
        ValueError,
        match=r"inside the hole of radius 1 .*the nearest the tool "
        r"point comes within the physical limits",
    ):
        check_reachable(ftws.Task(points=[(0.0, 0.9)]), EQUAL, physical)
    physical = [None, (30, 90), None]  # joint 2 never straight: the tip stays inside 2 cos 15 + 1
    with pytest.raises(ValueError, match=r"beyond the arm's reach 2.93185 \(the farthest within"):
        check_reachable(ftws.Task(points=[(2.95, 0.0)]), EQUAL, physical)


def test_with_link_optimisation_the_reach_is_the_total_length() -> None:
    task = ftws.Task(points=[(3.5, 0.0)])
    check_reachable(task, EQUAL, optimize_links=True, total_length=4.0)
    with pytest.raises(ValueError, match=r"beyond the arm's reach 3 \(the total length\)"):
        check_reachable(task, EQUAL, optimize_links=True)


# -- the objective -------------------------------------------------------------------------
def test_the_objective_agrees_with_check_task_on_a_path_that_breaks() -> None:
    """docs/tasks.md: inside WF, but joint 3 locked in (20, 40) deg breaks it."""
    ws = ftws.compute(tasks_figure.LINKS, tasks_figure.ARTIFICIAL_DEG, **BREAKING)
    report = ws.check_task(BREAKING_PATH)
    assert report.inside and not report.ok
    e = TaskObjective(BREAKING_PATH, "margin", ws.reach).evaluate(ws)
    assert not e.acceptable and e.score == report.margin
    # The share of A3 = [20, 55] deg that breaks: (40 - 20) / 35, hand-derived in docs/tasks.md.
    assert e.record["broken"] == pytest.approx(20.0 / 35.0, abs=1e-9)
    assert -ws.max_error < e.merit < 0.0  # just below every acceptable design
    # With A3 = [45, 50] deg every lock angle leaves a branch: acceptable, as check_task says.
    good = ftws.compute(tasks_figure.LINKS, [(-60, 60), (-150, 150), (45, 50)], **BREAKING)
    e = TaskObjective(BREAKING_PATH, "margin", ws.reach).evaluate(good)
    assert e.acceptable == good.check_task(BREAKING_PATH).ok is True
    assert e.merit == e.score == good.check_task(BREAKING_PATH).margin


def test_the_fit_is_check_tasks_wf_part() -> None:
    ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    for task in (
        ftws.Task(points=[(0.0, 2.1), (3.7, 1.3), (0.2, 2.0)]),
        ftws.Task(path=[(0.0, 2.1), (0.0, 3.5), (1.0, 3.0)]),
        ftws.Task(area=[(-0.2, 1.9), (0.2, 1.9), (0.2, 3.4), (-0.2, 3.4)]),
    ):
        fit, report = task_fit(ws, task), ws.check_task(task)
        assert (fit.inside, fit.margin, fit.margin_error) == (
            report.inside,
            report.margin,
            report.margin_error,
        )
        assert fit.outside_indices == report.outside_indices["WF"]
        assert fit.outside_part.equals(report.outside_parts["WF"])
        if task.kind == "area":
            assert fit.coverage == report.coverage
        assert 0.0 < fit.coverage < 1.0


# -- the search ----------------------------------------------------------------------------
def test_optimum_points_pass_there_and_a_search_from_elsewhere_contains_them(
    optimum_points: ftws.Task,
) -> None:
    at_optimum = ftws.compute(EQUAL, OPTIMUM).check_task(optimum_points)
    assert at_optimum.ok and at_optimum.margin > 0
    far = [(-60.0, 60.0), (-40.0, 40.0), (-170.0, 170.0)]
    assert not ftws.compute(EQUAL, far).check_task(optimum_points).ok
    r = ftws.design_for_task(EQUAL, optimum_points, initial=[far], **QUICK)
    assert isinstance(r, ftws.TaskDesignResult) and isinstance(r, ftws.OptimizeResult)
    assert r.success and r.objective == "margin" and r.coverage == 1.0
    # The record reads as optimize's, and the report is check_task's on that design.
    ws = ftws.compute(**r.design.compute_kwargs())  # type: ignore[arg-type]
    assert (r.area, r.components) == (ws.area("WF"), ws.components("WF"))
    assert (
        r.task_report.ok and r.score == r.task_report.margin == ws.check_task(optimum_points).margin
    )
    assert r.history[-1] == r.score and r.artificial != tuple(far)
    assert r.message.startswith("all 12 points lie in WF with margin")


def test_area_objective_keeps_the_task_and_beats_its_start(optimum_points: ftws.Task) -> None:
    margin = ftws.design_for_task(EQUAL, optimum_points, **QUICK)
    r = ftws.design_for_task(
        EQUAL, optimum_points, objective="area", initial=[margin.artificial], **QUICK
    )
    assert r.success and r.task_report.ok and r.objective == "area"
    assert r.score == r.area >= margin.area  # warm-started from an acceptable design


def test_a_path_with_physical_limits_needs_lock_angles_that_do_not_break_it() -> None:
    r = ftws.design_for_task(
        tasks_figure.LINKS,
        BREAKING_PATH,
        symmetric=False,
        fixed={1: (-60, 60), 2: (-150, 150)},
        bounds={3: (0, 60)},
        maxiter=2,
        popsize=3,
        polish_evals=10,
        **BREAKING,
    )
    assert r.success and r.task_report.ok
    (verdict,) = r.task_report.after_failure
    assert verdict.joint == 3 and verdict.ok
    lo, hi = r.artificial[2]
    assert 40.0 - 1e-6 <= lo <= hi  # the path breaks for every lock angle below 40 deg
    assert r.message.endswith("it can be followed after every failure of F")


def test_an_infeasible_task_says_how_much_is_covered_and_why() -> None:
    # After joint 1 locks at theta, (+-2.9, 0) is reached only if |x - e(theta)| <= 2:
    # theta within 18 deg of 0 for one point and of 180 for the other. No interval A1
    # holds both without the angles between them, so no design has both in W1.
    task = ftws.Task(points=[(2.9, 0.0), (-2.9, 0.0), (1.5, 0.5)])
    r = ftws.design_for_task(EQUAL, task, **QUICK)
    assert not r.success and not r.task_report.ok
    assert r.coverage >= 1 / 3  # (1.5, 0.5) is easy
    assert r.coverage == task_fit(r.workspace(), task).coverage
    assert r.message.startswith("no limits found put all 3 points in WF; the best design covers")
    assert "is outside WF: not in" in r.message


def test_progress_reports_margins_and_can_stop(optimum_points: ftws.Task) -> None:
    seen: list[float] = []

    def stop_after_four(fraction: float, best: float) -> bool:
        seen.append(fraction)
        return len(seen) < 4

    r = ftws.design_for_task(EQUAL, optimum_points, progress=stop_after_four, **QUICK)
    assert r.stopped and r.evaluations == 4
    assert r.task_report.task is optimum_points


def test_the_result_pickles_for_worker_processes(optimum_points: ftws.Task) -> None:
    r = ftws.design_for_task(EQUAL, optimum_points, maxiter=0, popsize=2, polish_evals=0)
    again = pickle.loads(pickle.dumps(r))
    assert again.to_dict() == r.to_dict()
    assert again.task_report.describe() == r.task_report.describe()


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        (dict(objective="WF"), ValueError, r"objective must be one of margin, area, got 'WF'"),
        (dict(task=[(1.0, 1.0)]), TypeError, r"design_for_task takes a Task .*got list"),
        (dict(failures=(4,)), ValueError, r"failures: unknown joint 4"),
        (dict(links=(1, 0, 1)), ValueError, r"links\[1\] \(l2\) must be positive"),
        (
            dict(physical=[None, (10, 20), None]),
            ValueError,
            r"symmetric=True needs physical\[1\] \(joint 2\) = \(10, 20\) deg to contain 0",
        ),
        (dict(maxiter=-1), ValueError, r"maxiter must be an integer >= 0"),
    ],
)
def test_bad_input(kwargs: dict, error: type, match: str) -> None:
    args = {"links": EQUAL, "task": ftws.Task(points=[(1.0, 1.0)]), **kwargs}
    with pytest.raises(error, match=match):
        ftws.design_for_task(**args)
