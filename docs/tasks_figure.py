"""A path inside WF that breaks after a failure: the figure of docs/tasks.md.

L = [1, 1, 1], B1 = [-60, 60] deg, joint 3 may fail with A3 = [20, 55] deg.
The path (an arc about the base) lies in WF point by point, but when joint 3
locks anywhere in (20, 40) deg neither elbow branch of the remaining 2R arm
follows all of it: one passes joint 1's limit at the start, the other near
the end (tests/test_taskpaths.py derives this by hand).

Run ``python docs/tasks_figure.py [OUT_DIR]`` (default ``docs``); it writes
``tasks_path_after_failure.png``.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from shapely.ops import substring

import ftws
from ftws.export import plot_workspace
from ftws.membership import locked_configurations
from ftws.taskpaths import BRANCHES, branch_stretches

LINKS = (1.0, 1.0, 1.0)
ARTIFICIAL_DEG = [(-60.0, 60.0), (-150.0, 150.0), (20.0, 55.0)]
PHYSICAL_DEG = [(-60.0, 60.0), None, None]
FAILURES = (3,)
# The path: the circle on which beta = 25 deg when theta = 40 deg, from 35 to -50 deg.
_T2 = 2.0 + 2.0 * math.cos(math.radians(40.0))
_CB = math.cos(math.radians(25.0))
RHO = _CB + math.sqrt(_CB * _CB + _T2 - 1.0)
_PSI = np.radians(np.linspace(35.0, -50.0, 18))
PATH = RHO * np.stack([np.cos(_PSI), np.sin(_PSI)], axis=1)
BRANCH_COLORS = ("#332288", "#DDAA33")  # elbow angle >= 0, <= 0 (not a region colour)
BREAK_COLOR = "#C00000"


def main(out_dir: str | Path = "docs") -> dict[str, object]:
    """Check the path, draw the two panels, write the PNG; return the verdict as data."""
    from matplotlib.colors import ListedColormap
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    ws = ftws.compute(LINKS, ARTIFICIAL_DEG, PHYSICAL_DEG, FAILURES)
    task = ftws.Task(path=PATH)
    report = ws.check_task(task)
    (verdict,) = report.after_failure
    brk = verdict.breaks[0]
    print(report.describe())

    fig = Figure(figsize=(13.5, 5.4), layout="constrained")
    ax, ax2 = fig.subplots(1, 2, width_ratios=(1.45, 1.0))

    # Left: the regions, the path, what each branch cannot follow at the lock angle.
    _, qs = locked_configurations(
        ws.robot.links,
        np.array([brk.point]),
        3,
        np.array([[brk.lock_angle]]),
        ws.robot.ranges_locked(3),
    )
    plot_workspace(ws, ax, layers=("W0", "W3", "WF"), arm_q=qs[0, 0, brk.branch], title="")
    regions = ax.get_legend()
    handles = list(regions.legend_handles) if regions is not None else []
    labels = [t.get_text() for t in regions.get_texts()] if regions is not None else []
    for b, stretches in enumerate(brk.stretches):
        for s0, s1 in stretches:
            piece = substring(task.geometry, s0, s1)  # arc lengths -> the stretch
            ax.plot(*np.asarray(piece.coords).T, color=BRANCH_COLORS[b], lw=9, alpha=0.9, zorder=4)
        handles.append(Line2D([], [], color=BRANCH_COLORS[b], lw=6))
        labels.append(f"branch {b} ({BRANCHES[b]}) cannot follow")
    (line,) = ax.plot(*PATH.T, color="black", lw=2.0, zorder=5)
    ax.plot(*PATH[0], "o", color="black", ms=6, zorder=6)
    (cross,) = ax.plot(*brk.point, "X", color=BREAK_COLOR, ms=13, mec="white", zorder=7)
    handles += [line, cross]
    labels += ["the task: a path in WF (dot: start)", "where the motion breaks"]
    ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    ax.set_title(
        f"Joint 3 locked at {math.degrees(brk.lock_angle):.1f} deg: branch {brk.branch} follows "
        f"the path to s = {brk.s:.2f} of {verdict.length:.2f},\nthen {brk.cause}",
        fontsize=9,
    )

    # Right: for every lock angle of A3, where along the path each branch fails.
    a3 = ws.robot.artificial[2]
    thetas = np.linspace(a3.lower, a3.upper, 301)
    s_grid = np.linspace(0.0, verdict.length, 401)
    extent = (math.degrees(a3.lower), math.degrees(a3.upper), 0.0, verdict.length)
    masks = np.zeros((2, len(s_grid), len(thetas)), dtype=bool)
    for k, theta in enumerate(thetas):
        for b, stretches in enumerate(branch_stretches(ws.robot, PATH, 3, theta)):
            for s0, s1 in stretches:
                masks[b, (s_grid >= s0) & (s_grid <= s1), k] = True
    for b in (0, 1):
        cmap = ListedColormap([(0, 0, 0, 0), BRANCH_COLORS[b]])
        ax2.imshow(
            masks[b],
            origin="lower",
            extent=extent,
            aspect="auto",
            cmap=cmap,
            interpolation="nearest",
            alpha=0.85,
            vmin=0,
            vmax=1,
        )
    for brk_k in verdict.breaks:
        lo, hi = (math.degrees(a) for a in brk_k.lock_range)
        ax2.axvspan(lo, hi, color=BREAK_COLOR, alpha=0.12, lw=0)
        ax2.text(
            (lo + hi) / 2,
            verdict.length * 1.02,
            "no branch follows the whole path",
            ha="center",
            va="bottom",
            fontsize=8,
            color=BREAK_COLOR,
        )
    ax2.axvline(math.degrees(brk.lock_angle), color=BREAK_COLOR, lw=1, ls="--")
    ax2.plot(math.degrees(brk.lock_angle), brk.s, "X", color=BREAK_COLOR, ms=11, mec="white")
    ax2.legend(
        [Patch(color=c) for c in BRANCH_COLORS],
        [f"branch {b} cannot follow" for b in (0, 1)],
        loc="center right",
        fontsize=8,
    )
    ax2.set_xlim(extent[0], extent[1])
    ax2.set_ylim(0, verdict.length * 1.12)
    ax2.set_xlabel("lock angle of joint 3 (deg)")
    ax2.set_ylabel("arc length s along the path, from its start")
    ax2.set_title("Where each elbow branch cannot follow the path", fontsize=9)

    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "tasks_path_after_failure.png"
    fig.savefig(path, dpi=130)
    print(f"wrote {path}")
    return {"inside": report.inside, "ok": report.ok, "breaks": report.summary()["after_failure"]}


if __name__ == "__main__":
    main(*sys.argv[1:2])
