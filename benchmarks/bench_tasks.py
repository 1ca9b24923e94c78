"""Time task checks: path_after_failure against the brute-force trace, and check_task.

Prints medians (after a warm-up) of

* the exact after-failure analysis of the docs' breaking path (one joint,
  physical limits) resampled to 18, 180, 1800 and 18000 vertices, with the
  time per vertex, and the brute-force trace (ftws.reference.reference_path,
  721 lock angles, spacing = length / 2000) on the 18-vertex path, and their
  ratio;
* check_task on the L = [1, 1, 1] optimum for 1000, 10000 and 100000 points
  inside WF (no reasons to explain), and for an 18-vertex path.

    python benchmarks/bench_tasks.py [--runs 5]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from collections.abc import Callable

import numpy as np
import shapely

import ftws
from ftws.reference import reference_path
from ftws.robot import Robot

ROBOT = Robot.from_degrees(
    (1.0, 1.0, 1.0), [(-60, 60), (-150, 150), (20, 55)], [(-60, 60), None, None], failures=[3]
)
_T2 = 2.0 + 2.0 * math.cos(math.radians(40.0))
_CB = math.cos(math.radians(25.0))
RHO = _CB + math.sqrt(_CB * _CB + _T2 - 1.0)
OPTIMUM = dict(links=(1.0, 1.0, 1.0), artificial=[(-18.20, 18.20)] + [(-111.35, 111.35)] * 2)


def _path(n: int) -> np.ndarray:
    psi = np.radians(np.linspace(35.0, -50.0, n))
    return RHO * np.stack([np.cos(psi), np.sin(psi)], axis=1)


def _median(f: Callable[[], object], runs: int) -> float:
    f()  # warm-up
    out = []
    for _ in range(runs):
        t = time.perf_counter()
        f()
        out.append(time.perf_counter() - t)
    return statistics.median(out)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()

    print("path_after_failure (joint 3, B1 = [-60, 60] deg), median seconds:")
    for n in (18, 180, 1800, 18000):
        path = _path(n)
        t = _median(lambda p=path: ftws.path_after_failure(ROBOT, p), args.runs)
        print(f"  {n:6d} vertices: {t:.4f} s ({1e6 * t / n:.1f} us per vertex)")
    path = _path(18)
    exact = _median(lambda: ftws.path_after_failure(ROBOT, path), args.runs)
    brute = _median(lambda: reference_path(ROBOT, path, 3, samples=721), max(1, args.runs // 2))
    print(
        f"  brute-force trace, 18 vertices: {brute:.3f} s; ratio brute / exact {brute / exact:.0f}"
    )

    ws = ftws.compute(**OPTIMUM)
    inner = ws.geometry("WF").buffer(-3 * ws.max_error)
    rng = np.random.default_rng(0)
    pts = rng.uniform(-3, 3, (400_000, 2))
    pts = pts[shapely.contains_xy(inner, pts[:, 0], pts[:, 1])]
    print("check_task on the L = [1, 1, 1] optimum, median seconds:")
    for n in (1000, 10_000, 100_000):
        task = ftws.Task(points=pts[:n])
        t = _median(lambda task=task: ws.check_task(task), max(1, args.runs // 2))
        print(f"  {n:6d} points inside WF: {t:.3f} s")
    path_task = ftws.Task(path=pts[:18])
    t = _median(lambda: ws.check_task(path_task), args.runs)
    print(f"  a random 18-vertex path: {t:.3f} s")


if __name__ == "__main__":
    main()
