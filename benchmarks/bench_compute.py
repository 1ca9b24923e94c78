"""Time ftws.compute on this commit beside a baseline commit, and the brute-force reference.

Prints one table with a row per case of issue 10: the paper's Fig. 1 and
Fig. 2(a), random robots without and with physical limits (median, p90, max,
and how many needed the arrangement-wide fallback, ``exact_area`` False), the
paper robot with B = +-170 deg on every joint, a planar arm on a Kinova
Gen3's joints 2/4/6, ``import ftws`` and ``ftws compute`` as processes,
``ftws optimize --links 1 1 1`` (with ``--optimize``), and the brute-force
reference (ftws.reference) on the paper's Fig. 1 for the ratio.

Each baseline commit (``--baseline``, several separated by commas) is
checked out with ``git worktree add --detach`` into
``/tmp/ftws-baseline-<rev>`` and timed by the same code in a subprocess
with ``PYTHONPATH=<that>/src`` and the same Python; this commit is timed in
another subprocess. Every time row ends with the ratio baseline / this per
baseline. The two are interleaved run by run (the machine is shared
and noisy) and the region cache is cleared before every call. Each case is
timed ``--runs`` times per commit after one warm-up call; each random robot
``--robot-runs`` times, and its median is one sample of the distribution.
The table ends with the largest relative difference between this commit's
areas and each baseline's over every case (the mathematics must not move:
rounding only; but a baseline before 96b2575, which fixed the sign of the
parabolic correction in ``ParamCurve.green``, differs by up to ~6e-6
relative (1e-8 absolute, on a small WF) on regions bounded by non-circular
curves, and the table says so).

    python benchmarks/bench_compute.py [--baseline 1fb9e85[,42b5865]] [--runs 15] [--robots 20]
        [--physical-robots 60] [--grid 256] [--samples 721] [--optimize] [--optimize-physical]
        [--no-baseline]
        [--cpu] [--only fixed,free,phys,process]

``--cpu`` times the compute calls by the worker's process CPU time instead
of wall time (steadier when other jobs share the cores); ``--only`` runs a
subset of the rows.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SEED = 10  # issue 10

PAPER_LINKS = (1.0, 2.0, 1.0)
FIG1 = [(-11, 11), (-100, 100), (-150, 150)]
FIG2A = [(-11, 11), (-100, 100), (-100, 100)]
KINOVA = dict(
    links=(0.4454, 0.3143, 0.2553),
    artificial=[(-33.11, 33.11), (-68.11, 36.98), (-102.29, 107.04)],
    physical=[(-128.9, 128.9), (-147.8, 147.8), (-120.3, 120.3)],
)
CLI_ARGS = ["compute", "--links", "1", "2", "1", "--artificial", "-11", "11", "-100", "100"]
CLI_ARGS += ["-150", "150"]
#: The commit that fixed the sign of ParamCurve.green's parabolic correction.
GREEN_FIX = "96b2575"


# --------------------------------------------------------------------------- the robots


def _random_free(rng: np.random.Generator) -> dict:
    """A random robot without physical limits (degrees), any failure set."""
    links = [float(v) for v in rng.uniform(0.3, 2.0, 3)]
    art = []
    for _ in range(3):
        c, w = rng.uniform(-180, 180), rng.uniform(20, 340)
        art.append((float(c - w / 2), float(c + w / 2)))
    failures = [j for j in (1, 2, 3) if rng.random() < 0.7]
    return dict(links=links, artificial=art, physical=None, failures=failures)


def _random_physical(rng: np.random.Generator) -> dict:
    """A random robot with physical limits: symmetric and asymmetric, some joints free.

    Each joint is free with probability 1/4; otherwise its physical range is
    symmetric about 0 (probability 1/2) or anywhere, 60-350 deg wide, and its
    artificial range a random 20-95 % of it placed anywhere inside. A free
    joint gets an artificial range 20-340 deg wide anywhere. The failure set
    is any subset of {1, 2, 3}, the empty one included.
    """
    links = [float(v) for v in rng.uniform(0.3, 2.0, 3)]
    art, phys = [], []
    for _ in range(3):
        if rng.random() < 0.25:
            c, w = rng.uniform(-180, 180), rng.uniform(20, 340)
            art.append((float(c - w / 2), float(c + w / 2)))
            phys.append(None)
            continue
        w = rng.uniform(60, 350)
        c = 0.0 if rng.random() < 0.5 else rng.uniform(-180, 180)
        aw = w * rng.uniform(0.2, 0.95)
        ac = c + rng.uniform(-(w - aw) / 2, (w - aw) / 2)
        phys.append((float(c - w / 2), float(c + w / 2)))
        art.append((float(ac - aw / 2), float(ac + aw / 2)))
    if all(b is None for b in phys):  # at least one joint with physical limits
        c = float(np.mean(art[0]))
        half = 0.5 * (art[0][1] - art[0][0])
        phys[0] = (c - min(180.0, half * 1.3), c + min(180.0, half * 1.3))
    failures = [j for j in (1, 2, 3) if rng.random() < 0.6]
    return dict(links=links, artificial=art, physical=phys, failures=failures)


def robot_cases(n_free: int, n_physical: int) -> dict[str, dict]:
    """Every robot the table times, by name (degrees), drawn with a fixed seed."""
    cases = {
        "fig1": dict(links=PAPER_LINKS, artificial=FIG1, physical=None, failures=[1, 2, 3]),
        "fig2a": dict(links=PAPER_LINKS, artificial=FIG2A, physical=None, failures=[1, 2, 3]),
        "b170": dict(
            links=PAPER_LINKS, artificial=FIG1, physical=[(-170, 170)] * 3, failures=[1, 2, 3]
        ),
        "kinova": dict(**KINOVA, failures=[1, 2, 3]),
    }
    rng = np.random.default_rng(SEED)
    for k in range(n_free):
        cases[f"free{k}"] = _random_free(rng)
    rng = np.random.default_rng(SEED + 1)
    for k in range(n_physical):
        cases[f"phys{k}"] = _random_physical(rng)
    return cases


# --------------------------------------------------------------------------- the worker


def worker() -> None:
    """Serve timing requests on stdin (one JSON line each) with the ftws on sys.path."""
    import ftws
    from ftws.robot import Robot
    from ftws.workspace import clear_cache

    out = sys.stdout
    out.write(json.dumps({"ftws": ftws.__file__}) + "\n")
    out.flush()
    for line in sys.stdin:
        req = json.loads(line)
        if req["op"] == "compute":
            c = req["robot"]
            robot = Robot.from_degrees(c["links"], c["artificial"], c["physical"], c["failures"])
            clock = time.process_time if req.get("cpu") else time.perf_counter
            times = []
            for _ in range(req["runs"]):
                clear_cache()
                t = clock()
                ws = ftws.compute_robot(robot)
                times.append(clock() - t)
            reply = {
                "times": times,
                "areas": {n: ws.area(n) for n in ws.regions},
                "fallback": [n for n, r in ws.regions.items() if not r.exact_area],
            }
        elif req["op"] == "optimize":
            clear_cache()
            t = time.perf_counter()
            c = time.process_time()
            res = ftws.optimize(**req["kwargs"])
            reply = {
                "times": [time.perf_counter() - t],
                "cpu": time.process_time() - c,
                "area": float(res.area),
                "evaluations": int(res.evaluations),
            }
        elif req["op"] == "reference":
            from ftws.reference import reference_grid

            c = req["robot"]
            robot = Robot.from_degrees(c["links"], c["artificial"], c["physical"], c["failures"])
            t = time.perf_counter()
            reference_grid(robot, n=req["grid"], samples=req["samples"])
            reply = {"times": [time.perf_counter() - t]}
        else:
            reply = {"error": f"unknown op {req['op']!r}"}
        out.write(json.dumps(reply) + "\n")
        out.flush()


class Worker:
    """A worker subprocess timing one commit's ftws."""

    def __init__(self, src: Path) -> None:
        self.src = src
        env = dict(os.environ, PYTHONPATH=str(src))
        self.proc = subprocess.Popen(
            [sys.executable, str(Path(__file__).resolve()), "--worker"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            env=env,
            cwd="/",
        )
        hello = json.loads(self._readline())
        where = Path(hello["ftws"]).resolve()
        if not where.is_relative_to(src.resolve()):
            raise RuntimeError(f"worker for {src} imported ftws from {where}")

    def _readline(self) -> str:
        assert self.proc.stdout is not None
        line = self.proc.stdout.readline()
        if not line:
            raise RuntimeError(f"worker for {self.src} died")
        return line

    def ask(self, **req: object) -> dict:
        assert self.proc.stdin is not None
        self.proc.stdin.write(json.dumps(req) + "\n")
        self.proc.stdin.flush()
        return json.loads(self._readline())

    def close(self) -> None:
        if self.proc.stdin is not None:
            self.proc.stdin.close()
        self.proc.wait(timeout=30)


def baseline_src(rev: str) -> Path:
    """``src`` of a detached worktree of ``rev`` (created on first use)."""
    full = subprocess.run(
        ["git", "-C", str(ROOT), "rev-parse", "--short", rev],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    where = Path(f"/tmp/ftws-baseline-{full}")
    if not (where / "src" / "ftws").is_dir():
        subprocess.run(
            ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(where), full],
            check=True,
            capture_output=True,
        )
    return where / "src"


# --------------------------------------------------------------------------- timing


def _interleaved(workers: list[Worker], rounds: int, **req: object) -> list[dict]:
    """``rounds`` requests to every worker, alternating who goes first; merged replies."""
    merged: list[dict] = [{"times": []} for _ in workers]
    for r in range(rounds):
        order = range(len(workers)) if r % 2 == 0 else reversed(range(len(workers)))
        for k in order:
            reply = workers[k].ask(**req)
            if "error" in reply:
                raise RuntimeError(reply["error"])
            times = merged[k]["times"] + reply["times"]
            merged[k] = dict(reply, times=times)
    return merged


def _process_times(srcs: list[Path], cmd: list[str], runs: int) -> list[list[float]]:
    """Wall time of ``python cmd`` per commit, interleaved."""
    out: list[list[float]] = [[] for _ in srcs]
    for r in range(runs + 1):
        order = range(len(srcs)) if r % 2 == 0 else reversed(range(len(srcs)))
        for k in order:
            env = dict(os.environ, PYTHONPATH=str(srcs[k]))
            t = time.perf_counter()
            argv = [sys.executable, *cmd]
            subprocess.run(argv, env=env, cwd="/", check=True, capture_output=True)
            if r > 0:  # the first run warms the file cache
                out[k].append(time.perf_counter() - t)
    return out


def _fmt_time(t: float) -> str:
    return f"{1e3 * t:8.1f} ms" if t < 1.0 else f"{t:8.2f} s "


def _parse_time(text: str) -> float | None:
    """The seconds a :func:`_fmt_time` cell stands for (None for other cells)."""
    parts = text.split()
    if len(parts) != 2 or parts[1] not in ("ms", "s"):
        return None
    return float(parts[0]) * (1e-3 if parts[1] == "ms" else 1.0)


def _is_ancestor(older: str, rev: str) -> bool:
    """Whether commit ``older`` is an ancestor of (or is) ``rev``."""
    done = subprocess.run(
        ["git", "-C", str(ROOT), "merge-base", "--is-ancestor", older, rev], capture_output=True
    )
    return done.returncode == 0


def _rel_diff(a: dict[str, float], b: dict[str, float]) -> float:
    worst = 0.0
    for name, va in a.items():
        vb = b.get(name)
        if vb is None:
            continue
        worst = max(worst, abs(va - vb) / max(abs(va), abs(vb), 1e-300))
    return worst


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--baseline", default="1fb9e85", help="commit(s) to compare with, separated by commas"
    )
    parser.add_argument("--no-baseline", action="store_true", help="time this commit only")
    parser.add_argument("--runs", type=int, default=15, help="timed calls per fixed case")
    parser.add_argument("--robots", type=int, default=20, help="random robots, no physical")
    parser.add_argument("--physical-robots", type=int, default=60, help="... with physical")
    parser.add_argument("--robot-runs", type=int, default=3, help="timed calls per robot")
    parser.add_argument("--process-runs", type=int, default=7, help="runs per process row")
    parser.add_argument("--grid", type=int, default=256, help="reference grid (0: skip)")
    parser.add_argument("--samples", type=int, default=721, help="reference angles per joint")
    parser.add_argument("--optimize", action="store_true", help="add ftws optimize --links 1 1 1")
    parser.add_argument(
        "--optimize-physical",
        action="store_true",
        help="also optimise the Kinova arm with its physical limits (minutes on the baseline)",
    )
    parser.add_argument(
        "--cpu", action="store_true", help="time compute calls by process CPU time, not wall"
    )
    parser.add_argument(
        "--only", default="", help="comma-separated rows to run: fixed,free,phys,process"
    )
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        worker()
        return

    here = ROOT / "src"
    head = subprocess.run(
        ["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
        capture_output=True,
        text=True,
    ).stdout.strip()
    dirty = subprocess.run(
        ["git", "-C", str(ROOT), "status", "--porcelain", "src"], capture_output=True, text=True
    ).stdout.strip()
    labels = [f"{head}{'+' if dirty else ''} (this)"]
    srcs = [here]
    baselines = [] if args.no_baseline else [b for b in args.baseline.split(",") if b]
    for rev in baselines:
        srcs.append(baseline_src(rev))
        labels.append(f"{rev} (baseline)")
    workers = [Worker(s) for s in srcs]
    cases = robot_cases(args.robots, args.physical_robots)
    rows: list[tuple[str, list[str]]] = []
    worst_area = [0.0 for _ in baselines]
    fixed_fig1: list[float] = []
    try:
        only = set(args.only.split(",")) if args.only else {"fixed", "free", "phys", "process"}
        for name in ("fig1", "fig2a", "b170", "kinova") if "fixed" in only else ():
            for w in workers:  # warm-up
                w.ask(op="compute", robot=cases[name], runs=1)
            res = _interleaved(
                workers, args.runs, op="compute", robot=cases[name], runs=1, cpu=args.cpu
            )
            meds = [statistics.median(r["times"]) for r in res]
            if name == "fig1":
                fixed_fig1 = meds
            for j in range(1, len(res)):
                worst_area[j - 1] = max(
                    worst_area[j - 1], _rel_diff(res[0]["areas"], res[j]["areas"])
                )
            title = {
                "fig1": "paper Fig. 1, no physical limits",
                "fig2a": "paper Fig. 2(a), no physical limits",
                "b170": "paper robot, B = +-170 deg on every joint",
                "kinova": "Kinova Gen3 joints 2/4/6 (A and B of issue 10)",
            }[name]
            rows.append((f"{title} (median)", [_fmt_time(m) for m in meds]))

        for prefix, n, title in (
            ("free", args.robots, "random robots, no physical limits"),
            ("phys", args.physical_robots, "random robots with physical limits"),
        ):
            if prefix not in only:
                continue
            per: list[list[float]] = [[] for _ in workers]
            fallbacks = [0 for _ in workers]
            for k in range(n):
                robot = cases[f"{prefix}{k}"]
                for w in workers:
                    w.ask(op="compute", robot=robot, runs=1)  # warm-up
                res = _interleaved(
                    workers, args.robot_runs, op="compute", robot=robot, runs=1, cpu=args.cpu
                )
                for j, r in enumerate(res):
                    per[j].append(statistics.median(r["times"]))
                    fallbacks[j] += bool(r["fallback"])
                for j in range(1, len(res)):
                    worst_area[j - 1] = max(
                        worst_area[j - 1], _rel_diff(res[0]["areas"], res[j]["areas"])
                    )
            rows.append(
                (
                    f"{n} {title}: median",
                    [_fmt_time(statistics.median(p)) for p in per],
                )
            )
            rows.append(
                (f"{n} {title}: p90", [_fmt_time(float(np.percentile(p, 90))) for p in per])
            )
            rows.append((f"{n} {title}: max", [_fmt_time(max(p)) for p in per]))
            rows.append(
                (f"{n} {title}: fallback (exact_area False)", [f"{f:8d}   " for f in fallbacks])
            )

        for w in workers:
            w.close()
        workers = []
        for cmd, title in (
            ()
            if "process" not in only
            else (
                (["-c", "import ftws"], "python -c 'import ftws' (process, wall)"),
                (
                    ["-c", "import sys; from ftws.cli import main; sys.exit(main(sys.argv[1:]))"]
                    + CLI_ARGS,
                    "ftws compute --links 1 2 1 --artificial ... (process, wall)",
                ),
            )
        ):
            times = _process_times(srcs, cmd, args.process_runs)
            rows.append((title, [_fmt_time(statistics.median(t)) for t in times]))

        runs = [(dict(links=[1, 1, 1]), "ftws optimize --links 1 1 1")] if args.optimize else []
        if args.optimize_physical:
            kinova = dict(links=list(KINOVA["links"]), physical=KINOVA["physical"])
            runs.append((kinova, "optimize, Kinova arm with its physical limits"))
        if runs:
            workers = [Worker(s) for s in srcs]
            for kwargs, title in runs:
                res = _interleaved(workers, 1, op="optimize", kwargs=kwargs)
                rows.append((f"{title} (one run, wall)", [_fmt_time(r["times"][0]) for r in res]))
                rows.append((f"{title}: process CPU", [_fmt_time(r["cpu"]) for r in res]))
                rows.append((f"{title}: WF area found", [f"{r['area']:.5f}   " for r in res]))
                rows.append((f"{title}: evaluations", [f"{r['evaluations']:8d}   " for r in res]))
            for w in workers:
                w.close()
            workers = []

        if args.grid > 0:
            ref = Worker(here)
            reply = ref.ask(
                op="reference", robot=cases["fig1"], grid=args.grid, samples=args.samples
            )
            ref.close()
            t_ref = reply["times"][0]
            rows.append(
                (
                    f"brute-force reference, Fig. 1, {args.grid}^2 grid, {args.samples} angles",
                    [_fmt_time(t_ref)],
                )
            )
            rows.append(
                (
                    "ratio reference / exact, Fig. 1",
                    [f"{t_ref / m:8.0f}x   " for m in fixed_fig1],
                )
            )
    finally:
        for w in workers:
            w.close()

    # Ratios baseline / this on every time row.
    labels += [f"{rev} / this" for rev in baselines]
    for _title, vals in rows:
        secs = [_parse_time(v) for v in vals]
        if len(vals) == len(srcs) and all(t is not None for t in secs):
            vals += [f"{secs[j] / secs[0]:8.2f}x   " for j in range(1, len(srcs))]  # type: ignore[operator]
    width = max(len(r[0]) for r in rows)
    cw = max(16, *(len(lab) for lab in labels))
    cols = [f"{lab:>{cw}s}" for lab in labels]
    load = os.getloadavg()
    print(
        f"ftws.compute ({'process CPU' if args.cpu else 'wall'} time), cold cache, medians of "
        f"{args.runs} interleaved runs per fixed case and "
        f"{args.robot_runs} per random robot (seed {SEED}); load average "
        f"{load[0]:.2f} ({os.cpu_count()} cores)"
    )
    print(f"| {'case':{width}s} | " + " | ".join(cols) + " |")
    print(f"|{'-' * (width + 2)}|" + "|".join("-" * (len(c) + 2) for c in cols) + "|")
    for title, vals in rows:
        vals = vals + [""] * (len(cols) - len(vals))
        print(f"| {title:{width}s} | " + " | ".join(f"{v:>{cw}s}" for v in vals) + " |")
    for rev, worst in zip(baselines, worst_area):
        print(f"largest relative area difference from {rev}: {worst:.2e}")
        if not _is_ancestor(GREEN_FIX, rev):
            print(
                f"  ({rev} predates {GREEN_FIX}, which fixed the sign of the parabolic correction "
                "in ParamCurve.green: areas bounded by non-circular curves differ by up to "
                "~6e-6 relative (1e-8 absolute, on a small WF), as expected)"
            )


if __name__ == "__main__":
    main()
