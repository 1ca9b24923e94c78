"""Time the failure-tolerance map against ftws.compute on the paper's robot (cold caches).

For each case, after a warm-up, every run clears the region cache
(``ftws.workspace.clear_cache()``; the intersections I_T are keyed by the
regions it holds, so they go cold too), then times ``compute_robot``,
``ws.tolerance_map()`` and ``ws.expected_area(p)`` (on a fresh workspace
with only compute's regions cached) separately. Prints medians and the
ratio to compute.

    python benchmarks/bench_tolerance.py [--runs 30]
"""

from __future__ import annotations

import argparse
import statistics
import time

import ftws
from ftws.robot import Robot
from ftws.workspace import clear_cache

CASES = {
    "fig1": [(-11, 11), (-100, 100), (-150, 150)],
    "fig2a": [(-11, 11), (-100, 100), (-100, 100)],
    "fig2b": [(-11, 11), (-100, 100), (-90, 90)],
    "fig1 B=+-170": [(-11, 11), (-100, 100), (-150, 150)],
}
PHYSICAL = {"fig1 B=+-170": [(-170, 170)] * 3}
P = (0.05, 0.03, 0.02)


def _run(robot: Robot) -> tuple[float, float, float]:
    clear_cache()
    t0 = time.perf_counter()
    ws = ftws.compute_robot(robot)
    t1 = time.perf_counter()
    ws.tolerance_map()
    t2 = time.perf_counter()
    clear_cache()
    fresh = ftws.compute_robot(robot)
    t3 = time.perf_counter()
    fresh.expected_area(P)
    t4 = time.perf_counter()
    return t1 - t0, t2 - t1, t4 - t3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=30)
    args = parser.parse_args()
    print(f"median of {args.runs} runs after a warm-up, caches cleared each run")
    head = ("case", "compute", "map", "ratio", "E[area]", "ratio")
    print("  {:14s} {:>10s} {:>10s} {:>6s} {:>10s} {:>6s}".format(*head))
    for name, art in CASES.items():
        robot = Robot.from_degrees((1, 2, 1), art, PHYSICAL.get(name))
        _run(robot)  # warm-up
        times = [_run(robot) for _ in range(args.runs)]
        c, m, e = (statistics.median(t[k] for t in times) for k in range(3))
        print(
            f"  {name:14s} {1e3 * c:8.2f}ms {1e3 * m:8.2f}ms {m / c:6.2f} "
            f"{1e3 * e:8.2f}ms {e / c:6.2f}"
        )


if __name__ == "__main__":
    main()
