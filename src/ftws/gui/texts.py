"""Every text the GUI writes into its markdown and HTML widgets.

Plain functions of plain values, so each text is tested without a browser and
a change of wording has one place: the main panel's, the tolerance map's, the
design studies' and the atlas's. The inspector's verdict lines and per-joint
projection bars (HTML) are :mod:`ftws.gui.inspector_texts`, the Task folder's
texts :mod:`ftws.gui.task_texts`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..names import (
    FAILURE_TOLERANT,
    JOINTS,
    POST_FAILURE,
    PRE_FAILURE,
    REGION_NAMES,
)
from ..workspace import Workspace
from .parameters import parameter, parameter_value
from .style import (
    CANDIDATES_LAYER,
    LAYER_NAMES,
    layer_styles,
)
from .tolerance_map import probability_error

if TYPE_CHECKING:
    from ..atlas import Atlas, AtlasCell
    from ..design import OptimizeResult
    from .atlas import LoadedAtlas
    from .design import Design
    from .studies import AreaCurve
    from .tolerance_map import PointSurvival, ToleranceLayer

__all__ = [
    "atlas_cell_rejected",
    "atlas_cell_loaded",
    "atlas_cell",
    "atlas_load_failed",
    "atlas_loaded",
    "ATLAS_PROMPT",
    "tolerance_readout",
    "tolerance_legend",
    "survival_markdown",
    "geojson_failed",
    "TOLERANCE_OFF",
    "CANCELLING",
    "CUBE_LEGEND",
    "FOLLOW",
    "HANDLE_UNREACHABLE",
    "INSPECTOR_PROMPT",
    "NOTHING_TO_EXPORT",
    "NO_JOINT",
    "NO_WHAT_IF",
    "OPTIMISE_OBJECTIVES",
    "OPTIMISE_STARTING",
    "POINT_PROMPT",
    "READOUT_PENDING",
    "STARTING",
    "STUDIES_PROMPT",
    "curve_summary",
    "inspect_failed",
    "invalid_design",
    "job_failed",
    "joint_from_label",
    "joint_label",
    "joint_options",
    "legend_markdown",
    "limits_text",
    "load_failed",
    "loaded_note",
    "membership_markdown",
    "optimise_ended",
    "optimise_invalid",
    "optimise_progress",
    "optimum_applied",
    "optimum_summary",
    "plot_title",
    "point_heading",
    "preset_note",
    "readout_markdown",
    "ready_status",
    "status_markdown",
    "sweep_ended",
    "sweep_started",
    "verdict_heading",
]

# -- the main panel ------------------------------------------------------------------

#: The status line before the first frame.
STARTING = "starting…"
#: The readout before the first frame.
READOUT_PENDING = "…"
#: Under the readout before a click.
POINT_PROMPT = "Click the plane to test a point."
#: The status line when Export is pressed before the first frame.
NOTHING_TO_EXPORT = "Nothing to export yet."


def status_markdown(text: str) -> str:
    """The status line showing ``text``.

    Examples
    --------
    >>> status_markdown("✓ Ready.")
    '**Status:** ✓ Ready.'
    """
    return f"**Status:** {text}"


def ready_status(note: str, compute_s: float, latency: tuple[float, float, int]) -> str:
    """The status after a frame: its note (or "Ready") and its timings.

    Parameters
    ----------
    note : str
        What the request said (e.g. what was clamped), or ``""``.
    compute_s : float
        Seconds the frame took to compute.
    latency : (median, p95, count)
        Update latency so far, in seconds (from ``LatestWorker.latency_summary``).

    Examples
    --------
    >>> ready_status("", 0.012, (0.02, 0.05, 3)).splitlines()[1]
    '<small>computed in 12 ms; update latency median 20 ms, p95 50 ms over 3</small>'
    >>> ready_status("Preset Fig. 1 loaded.", 0.012, (0.0, 0.0, 0)).splitlines()[0].rstrip()
    'ℹ Preset Fig. 1 loaded.'
    """
    median, p95, count = latency
    timing = f"computed in {1e3 * compute_s:.0f} ms"
    if count:
        timing += (
            f"; update latency median {1e3 * median:.0f} ms, p95 {1e3 * p95:.0f} ms over {count}"
        )
    head = f"ℹ {note}" if note else "✓ Ready."
    return f"{head}  \n<small>{timing}</small>"


def invalid_design(message: str) -> str:
    """The status for a design the engine rejected.

    Examples
    --------
    >>> invalid_design("l2 must be positive")
    '⚠ **Invalid design:** l2 must be positive'
    """
    return f"⚠ **Invalid design:** {message}"


def load_failed(filename: str, error: object) -> str:
    """The status for a design file that could not be read.

    Examples
    --------
    >>> load_failed("x.json", "design file is not valid JSON")
    '⚠ **Could not load x.json:** design file is not valid JSON'
    """
    return f"⚠ **Could not load {filename}:** {error}"


def loaded_note(filename: str, note: str) -> str:
    """The status note for a loaded design file, with what was clamped.

    Examples
    --------
    >>> loaded_note("x.json", "")
    'Loaded x.json.'
    """
    return f"Loaded {filename}. {note}".strip()


def preset_note(name: str) -> str:
    """The status note for a preset button.

    Examples
    --------
    >>> preset_note("Fig. 1")
    'Preset Fig. 1 loaded.'
    """
    return f"Preset {name} loaded."


def _swatch(color: str) -> str:
    return f'<span style="color:{color};font-size:1.25em">■</span>'


_DESCRIPTIONS: dict[str, str] = {
    PRE_FAILURE: "pre-failure workspace",
    **{name: f"post-failure, joint {j} locked" for name, j in zip(POST_FAILURE, JOINTS)},
    FAILURE_TOLERANT: "failure-tolerant workspace",
    CANDIDATES_LAYER: "candidate boundary arcs",
}


def legend_markdown(colors: Mapping[str, str] | None = None) -> str:
    """Write the layer legend: a coloured swatch and a description per layer.

    Parameters
    ----------
    colors : mapping of str to str, optional
        ``"#RRGGBB"`` per name of :data:`~ftws.gui.style.LAYER_NAMES`; by
        default from :func:`~ftws.gui.style.layer_styles`.

    Examples
    --------
    >>> print(legend_markdown(dict.fromkeys(LAYER_NAMES, "#000000")).splitlines()[0].rstrip())
    <span style="color:#000000;font-size:1.25em">■</span> **W0** pre-failure workspace
    """
    if colors is None:
        colors = {name: style.color for name, style in layer_styles().items()}
    rows = [f"{_swatch(colors[name])} **{name}** {_DESCRIPTIONS[name]}" for name in LAYER_NAMES]
    rows.append("Grid: 1 link-length unit per square (fine lines every 0.5); base at the origin.")
    return "  \n".join(rows)


def readout_markdown(ws: Workspace) -> str:
    """Areas and pieces of every region, WF as a share of W0, and split/empty warnings.

    Examples
    --------
    >>> from ftws import compute
    >>> text = readout_markdown(compute((1, 2, 1), [(-11, 11), (-100, 100), (-90, 90)]))
    >>> "split into 2 pieces" in text
    True
    """
    lines = ["| region | area | pieces |", "|:--|--:|--:|"]
    for name in REGION_NAMES:
        lines.append(f"| {name} | {ws.area(name):.3f} | {ws.components(name)} |")
    w0 = ws.area(PRE_FAILURE)
    share = 100.0 * ws.area(FAILURE_TOLERANT) / w0 if w0 > 0 else 0.0
    lines.append("")
    lines.append(f"**WF = {share:.1f} % of W0** (areas in length units²)")
    pieces = ws.components(FAILURE_TOLERANT)
    lines.append("")
    if pieces == 0:
        lines.append(
            "⚠ **WF is empty**: no point stays reachable after every failure in the failure set."
        )
    elif pieces > 1:
        lines.append(
            f"⚠ **WF is split into {pieces} pieces**: if the arm fails in one piece, the path "
            "to another cannot be planned a priori."
        )
    else:
        lines.append("✓ WF is one connected piece.")
    return "\n".join(lines)


def point_heading(xy: Sequence[float]) -> str:
    """The bold heading naming a clicked point.

    Examples
    --------
    >>> point_heading((1, -0.5))
    '**Point (1.000, -0.500)**'
    """
    return f"**Point ({float(xy[0]):.3f}, {float(xy[1]):.3f})**"


def membership_markdown(ws: Workspace, xy: Sequence[float]) -> str:
    """Whether the point ``xy`` lies in each region (exact, via ``ws.contains``).

    Examples
    --------
    >>> from ftws import compute
    >>> ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> membership_markdown(ws, (0.0, 0.0)).splitlines()[0]
    '**Point (0.000, 0.000)**  '
    """
    point = np.asarray([[float(xy[0]), float(xy[1])]])
    marks = []
    for name in REGION_NAMES:
        inside = bool(ws.contains(name, point)[0])
        marks.append(f"{name}: {'✓ in' if inside else '✗ out'}")
    return point_heading(point[0]) + "  \n" + " · ".join(marks)


# -- design studies ------------------------------------------------------------------

#: The "Plot against" entry that makes the plot follow the slider being dragged.
FOLLOW = "the slider you drag"
#: Under the plot before the first frame.
STUDIES_PROMPT = "Drag a slider to plot WF's area against it."
#: The job line while the optimiser process starts.
OPTIMISE_STARTING = "Optimising: starting the search process…"
#: The job line after Cancel.
CANCELLING = "Cancelling…"
#: The Optimise objective dropdown: its entries and the objective each names.
OPTIMISE_OBJECTIVES: dict[str, str] = {
    "WF area": "WF",
    "Expected area after a failure (p of the tolerance map)": "expected",
}
#: Changes of WF's number of pieces the curve's summary lists.
_MAX_TRANSITIONS = 4


def _pieces(n: int) -> str:
    return f"{n} piece{'s' * (n != 1)}"


def plot_title(vary: str) -> str:
    """The plot's title.

    Examples
    --------
    >>> plot_title("A3")
    'WF area against A3'
    """
    return f"WF area against {vary}"


def curve_summary(curve: AreaCurve, design: Design, area: float, pieces: int) -> str:
    """One markdown paragraph telling the curve's story: now, peak, where WF splits.

    The changes of WF's number of pieces are listed in increasing parameter order.

    Examples
    --------
    >>> from ftws.gui.design import Design
    >>> from ftws.gui.parameters import with_parameter
    >>> from ftws.gui.studies import AreaCurve
    >>> curve = AreaCurve()
    >>> d = Design.from_values([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> for a, area, n in ((150, 1.79, 1), (100, 5.29, 1), (90, 4.9, 2)):
    ...     _ = curve.observe(with_parameter(d, "A3", a), area, n)
    >>> for line in curve_summary(curve, with_parameter(d, "A3", 90), 4.9, 2).splitlines():
    ...     print(line.strip())
    **A3 = 90.0°**: WF 4.9000 in 2 pieces
    Peak so far 5.2900 at 100.0° (1 piece) · 2 → 1 pieces between 90.0° and 100.0°
    """
    unit = "" if parameter(curve.vary).kind == "L" else "°"
    value = parameter_value(design, curve.vary)
    name = curve.vary.replace(".lo", " lo").replace(".hi", " hi")
    head = f"**{name} = {value:.1f}{unit}**: WF {area:.4f} in {_pieces(pieces)}"
    x, areas, counts = curve.arrays()
    if len(x) < 2:
        return head + "  \nDrag the slider, or press Sweep, to draw the curve."
    best = int(np.argmax(areas))
    parts = [f"Peak so far {areas[best]:.4f} at {x[best]:.1f}{unit} ({_pieces(int(counts[best]))})"]
    changes = np.flatnonzero(counts[1:] != counts[:-1])
    for i in changes[:_MAX_TRANSITIONS]:
        a, b = int(counts[i]), int(counts[i + 1])
        parts.append(f"{a} → {b} pieces between {x[i]:.1f}{unit} and {x[i + 1]:.1f}{unit}")
    if len(changes) > _MAX_TRANSITIONS:
        parts.append(f"{len(changes) - _MAX_TRANSITIONS} more changes")
    return head + "  \n" + " · ".join(parts)


def sweep_started(vary: str, values: Sequence[float]) -> str:
    """The job line when a sweep starts.

    Examples
    --------
    >>> sweep_started("A3", [0.0, 90.0, 180.0])
    'Sweeping A3 over 0 … 180…'
    """
    return f"Sweeping {vary} over {values[0]:g} … {values[-1]:g}…"


def sweep_ended(cancelled: bool, points: int) -> str:
    """The job line when a sweep ends.

    Examples
    --------
    >>> sweep_ended(False, 73)
    'Sweep done: 73 points.'
    """
    return f"Sweep {'cancelled' if cancelled else 'done'}: {points} points."


def job_failed(message: str) -> str:
    """The job line when a sweep or the optimiser failed.

    Examples
    --------
    >>> job_failed("sweep A3.lo = 160: lo must be <= hi")
    '⚠ **sweep A3.lo = 160: lo must be <= hi**'
    """
    return f"⚠ **{message}**"


def optimise_invalid(error: object) -> str:
    """The job line for Optimise options the search rejects before it starts.

    Examples
    --------
    >>> optimise_invalid("fixed: unknown joint 4")
    '⚠ **Optimise:** fixed: unknown joint 4'
    """
    return f"⚠ **Optimise:** {error}"


def _objective_name(objective: str) -> str:
    return "expected area" if objective == "expected" else objective


def optimise_progress(fraction: float, best: float, elapsed_s: float, objective: str = "WF") -> str:
    """The job line while the optimiser runs (``best``: the objective's best score so far).

    Examples
    --------
    >>> optimise_progress(0.5, 3.14159, 12.3)
    'Optimising: 50 % · best WF so far 3.1416 · 12 s'
    >>> optimise_progress(0.5, 3.14159, 12.3, "expected")
    'Optimising: 50 % · best expected area so far 3.1416 · 12 s'
    """
    name = _objective_name(objective)
    return f"Optimising: {100 * fraction:.0f} % · best {name} so far {best:.4f} · {elapsed_s:.0f} s"


def limits_text(artificial: Sequence[Sequence[float]]) -> str:
    """Artificial limits in degrees as the panels write them.

    Examples
    --------
    >>> limits_text([(-11, 11), (-100, 100), (-150, 150)])
    'A1 = [-11.00, 11.00]°, A2 = [-100.00, 100.00]°, A3 = [-150.00, 150.00]°'
    """
    return ", ".join(f"A{j} = [{lo:.2f}, {hi:.2f}]°" for j, (lo, hi) in zip(JOINTS, artificial))


def optimum_summary(result: OptimizeResult, start_links: Sequence[float]) -> str:
    """What the optimiser found: WF's area and pieces, the limits, and the links if they moved.

    Parameters
    ----------
    result : OptimizeResult
    start_links : sequence of float
        The links the search started from; new ones are listed.
    """
    limits = limits_text(result.artificial)
    head = f"WF {result.area:.4f} in {_pieces(result.components)} with {limits}"
    if result.objective != "WF":
        head = f"{_objective_name(result.objective)} {result.score:.4f}, {head}"
    if tuple(result.links) != tuple(start_links):
        head += ", L = " + ", ".join(f"{v:.3f}" for v in result.links)
    return head


def optimise_ended(result: OptimizeResult, summary: str, note: str = "") -> str:
    """The job line when the optimiser ends: cancelled, failed, or its optimum.

    Parameters
    ----------
    result : OptimizeResult
    summary : str
        From :func:`optimum_summary`.
    note : str
        What was clamped when the optimum was applied.
    """
    done = f"{result.evaluations} designs in {result.seconds:.1f} s"
    if result.stopped:
        return f"Cancelled after {done}. Best so far: {summary}. Sliders unchanged."
    if not result.success:
        return f"No design with WF in one piece was found ({done})."
    return f"Optimum ({done}): {summary}. {note}".strip()


def optimum_applied(summary: str) -> str:
    """The status note when the sliders move to the optimum.

    Examples
    --------
    >>> optimum_applied("WF 5.2900 in 1 piece")
    'Optimum applied: WF 5.2900 in 1 piece.'
    """
    return f"Optimum applied: {summary}."


# -- the tolerance map ------------------------------------------------------------------

#: The map readout while the map is switched off.
TOLERANCE_OFF = ""


def _survived(k: int, n: int) -> str:
    if n == 0:
        return "no joint may fail"
    return f"survives {k} of {n} failure{'s' * (n != 1)}"


def tolerance_legend(colors: Sequence[str]) -> str:
    """The tolerance map's legend: a swatch per number of failures survived, most first.

    Parameters
    ----------
    colors : sequence of str
        ``"#RRGGBB"`` for 0, 1, ... ``|F|`` failures survived
        (:func:`ftws.palette.tolerance_colors`).

    Examples
    --------
    >>> print(tolerance_legend(["#000000", "#ffffff"]).splitlines()[0].rstrip())
    <span style="color:#ffffff;font-size:1.25em">■</span> survives 1 of 1 failure (WF)
    """
    n = len(colors) - 1
    rows = []
    for k in range(n, -1, -1):
        note = " (WF)" if k == n else " (lost after any failure)" if k == 0 else ""
        rows.append(f"{_swatch(colors[k])} {_survived(k, n)}{note}")
    rows.append("Cells of W0 by the failures of F their points survive; edges between cells.")
    return "  \n".join(rows)


def _joints(joints: Sequence[int] | frozenset[int]) -> str:
    return "{" + ", ".join(str(j) for j in sorted(joints)) + "}"


def tolerance_readout(layer: ToleranceLayer, failure_probability: Sequence[float]) -> str:
    """The tolerance map's table (per non-empty cell: survived set, area, pieces), expected area.

    Parameters
    ----------
    layer : ToleranceLayer
    failure_probability : sequence of 3 float
        As typed; bad values give the core's message instead of the expected area.

    Examples
    --------
    >>> from ftws import compute
    >>> from ftws.gui.tolerance_map import tolerance_layer
    >>> layer = tolerance_layer(compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)]))
    >>> text = tolerance_readout(layer, (0.1, 0.1, 0.1))
    >>> text.splitlines()[2].split("|")[2:4]
    [' {1, 2, 3} ', ' 1.788 ']
    >>> tolerance_readout(layer, (0.1, -1, 0.1)).splitlines()[-1]
    '⚠ **Expected area:** failure_probability[1] (joint 2) must be >= 0, got -1.0'
    """
    tm = layer.tolerance_map
    n = len(tm.failures)
    lines = ["| | survives | area | pieces |", "|:--|:--|--:|--:|"]
    for cell in tm.ordered_cells():
        if cell.area <= 0.0 and cell.geometry.is_empty:
            continue
        swatch = _swatch(layer.colors[len(cell.survives)])
        lines.append(f"| {swatch} | {_joints(cell.survives)} | {cell.area:.3f} | {cell.pieces} |")
    lines.append("")
    error = probability_error(tm.failures, failure_probability)
    if error:
        lines.append(f"⚠ **Expected area:** {error}")
        return "\n".join(lines)
    p = ", ".join(f"{float(v):g}" for v in failure_probability)
    expected = tm.expected_area(failure_probability)
    share = 100.0 * expected / tm.total_area if tm.total_area > 0 else 0.0
    lines.append(
        f"**Expected area after one failure: {expected:.3f}** ({share:.1f} % of W0; "
        f"p = {p}, {n} joint{'s' * (n != 1)} in F)"
    )
    return "\n".join(lines)


def survival_markdown(survival: PointSurvival) -> str:
    """The readout's line on a clicked point's surviving set and survival probability.

    Examples
    --------
    >>> from ftws.gui.tolerance_map import PointSurvival
    >>> survival_markdown(PointSurvival(True, frozenset({1, 3}), 3, 0.6667))
    'Survives the failure of joints {1, 3} (2 of 3) · survival probability 0.667'
    >>> survival_markdown(PointSurvival(False, frozenset(), 3, 0.0))
    'Not in W0: unreachable before any failure · survival probability 0'
    """
    if not survival.in_w0:
        head = "Not in W0: unreachable before any failure"
    elif not survival.survives:
        head = f"Survives no failure of F (0 of {survival.n_failures})"
    else:
        k, n = len(survival.survives), survival.n_failures
        head = f"Survives the failure of joints {_joints(survival.survives)} ({k} of {n})"
    if survival.probability is None:
        return f"{head} · survival probability: ⚠ {survival.error}"
    return f"{head} · survival probability {survival.probability:.3g}"


def geojson_failed(error: object) -> str:
    """The status when the GeoJSON export cannot be written.

    Examples
    --------
    >>> geojson_failed("failures is empty")
    '⚠ **GeoJSON not exported:** failures is empty'
    """
    return f"⚠ **GeoJSON not exported:** {error}"


# -- the design atlas (in Design studies) ------------------------------------------------

#: The atlas folder before a file is loaded.
ATLAS_PROMPT = (
    "Load an atlas file (`ftws atlas --out FILE`, or `ftws.atlas(..., out=FILE)`) to see "
    "its heat map; choose a cell by its ratios to load its design."
)


def _ratios(cell: AtlasCell) -> str:
    return f"l2/l1 = {cell.l2_ratio:.4g}, l3/l1 = {cell.l3_ratio:.4g}"


def _atlas_score(atlas: Atlas, cell: AtlasCell) -> str:
    """A cell's score in words: ``WF 3.5000``, or ``expected area 4.1000 (WF 3.5000)``."""
    if atlas.objective == "WF":
        return f"WF {cell.area:.4f}"
    return f"{atlas.score_label} {cell.score:.4f} (WF {cell.area:.4f})"


