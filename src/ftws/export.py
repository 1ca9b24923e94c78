"""Static figures of a :class:`~ftws.workspace.Workspace`: matplotlib plots, PNG and SVG.

matplotlib is imported inside the functions only, so ``import ftws.export``
stays cheap. Figures are built on :class:`matplotlib.figure.Figure` directly,
never through ``pyplot``: no global figure manager, no GUI backend, safe to
call from worker threads and on headless machines.

:data:`REGION_STYLE` is plain data (strings and floats) so that the GUI can
share the palette.
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
import shapely
from shapely.geometry.polygon import orient

from . import validation as check
from .kinematics import joint_positions
from .names import REGION_NAMES
from .palette import CANDIDATE_COLOR, REGION_COLORS, REGION_LABELS, TASK_COLORS
from .robot import JointLimits, Robot
from .workspace import Workspace

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure as MplFigure
    from matplotlib.path import Path as MplPath

    from .tasks import TaskReport

__all__ = [
    "FIGURE_FORMATS",
    "REGION_STYLE",
    "figure_bytes",
    "plot_task",
    "plot_workspace",
    "save_figure",
    "task_figure_bytes",
    "title_from_robot",
]

#: Colours and legend labels of the regions, shared with the GUI.
#:
#: The palette is Okabe & Ito's colour-blind-safe set. ``fill_alpha`` is the
#: opacity of the fill, ``edge_color`` and ``linewidth`` style the boundary.
#: WF gets a strong fill and a dark edge so that it stands out over W0-W3.
REGION_STYLE: dict[str, dict[str, str | float]] = {
    "W0": {
        "color": REGION_COLORS["W0"],
        "label": REGION_LABELS["W0"],
        "edge_color": REGION_COLORS["W0"],
        "fill_alpha": 0.10,
        "linewidth": 1.4,
    },
    "W1": {
        "color": REGION_COLORS["W1"],
        "label": REGION_LABELS["W1"],
        "edge_color": REGION_COLORS["W1"],
        "fill_alpha": 0.10,
        "linewidth": 1.2,
    },
    "W2": {
        "color": REGION_COLORS["W2"],
        "label": REGION_LABELS["W2"],
        "edge_color": REGION_COLORS["W2"],
        "fill_alpha": 0.10,
        "linewidth": 1.2,
    },
    "W3": {
        "color": REGION_COLORS["W3"],
        "label": REGION_LABELS["W3"],
        "edge_color": REGION_COLORS["W3"],
        "fill_alpha": 0.12,
        "linewidth": 1.2,
    },
    "WF": {
        "color": REGION_COLORS["WF"],
        "label": REGION_LABELS["WF"],
        "edge_color": "#1A1A1A",
        "fill_alpha": 0.70,
        "linewidth": 1.6,
    },
}

#: File formats :func:`figure_bytes` can render.
FIGURE_FORMATS = ("png", "svg")

_DPI = 200
_FIGSIZE = (9.0, 6.0)  # inches; the legend sits to the right of the square axes
_MARGIN = 0.08  # fraction of the reach added around the workspace
_CANDIDATE_COLOR = CANDIDATE_COLOR
_ARM_COLOR = "#222222"
_MARKER_COLOR = "#000000"
# Drawing order: translucent fills, their edges, the WF fill and edge, the arm, the marker;
# a task goes over the arm, the parts of it outside WF and its breaks on top.
_Z_FILL, _Z_EDGE, _Z_WF_FILL, _Z_WF_EDGE, _Z_ARM, _Z_MARKER = 1, 2, 3, 4, 5, 6
_Z_TASK, _Z_TASK_OUT, _Z_TASK_BREAK = 7, 8, 9


def _format_deg(value: float) -> str:
    """Format an angle in degrees compactly (``11``, ``-100``, ``12.5``)."""
    return f"{value:g}"


def _format_range(limits: JointLimits | None) -> str:
    """``±11°`` for a symmetric range, ``[lo°, hi°]`` otherwise, ``free`` for a full circle."""
    if limits is None or limits.is_full:
        return "free"
    # Round away the noise of the degrees -> radians -> degrees round trip.
    lo = round(math.degrees(limits.lower), 9) + 0.0
    hi = round(math.degrees(limits.upper), 9) + 0.0
    if lo == -hi and hi > 0.0:
        return f"±{_format_deg(hi)}°"
    return f"[{_format_deg(lo)}°, {_format_deg(hi)}°]"


def title_from_robot(robot: Robot) -> str:
    """One-line description of a robot's parameters, in degrees, for titles and tables.

    Parameters
    ----------
    robot : Robot

    Returns
    -------
    str
        ``L = [...]``, the artificial limits ``A``, the physical limits ``B``
        (only when some joint has them) and the failure set ``F``.

    Examples
    --------
    >>> robot = Robot.from_degrees([1, 2, 1], [(-11, 11), (-100, 100), (0, 150)], failures=())
    >>> title_from_robot(robot)
    'L = [1, 2, 1], A = [±11°, ±100°, [0°, 150°]], F = {}'
    """
    links = ", ".join(f"{v:g}" for v in robot.links)
    parts = [
        f"L = [{links}]",
        "A = [" + ", ".join(_format_range(a) for a in robot.artificial) + "]",
    ]
    if any(b is not None for b in robot.physical):
        parts.append("B = [" + ", ".join(_format_range(b) for b in robot.physical) + "]")
    parts.append("F = {" + ", ".join(str(j) for j in robot.failures) + "}")
    return ", ".join(parts)


def _check_layers(layers: Sequence[str]) -> tuple[str, ...]:
    if isinstance(layers, str):
        layers = (layers,)
    out = []
    for name in layers:
        if name not in REGION_NAMES:
            raise ValueError(
                f"layers: unknown region {name!r}; valid regions are {', '.join(REGION_NAMES)}"
            )
        if name not in out:
            out.append(name)
    return tuple(out)


def _check_arm_q(arm_q: npt.ArrayLike | None, robot: Robot) -> npt.NDArray[np.float64]:
    if arm_q is None:
        return np.array([0.5 * (lim.lower + lim.upper) for lim in robot.artificial])
    return check.configuration(arm_q, "arm_q")


def _check_marker(marker: Sequence[float] | None) -> tuple[float, float] | None:
    if marker is None:
        return None
    xy = check.vector(marker, "marker", 2)
    return float(xy[0]), float(xy[1])


def _polygon_path(geometry: shapely.Geometry) -> MplPath | None:
    """Build one compound matplotlib path of every polygon of ``geometry``, holes included.

    Exteriors run counter-clockwise and holes clockwise, so the holes stay
    empty under both the non-zero and the even-odd fill rule.
    """
    from matplotlib.path import Path as MplPath

    polygons = [
        g for g in shapely.get_parts(geometry) if isinstance(g, shapely.Polygon) and not g.is_empty
    ]
    if not polygons:
        return None
    vertices: list[npt.NDArray[np.float64]] = []
    codes: list[npt.NDArray[np.uint8]] = []
    for polygon in polygons:
        polygon = orient(polygon, sign=1.0)
        for ring in (polygon.exterior, *polygon.interiors):
            xy = np.asarray(ring.coords, dtype=float)[:, :2]
            ring_codes = np.full(len(xy), MplPath.LINETO, dtype=np.uint8)
            ring_codes[0] = MplPath.MOVETO
            ring_codes[-1] = MplPath.CLOSEPOLY
            vertices.append(xy)
            codes.append(ring_codes)
    return MplPath(np.concatenate(vertices), np.concatenate(codes))


def _area_label(ws: Workspace, name: str) -> str:
    area = ws.area(name)
    label = str(REGION_STYLE[name]["label"])
    if area <= 0.0:
        return f"{label}: empty"
    pieces = ws.components(name)
    text = f"{label}: {area:.3f}"
    if pieces > 1:
        text += f" ({pieces} pieces)"
    return text


def plot_workspace(
    ws: Workspace,
    ax: Axes | None = None,
    *,
    layers: Sequence[str] = REGION_NAMES,
    show_candidates: bool = False,
    arm_q: npt.ArrayLike | None = None,
    title: str | None = None,
    marker: Sequence[float] | None = None,
) -> Axes:
    """Draw the regions of a workspace, the arm and the base on matplotlib axes.

    Each region is filled translucently (holes stay empty) and its true
    boundary is drawn crisply on top; WF is filled strongly with a dark edge.
    The legend, outside the axes on the right, lists every drawn region with
    its area in link-length units squared.

    Parameters
    ----------
    ws : Workspace
        The result of :func:`ftws.compute`.
    ax : matplotlib Axes, optional
        Axes to draw on. By default a new headless
        :class:`matplotlib.figure.Figure` is made (reach it as ``ax.figure``).
    layers : sequence of str
        Regions to draw, from ``"W0", "W1", "W2", "W3", "WF"``.
    show_candidates : bool
        Also draw the candidate boundary curves of the drawn regions, thin and dashed.
    arm_q : array_like, shape (3,), optional
        Configuration of the drawn arm, in radians. Defaults to the midpoint
        of each joint's artificial limits.
    title : str, optional
        Axes title. Defaults to the robot parameters (:func:`title_from_robot`);
        ``""`` draws no title.
    marker : (float, float), optional
        A point to mark, in the units of the link lengths.

    Returns
    -------
    matplotlib Axes

    Raises
    ------
    ValueError
        For an unknown name in ``layers``, or a malformed ``arm_q`` or ``marker``.

    Examples
    --------
    >>> from ftws import compute
    >>> ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-180, 180)])  # WF is empty
    >>> ax = plot_workspace(ws, layers=("WF",))
    >>> ax.get_xlabel(), ax.get_legend().get_texts()[0].get_text()
    ('x (link-length units)', 'WF (failure-tolerant): empty')
    >>> plot_workspace(ws, layers=("W4",))
    Traceback (most recent call last):
    ...
    ValueError: layers: unknown region 'W4'; valid regions are W0, W1, W2, W3, WF
    """
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, PathPatch

    names = _check_layers(layers)
    q = _check_arm_q(arm_q, ws.robot)
    point = _check_marker(marker)
    if ax is None:
        ax = Figure(figsize=_FIGSIZE).add_subplot()

    handles: list[Patch | Line2D] = []
    for name in names:
        style = REGION_STYLE[name]
        color = str(style["color"])
        edge = str(style["edge_color"])
        alpha = float(style["fill_alpha"])
        width = float(style["linewidth"])
        is_wf = name == "WF"
        path = _polygon_path(ws.geometry(name))
        if path is not None:
            ax.add_patch(
                PathPatch(
                    path,
                    facecolor=color,
                    alpha=alpha,
                    edgecolor="none",
                    zorder=_Z_WF_FILL if is_wf else _Z_FILL,
                )
            )
        for line in ws.boundary_polylines(name):
            ax.plot(
                line[:, 0],
                line[:, 1],
                color=edge,
                linewidth=width,
                solid_capstyle="round",
                zorder=_Z_WF_EDGE if is_wf else _Z_EDGE,
            )
        if show_candidates:
            for line in ws.candidate_polylines(name):
                ax.plot(
                    line[:, 0],
                    line[:, 1],
                    color=color,
                    linewidth=0.6,
                    linestyle=(0, (3, 2)),
                    alpha=0.8,
                    zorder=_Z_EDGE,
                )
        handles.append(
            Patch(
                facecolor=(*_rgb(color), alpha),
                edgecolor=edge,
                linewidth=width,
                label=_area_label(ws, name),
            )
        )
    if show_candidates and names:
        handles.append(
            Line2D(
                [],
                [],
                color=_CANDIDATE_COLOR,
                linewidth=0.8,
                linestyle=(0, (3, 2)),
                label="candidate curves",
            )
        )

    # The arm: thick links, joints as open circles, the base as a filled triangle.
    joints = joint_positions(ws.robot.links, q)
    ax.plot(
        joints[:, 0],
        joints[:, 1],
        color=_ARM_COLOR,
        linewidth=3.5,
        solid_capstyle="round",
        zorder=_Z_ARM,
    )
    ax.plot(
        joints[1:, 0],
        joints[1:, 1],
        linestyle="none",
        marker="o",
        markersize=6,
        markerfacecolor="white",
        markeredgecolor=_ARM_COLOR,
        markeredgewidth=1.5,
        zorder=_Z_ARM,
    )
    ax.plot(
        [0.0],
        [0.0],
        linestyle="none",
        marker="^",
        markersize=11,
        color=_ARM_COLOR,
        zorder=_Z_ARM,
    )
    q_deg = ", ".join(f"{v:.0f}°" for v in np.degrees(q))
    handles.append(
        Line2D(
            [],
            [],
            color=_ARM_COLOR,
            linewidth=3.0,
            marker="o",
            markerfacecolor="white",
            label=f"arm, q = [{q_deg}]",
        )
    )
    handles.append(
        Line2D([], [], linestyle="none", marker="^", markersize=9, color=_ARM_COLOR, label="base")
    )
    if point is not None:
        ax.plot(
            [point[0]],
            [point[1]],
            linestyle="none",
            marker="X",
            markersize=10,
            markerfacecolor=_MARKER_COLOR,
            markeredgecolor="white",
            zorder=_Z_MARKER,
        )
        handles.append(
            Line2D(
                [],
                [],
                linestyle="none",
                marker="X",
                markersize=9,
                markerfacecolor=_MARKER_COLOR,
                markeredgecolor="white",
                label=f"point ({point[0]:.3g}, {point[1]:.3g})",
            )
        )

    limit = ws.reach * (1.0 + _MARGIN)
    ax.set_xlim(-limit, limit)
    ax.set_ylim(-limit, limit)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x (link-length units)", fontsize=11)
    ax.set_ylabel("y (link-length units)", fontsize=11)
    ax.tick_params(labelsize=10)
    ax.grid(True, color="#DDDDDD", linewidth=0.6, zorder=0)
    ax.set_axisbelow(True)
    ax.set_title(title_from_robot(ws.robot) if title is None else title, fontsize=11)
    _legend(ax, handles)
    return ax


def _legend(ax: Axes, handles: Sequence[Artist]) -> None:
    """The legend of the figures, outside the axes on the right."""
    ax.legend(
        handles=handles,
        loc="upper left",
        bbox_to_anchor=(1.02, 1.0),
        borderaxespad=0.0,
        frameon=False,
        fontsize=10,
        title="area (link-length units²)",
        title_fontsize=10,
        alignment="left",
    )


def _rgb(color: str) -> tuple[float, float, float]:
    """``"#RRGGBB"`` as floats in [0, 1] (no matplotlib needed)."""
    value = color.lstrip("#")
    r, g, b = (int(value[k : k + 2], 16) / 255.0 for k in (0, 2, 4))
    return r, g, b


def figure_bytes(ws: Workspace, fmt: str = "png", **plot_kwargs: object) -> bytes:
    """Render :func:`plot_workspace` to PNG (200 dpi) or SVG bytes.

    Parameters
    ----------
    ws : Workspace
    fmt : {"png", "svg"}
        Output format.
    **plot_kwargs
        Passed on to :func:`plot_workspace` (``layers``, ``show_candidates``,
        ``arm_q``, ``title``, ``marker``).

    Returns
    -------
    bytes

    Raises
    ------
    ValueError
        For a format other than ``"png"`` or ``"svg"``, or bad ``plot_kwargs``.

    Examples
    --------
    >>> from ftws import compute
    >>> ws = compute((1, 2, 1), [(0, 0), (0, 0), (0, 0)])  # W0 is a single point
    >>> figure_bytes(ws, "png")[1:4]
    b'PNG'
    >>> figure_bytes(ws, "pdf")
    Traceback (most recent call last):
    ...
    ValueError: fmt must be one of 'png', 'svg', got 'pdf'
    """
    if fmt not in FIGURE_FORMATS:
        valid = ", ".join(repr(f) for f in FIGURE_FORMATS)
        raise ValueError(f"fmt must be one of {valid}, got {fmt!r}")
    from matplotlib.figure import Figure

    fig = Figure(figsize=_FIGSIZE)
    ax = fig.add_subplot()
    plot_workspace(ws, ax, **plot_kwargs)  # type: ignore[arg-type]  # checked by plot_workspace
    return _render(fig, fmt)


def _render(fig: MplFigure, fmt: str) -> bytes:
    buffer = io.BytesIO()
    # Leave the creation date (SVG) and the software tag (PNG) out of the metadata.
    metadata = {"Date": None} if fmt == "svg" else {"Software": None}
    fig.savefig(buffer, format=fmt, dpi=_DPI, bbox_inches="tight", metadata=metadata)
    return buffer.getvalue()


def save_figure(ws: Workspace, path: str | Path, **plot_kwargs: object) -> Path:
    """Write :func:`plot_workspace` to a ``.png`` or ``.svg`` file, chosen by the suffix.

    Parameters
    ----------
    ws : Workspace
    path : str or Path
        Destination file; its suffix (``.png`` or ``.svg``, any case) picks the format.
    **plot_kwargs
        Passed on to :func:`plot_workspace`.

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    ValueError
        For any other suffix.

    Examples
    --------
    >>> from ftws import compute
    >>> ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> save_figure(ws, "workspace.jpg")
    Traceback (most recent call last):
    ...
    ValueError: path must end in .png or .svg, got 'workspace.jpg'
    """
    target = Path(path)
    fmt = target.suffix.lower().lstrip(".")
    if fmt not in FIGURE_FORMATS:
        suffixes = " or ".join(f".{f}" for f in FIGURE_FORMATS)
        raise ValueError(f"path must end in {suffixes}, got {str(path)!r}")
    target.write_bytes(figure_bytes(ws, fmt, **plot_kwargs))
    return target


# -- tasks -----------------------------------------------------------------------
def _task_lines(geometry: shapely.Geometry) -> list[npt.NDArray[np.float64]]:
    return [np.asarray(g.coords) for g in shapely.get_parts(geometry) if not g.is_empty]


def plot_task(report: TaskReport, ax: Axes) -> Axes:
    """Draw a checked task over axes that show its workspace (:func:`plot_workspace`).

    What lies in WF is drawn in :data:`~ftws.palette.TASK_COLORS` ``"inside"``
    (black), what lies outside WF in ``"outside"`` (red): points, the
    stretches of a path, the parts of an area. For a path, the point where
    the arm stops following it after each failing lock interval
    (:class:`~ftws.taskpaths.PathBreak`) is marked with a cross. The legend
    gains the task's entries.

    Parameters
    ----------
    report : TaskReport
        ``ws.check_task(task)`` of the workspace the axes show.
    ax : matplotlib Axes

    Returns
    -------
    matplotlib Axes

    Examples
    --------
    >>> from ftws import Task, compute
    >>> ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> ax = plot_task(ws.check_task(Task(points=[(0.0, 2.1), (3.7, 1.3)])), plot_workspace(ws))
    >>> [t.get_text() for t in ax.get_legend().get_texts()][-2:]
    ['task: 1 point in WF', 'task: 1 point outside WF']
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, PathPatch
    from matplotlib.patheffects import withStroke

    halo = [withStroke(linewidth=4.5, foreground="white")]  # visible on WF's dark edge too
    task = report.task
    inside, outside, broken = (TASK_COLORS[k] for k in ("inside", "outside", "break"))
    out_part = report.outside_parts["WF"]
    legend = ax.get_legend()
    handles: list[Artist] = [] if legend is None else [h for h in legend.legend_handles if h]
    if task.kind == "points":
        bad = np.zeros(len(task.xy), dtype=bool)
        bad[list(report.outside_indices["WF"])] = True
        for mask, color, where in ((~bad, inside, "in"), (bad, outside, "outside")):
            if not mask.any():
                continue
            ax.plot(
                *task.xy[mask].T,
                linestyle="none",
                marker="o",
                markersize=5,
                markerfacecolor=color,
                markeredgecolor="white",
                markeredgewidth=0.6,
                zorder=_Z_TASK_OUT if color == outside else _Z_TASK,
            )
            count = int(mask.sum())
            handles.append(
                Line2D(
                    [],
                    [],
                    linestyle="none",
                    marker="o",
                    markersize=6,
                    markerfacecolor=color,
                    markeredgecolor="white",
                    label=f"task: {count} point{'s' * (count != 1)} {where} WF",
                )
            )
    elif task.kind == "path":
        ax.plot(
            *task.xy.T,
            color=inside,
            linewidth=2.0,
            solid_capstyle="round",
            zorder=_Z_TASK,
            path_effects=halo,
        )
        handles.append(Line2D([], [], color=inside, linewidth=2.0, label="task path"))
        for line in _task_lines(out_part):
            ax.plot(
                *line.T, color=outside, linewidth=3.0, solid_capstyle="round", zorder=_Z_TASK_OUT
            )
        if not out_part.is_empty:
            handles.append(
                Line2D(
                    [],
                    [],
                    color=outside,
                    linewidth=3.0,
                    label=f"outside WF, length {out_part.length:.3g}",
                )
            )
        breaks = [b for v in report.after_failure for b in v.breaks]
        for b in breaks:
            ax.plot(
                [b.point[0]],
                [b.point[1]],
                linestyle="none",
                marker="X",
                markersize=11,
                markerfacecolor=broken,
                markeredgecolor="white",
                zorder=_Z_TASK_BREAK,
            )
        for v in report.after_failure:
            if v.breaks:
                spans = ", ".join(
                    "({:.0f}, {:.0f})°".format(*np.degrees(b.lock_range)) for b in v.breaks
                )
                handles.append(
                    Line2D(
                        [],
                        [],
                        linestyle="none",
                        marker="X",
                        markersize=9,
                        markerfacecolor=broken,
                        markeredgecolor="white",
                        label=f"breaks after joint {v.joint} locks in {spans}",
                    )
                )
    else:
        path = _polygon_path(task.geometry)
        if path is not None:
            ax.add_patch(
                PathPatch(
                    path,
                    facecolor=(*_rgb(inside), 0.12),
                    edgecolor=inside,
                    linewidth=1.6,
                    zorder=_Z_TASK,
                )
            )
        handles.append(
            Patch(
                facecolor=(*_rgb(inside), 0.12), edgecolor=inside, linewidth=1.6, label="task area"
            )
        )
        out_path = _polygon_path(out_part)
        if out_path is not None:
            ax.add_patch(
                PathPatch(
                    out_path,
                    facecolor=(*_rgb(outside), 0.55),
                    edgecolor=outside,
                    linewidth=1.0,
                    zorder=_Z_TASK_OUT,
                )
            )
            handles.append(
                Patch(
                    facecolor=(*_rgb(outside), 0.55),
                    edgecolor=outside,
                    label=f"outside WF, area {out_part.area:.3g}",
                )
            )
    _legend(ax, handles)
    return ax


def task_figure_bytes(ws: Workspace, report: TaskReport, fmt: str = "png") -> bytes:
    """Render the regions with a checked task over them (:func:`plot_task`) as PNG or SVG bytes.

    Examples
    --------
    >>> from ftws import Task, compute
    >>> ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> task_figure_bytes(ws, ws.check_task(Task(path=[(0.0, 2.1), (0.3, 2.4)])))[1:4]
    b'PNG'
    """
    if fmt not in FIGURE_FORMATS:
        valid = ", ".join(repr(f) for f in FIGURE_FORMATS)
        raise ValueError(f"fmt must be one of {valid}, got {fmt!r}")
    from matplotlib.figure import Figure

    fig = Figure(figsize=_FIGSIZE)
    ax = fig.add_subplot()
    plot_workspace(ws, ax)
    plot_task(report, ax)
    return _render(fig, fmt)
