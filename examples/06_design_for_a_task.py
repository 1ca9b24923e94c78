"""Design for a task: artificial limits that keep an inspection path reachable after any failure.

A designer does not start from limits but from a task: here, for the equal-link
arm L = [1, 1, 1] with any joint liable to lock (F = {1, 2, 3}, no physical
limits), a straight inspection path at x = 2.25 from y = -0.6 to 0.6 that
must stay reachable, and followable, after any one joint locks.

1. The limits with the largest WF (A = [+-18.20, +-111.35, +-111.35] deg,
   WF area 3.562) miss it: the path's ends stick out of WF.
2. ``ftws.design_for_task`` (objective ``"margin"``) finds limits that put the
   whole path in WF as deep as it can.
3. With ``objective="area"``, started from that design, it keeps the path in
   WF and makes WF as large as it can instead.

It prints each check and writes ``design_for_a_task.png``: the three designs
with the path over their regions (the parts outside WF in red).

Run ``python examples/06_design_for_a_task.py [OUT_DIR]``.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import ftws
from ftws.export import plot_task, plot_workspace

LINKS = (1.0, 1.0, 1.0)
#: The limits with the largest WF for L = [1, 1, 1] (``examples/04_optimize_equal_links.py``).
WF_OPTIMUM_DEG = [(-18.20, 18.20), (-111.35, 111.35), (-111.35, 111.35)]
#: The inspection path: a straight segment in front of the arm.
PATH = [(2.25, -0.6), (2.25, 0.6)]


def _check(name: str, ws: ftws.Workspace, task: ftws.Task) -> ftws.TaskReport:
    report = ws.check_task(task)
    verdict = "failure tolerant" if report.ok else "NOT failure tolerant"
    limits = ", ".join(f"±{hi:.2f}" for _, hi in ws.robot.design().artificial)
    print(
        f"{name}: A = [{limits}] deg, WF area {ws.area('WF'):.4f}: the path is {verdict} "
        f"(margin {report.margin:+.4f}, outside WF: {report.outside_parts['WF'].length:.3f} "
        f"of its length {task.length:.3f})"
    )
    return report


def main(
    out_dir: str | Path = "out", *, maxiter: int = 6, popsize: int = 5, polish_evals: int = 150
) -> dict[str, object]:
    """Check the path on the WF optimum, design for it twice, draw the three; return the data.

    ``maxiter``, ``popsize`` and ``polish_evals`` are the search settings of
    :func:`ftws.design_for_task` (smaller values make a quick smoke run).
    """
    from matplotlib.figure import Figure

    task = ftws.Task(path=PATH)
    settings = dict(maxiter=maxiter, popsize=popsize, polish_evals=polish_evals)
    optimum = ftws.compute(LINKS, WF_OPTIMUM_DEG)
    before = _check("largest WF", optimum, task)

    start = time.perf_counter()
    margin = ftws.design_for_task(LINKS, task, objective="margin", **settings)
    print(f"design_for_task(objective='margin'): {margin.message}")
    print(f"  {margin.evaluations} evaluations in {time.perf_counter() - start:.1f} s")
    deep = _check("deepest margin", margin.workspace(), task)

    start = time.perf_counter()
    area = ftws.design_for_task(
        LINKS, task, objective="area", initial=[margin.artificial], **settings
    )
    print(f"design_for_task(objective='area'): {area.message}")
    print(f"  {area.evaluations} evaluations in {time.perf_counter() - start:.1f} s")
    large = _check("largest WF holding the path", area.workspace(), task)

    fig = Figure(figsize=(15.0, 5.4), layout="constrained")
    panels = [
        ("the largest WF", optimum, before),
        ("the deepest margin", margin.workspace(), deep),
        ("the largest WF holding the path", area.workspace(), large),
    ]
    for ax, (title, ws, report) in zip(fig.subplots(1, 3), panels):
        plot_workspace(ws, ax, layers=("W0", "WF"), title="")
        plot_task(report, ax)
        limits = ", ".join(f"±{hi:.1f}°" for _, hi in ws.robot.design().artificial)
        ax.set_title(
            f"{title}\nA = [{limits}], WF {ws.area('WF'):.3f}, margin {report.margin:+.3f}",
            fontsize=10,
        )
        ax.get_legend().remove()  # three legends would not fit: the titles say it
        ax.set_xlim(-1.5, 3.2)
        ax.set_ylim(-2.7, 2.7)
    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "design_for_a_task.png"
    fig.savefig(path, dpi=110, metadata={"Software": None})
    print(f"wrote {path}")
    return {
        "before": before.summary(),
        "margin": margin.to_dict(),
        "area": area.to_dict(),
    }


if __name__ == "__main__":
    main(*sys.argv[1:2])