def atlas_loaded(loaded: LoadedAtlas) -> str:
    """What an atlas file holds: its grid, objective, the cells done and failed, its best cell.

    The objective is named when it is not WF's area (with its failure
    probabilities), and the best cell's score is the objective's.

    Examples
    --------
    >>> from ftws import Atlas
    >>> from ftws.gui.atlas import LoadedAtlas
    >>> a = Atlas.from_json('{"ftws_atlas": 1, "total_length": 3, "l2_ratio": [1, 2, 2],'
    ...     ' "l3_ratio": [1, 1, 1], "cells": []}')
    >>> atlas_loaded(LoadedAtlas(a, "a.jsonl"))
    '**a.jsonl**: 2 × 1 cells (0 finished, 0 failed), l1 + l2 + l3 = 3, F = {1, 2, 3}; no successful cell yet.'
    """  # noqa: E501
    atlas = loaded.atlas
    n2, n3 = atlas.shape
    head = (
        f"**{loaded.name}**: {n2} × {n3} cells ({len(atlas.cells)} finished, "
        f"{len(atlas.failed)} failed), l1 + l2 + l3 = {atlas.total_length:g}, "
        f"F = {{{', '.join(map(str, atlas.failures))}}}"
    )
    if atlas.failure_probability is not None:
        p = ", ".join(f"{v:g}" for v in atlas.failure_probability)
        head += f", objective: {atlas.score_label} with p = ({p})"
    best = atlas.best()
    tail = (
        "no successful cell yet."
        if best is None
        else f"best {_atlas_score(atlas, best)} at {_ratios(best)}."
    )
    text = f"{head}; {tail}"
    return f"{text}  \n⚠ {loaded.note}" if loaded.note else text


