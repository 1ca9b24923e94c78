"""Failure-tolerance map: which joint failures each point of W0 survives, and how likely.

WF is all or nothing: a point outside WF may still survive two of the three
possible failures. For the paper's robot (Fig. 1: L = [1, 2, 1],
A = [+-11, +-100, +-150] degrees, F = {1, 2, 3}) this partitions W0 into
cells by the set of failures their points survive, prints the cell table
(exact areas and pieces), and, for failure probabilities where the base joint
fails most often, the probability that a point stays reachable after one
failure and the expected surviving area. It writes ``tolerance_map.png``:
the cells on the left, the survival probability on the right.

Run ``python examples/07_tolerance_map.py [OUT_DIR]``.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import shapely
from matplotlib import colormaps
from matplotlib.axes import Axes
from matplotlib.cm import ScalarMappable
from matplotlib.colors import Normalize
from matplotlib.figure import Figure
from matplotlib.patches import Patch, PathPatch
from matplotlib.path import Path as MplPath

import ftws

LINKS = (1.0, 2.0, 1.0)
ARTIFICIAL_DEG = [(-11.0, 11.0), (-100.0, 100.0), (-150.0, 150.0)]
#: Probability that each joint fails during the mission: the base joint carries the most load.
FAILURE_PROBABILITY = (0.05, 0.03, 0.02)

# Okabe & Ito's colour-blind-safe set, one colour per survival set; the cell
# that survives every failure (WF) keeps WF's vermillion.
CELL_COLORS = {
    (): "#DDDDDD",
    (1,): "#E69F00",
    (2,): "#009E73",
    (3,): "#CC79A7",
    (1, 2): "#F0E442",
    (1, 3): "#56B4E9",
    (2, 3): "#0072B2",
    (1, 2, 3): "#D55E00",
}


def _path(geometry: shapely.Geometry) -> MplPath:
    """A matplotlib path of a (Multi)Polygon, holes included (nonzero winding)."""
    vertices, codes = [], []
    for polygon in shapely.get_parts(shapely.orient_polygons(geometry)):
        for ring in [polygon.exterior, *polygon.interiors]:
            xy = np.asarray(ring.coords)
            vertices.append(xy)
            codes += [MplPath.MOVETO] + [MplPath.LINETO] * (len(xy) - 2) + [MplPath.CLOSEPOLY]
    return MplPath(np.concatenate(vertices), codes)


def _label(joints: Sequence[int]) -> str:
    return "{" + ", ".join(map(str, joints)) + "}"


def _draw(
    ax: Axes, tm: ftws.ToleranceMap, color_of: Callable[[ftws.ToleranceCell], object], reach: float
) -> None:
    for cell in tm.cells.values():
        if cell.geometry.is_empty:
            continue
        full = cell.survives == frozenset(tm.failures)  # WF: outline it
        ax.add_patch(
            PathPatch(
                _path(cell.geometry),
                facecolor=color_of(cell),
                edgecolor="#1A1A1A" if full else "#333333",
                lw=1.0 if full else 0.4,
            )
        )
    ax.plot([0.0], [0.0], marker="o", color="black", ms=4)
    ax.set_xlim(-1.05 * reach, 1.05 * reach)
    ax.set_ylim(-1.05 * reach, 1.05 * reach)
    ax.set_aspect("equal")
    ax.set_xlabel("x (link-length units)")
    ax.set_ylabel("y")


def main(out_dir: str | Path = "out") -> dict[str, object]:
    """Print the cell table and the expected surviving area; write the PNG; return them."""
    ws = ftws.compute(links=LINKS, artificial=ARTIFICIAL_DEG, failures=(1, 2, 3))
    tm = ws.tolerance_map()
    weights = ftws.failure_weights(ws.robot.failures, FAILURE_PROBABILITY)
    print(f"W0 area {tm.total_area:.4f}; cells by the failures their points survive:")
    print("  survives     area   of W0  pieces  survival")
    for row in tm.rows():
        joints: list[int] = row["survives"]  # type: ignore[assignment]
        surv = sum(weights[j - 1] for j in joints)
        print(
            f"  {_label(joints):10s} {row['area']:7.4f}  {row['fraction']:6.1%}  {row['pieces']:6d}"
            f"  {surv:8.3f}"
        )
    expected = ws.expected_area(FAILURE_PROBABILITY)
    print(
        f"p = {FAILURE_PROBABILITY}: the failed joint is 1, 2, 3 with probability "
        + ", ".join(f"{w:.3f}" for w in weights)
    )
    wf, w0 = ws.area("WF"), tm.total_area
    print(f"expected surviving area {expected:.4f} (WF {wf:.4f}, W0 {w0:.4f})")

    fig = Figure(figsize=(11.0, 5.0), layout="constrained")
    left, right = fig.subplots(1, 2)
    _draw(left, tm, lambda c: CELL_COLORS[tuple(sorted(c.survives))], ws.reach)
    left.set_title("Failures survived (cells of W0)")
    handles = [
        Patch(facecolor=CELL_COLORS[tuple(sorted(c.survives))], label=_label(sorted(c.survives)))
        for c in sorted(tm.cells.values(), key=lambda c: (-len(c.survives), sorted(c.survives)))
        if c.pieces
    ]
    left.legend(handles=handles, title="survives", loc="lower left", fontsize=8)

    cmap, norm = colormaps["viridis"], Normalize(0.0, 1.0)
    _draw(
        right,
        tm,
        lambda c: cmap(norm(sum(weights[j - 1] for j in c.survives))),
        ws.reach,
    )
    right.set_title(f"P(still reachable | one joint fails), p = {FAILURE_PROBABILITY}")
    fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=right, label="survival probability")
    fig.suptitle(f"L = {list(LINKS)}, A = {ARTIFICIAL_DEG} deg: expected area {expected:.3f}")

    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "tolerance_map.png"
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")
    return {
        "robot": ws.robot.to_degrees(),
        "areas": {name: ws.area(name) for name in ftws.REGION_NAMES},
        "rows": tm.rows(),
        "expected_area": expected,
        "weights": weights,
    }


if __name__ == "__main__":
    main(*sys.argv[1:2])
