"""Cells per second of ftws.atlas on a local process pool of 1 and 2 workers.

Runs the same N x N atlas (default 4 x 4, l2/l1 and l3/l1 in [0.3, 3], total
length 3) with a small search per cell, ``--runs`` times per worker count, each
run on a new pool (its start-up included, as a user sees it), and prints the
median wall time, cells per second, the ratio 2 workers / 1 worker, and how
busy the workers were (sum of the cells' own times over workers x wall time).
It also checks that both worker counts gave the same atlas, and prints the
best speed-up the warm starts' dependencies allow (cells of equal cost, no
start-up): with ``--no-warm-start`` the cells are independent.

    python benchmarks/bench_atlas.py [--n 4] [--runs 3] [--maxiter 2] [--popsize 3]
                                     [--no-warm-start]
"""

from __future__ import annotations

import argparse
import statistics
import time

import ftws


def _run(n: int, workers: int, search: dict) -> tuple[float, ftws.Atlas]:
    start = time.perf_counter()
    result = ftws.atlas(3.0, (0.3, 3.0, n), (0.3, 3.0, n), workers=workers, **search)
    return time.perf_counter() - start, result


def _ideal_speedup(n: int, workers: int, warm_start: bool) -> float:
    """n * n unit cells on ``workers`` with cell (i, j) after (i - 1, j) and (i, j - 1)."""
    if not warm_start:
        return n * n / -(-n * n // workers)
    finish: dict[tuple[int, int], int] = {}
    free = [0] * workers
    for i, j in sorted(((i, j) for i in range(n) for j in range(n)), key=lambda c: sum(c)):
        ready = max([finish[c] for c in ((i - 1, j), (i, j - 1)) if c in finish], default=0)
        k = min(range(workers), key=lambda w: free[w])
        finish[(i, j)] = max(free[k], ready) + 1
        free[k] = finish[(i, j)]
    return n * n / max(finish.values())


def _cells(result: ftws.Atlas) -> list[dict]:
    out = []
    for c in result.cells:
        data = c.to_dict()
        del data["seconds"]
        out.append(data)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=4, help="values per ratio (an n x n atlas)")
    parser.add_argument("--runs", type=int, default=3, help="runs per worker count")
    parser.add_argument("--maxiter", type=int, default=2)
    parser.add_argument("--popsize", type=int, default=3)
    parser.add_argument("--polish-evals", type=int, default=10)
    parser.add_argument("--no-warm-start", action="store_true", help="independent cells")
    args = parser.parse_args()
    search = dict(
        maxiter=args.maxiter,
        popsize=args.popsize,
        polish_evals=args.polish_evals,
        warm_start=not args.no_warm_start,
    )
    cells = args.n * args.n
    print(f"atlas {args.n} x {args.n} = {cells} cells, search {search}, {args.runs} runs each")
    rates: dict[int, float] = {}
    reference = None
    for workers in (1, 2):
        walls, busy = [], []
        for _ in range(args.runs):
            wall, result = _run(args.n, workers, search)
            walls.append(wall)
            busy.append(sum(c.seconds for c in result.cells) / (workers * wall))
            if reference is None:
                reference = _cells(result)
            assert _cells(result) == reference, "the atlas changed with the worker count"
        wall = statistics.median(walls)
        rates[workers] = cells / wall
        evaluations = sum(c.evaluations for c in result.cells) / cells
        print(
            f"workers={workers}: median {wall:.2f} s (runs {', '.join(f'{w:.2f}' for w in walls)}),"
            f" {rates[workers]:.2f} cells/s, workers busy {100 * statistics.median(busy):.0f} %,"
            f" {evaluations:.0f} evaluations per cell"
        )
    ideal = _ideal_speedup(args.n, 2, not args.no_warm_start)
    print(
        f"speed-up 2 / 1 workers: {rates[2] / rates[1]:.2f}x (same atlas: yes; "
        f"the dependencies allow at most {ideal:.2f}x)"
    )


if __name__ == "__main__":
    main()