def atlas_load_failed(error: object) -> str:
    """The atlas folder's text when a file could not be read (the message names the file).

    Examples
    --------
    >>> atlas_load_failed("a.json: not an ftws atlas")
    '⚠ **Could not load the atlas:** a.json: not an ftws atlas'
    """
    return f"⚠ **Could not load the atlas:** {error}"


def atlas_cell(atlas: Atlas, index: tuple[int, int], cell: AtlasCell | None) -> str:
    """The chosen cell: its ratios, links, best limits, area and search, or why it has no design.

    Examples
    --------
    >>> from ftws import Atlas
    >>> a = Atlas.from_json('{"ftws_atlas": 1, "total_length": 3, "l2_ratio": [1, 2, 2],'
    ...     ' "l3_ratio": [1, 1, 1], "cells": []}')
    >>> atlas_cell(a, (1, 0), None)
    'Cell l2/l1 = 2, l3/l1 = 1 is not computed yet.'
    """
    if cell is None:
        r2, r3 = atlas.l2_values[index[0]], atlas.l3_values[index[1]]
        return f"Cell l2/l1 = {r2:.4g}, l3/l1 = {r3:.4g} is not computed yet."
    if cell.artificial is None:
        return f"⚠ Cell {_ratios(cell)} failed: {cell.error}"
    links = ", ".join(f"{v:.4g}" for v in cell.links)
    search = "success" if cell.success else "no acceptable design found"
    return (
        f"**Cell {_ratios(cell)}**: L = ({links}), {limits_text(cell.artificial)}  \n"
        f"{_atlas_score(atlas, cell)} in {_pieces(cell.pieces)} "
        f"(search: {search}, {cell.evaluations} designs, {cell.seconds:.1f} s)"
    )


