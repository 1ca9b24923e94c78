"""Time one evaluation of each design objective: the compute, and what the objective adds.

An optimiser's evaluation is one ``ftws.compute`` of a new design followed by
the objective's ``evaluate``. This prints medians (cache cleared before each
run, so every region is rebuilt, as for a new design) of

* ``ftws.compute`` alone, then compute + ``WFArea`` (``optimize``'s default),
  compute + ``ExpectedArea`` (``objective="expected"``: three intersections
  W0 & W_i more), and compute + ``TaskObjective`` (``design_for_task``) for 12
  points, a 2-vertex path, a 4-vertex area, and 1000 points, on the L = [1, 1, 1]
  optimum (no physical limits);
* the same for docs/tasks.md's 18-vertex path with B1 = [-60, 60] deg (the
  exact after-failure analysis runs because the path lies in WF);

and the objective's share of the evaluation. Then it times two whole
searches (``design_for_task`` on 12 points and on the 2-vertex path, the
search settings of examples/06_design_for_a_task.py) and reports the time per
evaluation.

    python benchmarks/bench_objectives.py [--runs 7] [--no-search]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from collections.abc import Callable

import numpy as np

import ftws
from ftws.objectives import ExpectedArea, WFArea
from ftws.taskdesign import TaskObjective
from ftws.workspace import clear_cache

EQUAL = (1.0, 1.0, 1.0)
OPTIMUM = [(-18.20, 18.20), (-111.35, 111.35), (-111.35, 111.35)]
_T2 = 2.0 + 2.0 * math.cos(math.radians(40.0))
_CB = math.cos(math.radians(25.0))
RHO = _CB + math.sqrt(_CB * _CB + _T2 - 1.0)
_PSI = np.radians(np.linspace(35.0, -50.0, 18))
ARC = RHO * np.stack([np.cos(_PSI), np.sin(_PSI)], axis=1)
ARC_DESIGN = dict(
    links=EQUAL,
    artificial=[(-60, 60), (-150, 150), (45, 50)],
    physical=[(-60, 60), None, None],
    failures=(3,),
)


def _split(
    make: Callable[[], ftws.Workspace], evaluate: Callable[[ftws.Workspace], object], runs: int
) -> tuple[float, float]:
    """Median CPU seconds of a fresh compute and of the objective on its result."""
    evaluate(make())  # warm-up (imports, first allocations)
    computes, objectives = [], []
    for _ in range(runs):
        clear_cache()
        t0 = time.process_time()
        ws = make()
        t1 = time.process_time()
        evaluate(ws)
        t2 = time.process_time()
        computes.append(t1 - t0)
        objectives.append(t2 - t1)
    return statistics.median(computes), statistics.median(objectives)


def _points(n: int) -> ftws.Task:
    ws = ftws.compute(EQUAL, OPTIMUM)
    xy = np.random.default_rng(1).uniform(-3.0, 3.0, (20 * n, 2))
    return ftws.Task(points=xy[ws.contains("WF", xy)][:n])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--no-search", action="store_true", help="skip the two whole searches")
    args = parser.parse_args()

    weights = ftws.failure_weights((1, 2, 3), (0.05, 0.03, 0.02))
    tasks = {
        "12 points": _points(12),
        "1000 points": _points(1000),
        "path, 2 vertices": ftws.Task(path=[(2.0, -0.3), (2.0, 0.3)]),
        "area, 4 vertices": ftws.Task(area=[(1.5, -0.2), (1.9, -0.2), (1.9, 0.2), (1.5, 0.2)]),
    }

    def optimum() -> ftws.Workspace:
        return ftws.compute(EQUAL, OPTIMUM)

    def arc_design() -> ftws.Workspace:
        return ftws.compute(**ARC_DESIGN)  # type: ignore[arg-type]  # its own keywords

    rows: list[tuple[str, Callable[[], ftws.Workspace], Callable[[ftws.Workspace], object]]] = [
        ("WF", optimum, WFArea().evaluate),
        ("expected", optimum, ExpectedArea(weights).evaluate),
    ]
    rows += [
        (f"task margin, {name}", optimum, TaskObjective(task, "margin", 3.0).evaluate)
        for name, task in tasks.items()
    ]
    arc = TaskObjective(ftws.Task(path=ARC), "margin", 3.0)
    rows.append(("task margin, docs' path, B1 +-60", arc_design, arc.evaluate))
    print(f"median CPU ms of {args.runs} (cache cleared each run): a new design's compute, then")
    print("the objective on it (L = [1, 1, 1] optimum; the last: A3 = [45, 50], B1 = [-60, 60])")
    print(f"  {'objective':36s} {'compute':>8s} {'objective':>10s} {'share':>7s}")
    for label, make, evaluate in rows:
        c, o = _split(make, evaluate, args.runs)
        print(f"  {label:36s} {1e3 * c:8.1f} {1e3 * o:10.2f} {100 * o / (c + o):6.1f}%")

    if args.no_search:
        return
    print("whole searches, design_for_task(L = [1, 1, 1], maxiter=6, popsize=5):")
    for name in ("12 points", "path, 2 vertices"):
        start = time.perf_counter()
        r = ftws.design_for_task(EQUAL, tasks[name], maxiter=6, popsize=5)
        seconds = time.perf_counter() - start
        print(
            f"  {name:18s} {seconds:6.1f} s, {r.evaluations} evaluations, "
            f"{1e3 * seconds / r.evaluations:5.1f} ms each, success {r.success}"
        )


if __name__ == "__main__":
    main()