def atlas_cell_loaded(cell: AtlasCell, note: str = "") -> str:
    """The status note when a cell's design moves into the sliders.

    Examples
    --------
    >>> from ftws.atlas import AtlasCell
    >>> cell = AtlasCell((0, 0), 1.0, 1.5, (0.86, 0.86, 1.29), ((-9, 9),) * 3, 2.5, 1, True,
    ...                  10, 1.0, 0)
    >>> atlas_cell_loaded(cell)
    'Atlas cell l2/l1 = 1, l3/l1 = 1.5 loaded (its WF area: 2.5000).'
    """
    return f"Atlas cell {_ratios(cell)} loaded (its WF area: {cell.area:.4f}). {note}".strip()


def atlas_cell_rejected(error: object) -> str:
    """The atlas folder's text when a cell's design does not fit the GUI's controls.

    Examples
    --------
    >>> atlas_cell_rejected("physical[2] (joint 3) must satisfy ...")
    '⚠ **Cannot load this cell:** physical[2] (joint 3) must satisfy ...'
    """
    return f"⚠ **Cannot load this cell:** {error}"


# -- the inspector ---------------------------------------------------------------------

#: The verdict before a click.
INSPECTOR_PROMPT = "Click the plane to inspect a point."
#: What the joint-space cube shows.
CUBE_LEGEND = (
    "<small>Cube: joint space (q1, q2, q3) in [-180°, 180°]; "
    "blue box C_A (artificial), grey box C_B (physical); manifolds purple "
    "inside C_A, grey outside; red plane: the what-if lock.</small>"
)
#: The what-if text when the failure set is empty.
NO_WHAT_IF = "No joint of the failure set F may fail."
#: The pose note when the end-effector handle is out of the arm's reach.
HANDLE_UNREACHABLE = (
    "The handle is outside what the arm reaches inside its artificial limits; "
    "the tool stops at the nearest point it can reach from here."
)
#: The failing-joint dropdown's entry when the failure set is empty.
NO_JOINT = "(no joint in F)"
_JOINT_LABELS = {f"Joint {j}": j for j in JOINTS}


def verdict_heading(xy: Sequence[float], verdicts: str | None = None) -> str:
    """The inspector's text: the point, then its verdicts (``None``: still computing).

    Examples
    --------
    >>> verdict_heading((0, 2))
    '**Point (0.000, 2.000)** · computing…'
    """
    if verdicts is None:
        return f"{point_heading(xy)} · computing…"
    return f"{point_heading(xy)}\n\n{verdicts}"


def inspect_failed(message: str) -> str:
    """The inspector's text when the inspection raised.

    Examples
    --------
    >>> inspect_failed("boom")
    '⚠ **Could not inspect the point:** boom'
    """
    return f"⚠ **Could not inspect the point:** {message}"


def joint_label(joint: int | None) -> str:
    """The failing-joint dropdown's entry for ``joint`` (``None``: no joint may fail).

    Examples
    --------
    >>> joint_label(2), joint_label(None)
    ('Joint 2', '(no joint in F)')
    """
    return NO_JOINT if joint is None else f"Joint {joint}"


def joint_options(failures: Sequence[int]) -> tuple[str, ...]:
    """The failing-joint dropdown's entries for a failure set.

    Examples
    --------
    >>> joint_options((2, 3)), joint_options(())
    (('Joint 2', 'Joint 3'), ('(no joint in F)',))
    """
    return tuple(joint_label(j) for j in failures) or (NO_JOINT,)


def joint_from_label(label: str) -> int | None:
    """The joint a dropdown entry names (``None`` for :data:`NO_JOINT`).

    Raises
    ------
    ValueError
        For an entry :func:`joint_label` does not write.

    Examples
    --------
    >>> joint_from_label("Joint 3"), joint_from_label(NO_JOINT)
    (3, None)
    """
    if label == NO_JOINT:
        return None
    if label not in _JOINT_LABELS:
        valid = ", ".join([*_JOINT_LABELS, NO_JOINT])
        raise ValueError(f"joint label must be one of {valid}, got {label!r}")
    return _JOINT_LABELS[label]
