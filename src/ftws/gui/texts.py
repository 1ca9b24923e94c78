"""Every text the GUI writes into its markdown and HTML widgets.

Plain functions of plain values, so each text is tested without a browser and
a change of wording has one place: the main panel's, the design studies', and
the inspector's (its verdict lines and per-joint projection bars, whose inputs
are in radians like every angle inside; only the texts speak degrees).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from .. import validation as check
from ..angles import JointLimits
from ..names import (
    FAILURE_TOLERANT,
    JOINTS,
    N_JOINTS,
    POST_FAILURE,
    PRE_FAILURE,
    REGION_NAMES,
    locked_joint,
)
from ..whatif import format_q_deg
from ..workspace import Verdict, Workspace
from .parameters import parameter, parameter_value
from .style import (
    BAR_COVERED_COLOR,
    BAR_OUTLINE_COLOR,
    BAR_TRACK_COLOR,
    BAR_UNCOVERED_COLOR,
    CANDIDATES_LAYER,
    LAYER_NAMES,
    layer_styles,
)

if TYPE_CHECKING:
    from ..design import OptimizeResult
    from .design import Design
    from .studies import AreaCurve

__all__ = [
    "CANCELLING",
    "CUBE_LEGEND",
    "FOLLOW",
    "HANDLE_UNREACHABLE",
    "INSPECTOR_PROMPT",
    "NOTHING_TO_EXPORT",
    "NO_JOINT",
    "NO_WHAT_IF",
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
    "projection_bars_html",
    "readout_markdown",
    "ready_status",
    "status_markdown",
    "sweep_ended",
    "sweep_started",
    "verdict_heading",
    "verdict_markdown",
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


def optimise_progress(fraction: float, best: float, elapsed_s: float) -> str:
    """The job line while the optimiser runs.

    Examples
    --------
    >>> optimise_progress(0.5, 3.14159, 12.3)
    'Optimising: 50 % · best WF so far 3.1416 · 12 s'
    """
    return f"Optimising: {100 * fraction:.0f} % · best WF so far {best:.4f} · {elapsed_s:.0f} s"


def _limits(artificial: Sequence[Sequence[float]]) -> str:
    return ", ".join(f"A{j} = [{lo:.2f}, {hi:.2f}]°" for j, (lo, hi) in zip(JOINTS, artificial))


def optimum_summary(result: OptimizeResult, start_links: Sequence[float]) -> str:
    """What the optimiser found: WF's area and pieces, the limits, and the links if they moved.

    Parameters
    ----------
    result : OptimizeResult
    start_links : sequence of float
        The links the search started from; new ones are listed.
    """
    head = f"WF {result.area:.4f} in {_pieces(result.components)} with {_limits(result.artificial)}"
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


# -- the inspector's verdicts and projection bars (inputs in radians, texts in degrees) --

#: A sub-interval shorter than this (degrees) left over by :func:`_pieces_deg` is dropped.
_PIECE_MIN_DEG = 1e-9


def _pieces_deg(lo: float, hi: float) -> list[tuple[float, float]]:
    """An interval ``[lo, hi]`` in degrees as sub-intervals of ``[-180, 180]``."""
    if hi - lo >= 360.0:
        return [(-180.0, 180.0)]
    start = (lo + 180.0) % 360.0 - 180.0
    end = start + (hi - lo)
    if end <= 180.0:
        return [(start, end)]
    rest = end - 360.0
    return [(start, 180.0)] + ([(-180.0, rest)] if rest > -180.0 + _PIECE_MIN_DEG else [])


def _rects(intervals: Sequence[tuple[float, float]], attrs: str, kind: str) -> list[str]:
    out = []
    for lo, hi in intervals:
        for a, b in _pieces_deg(lo, hi):
            out.append(
                f'<rect class="{kind}" data-lo="{a:.1f}" data-hi="{b:.1f}" x="{a + 180.0:.3f}" '
                f'y="3" width="{max(b - a, 0.0):.3f}" height="8" {attrs}/>'
            )
    return out


def _check_interval_lists(values: object, name: str) -> list[list[tuple[float, float]]]:
    """Three lists of ``(lo, hi)`` in radians, one per joint, returned in degrees."""
    if isinstance(values, (str, bytes)) or not isinstance(values, Sequence):
        raise ValueError(f"{name} must be {N_JOINTS} lists of (lo, hi), got {values!r}")
    if len(values) != N_JOINTS:
        raise ValueError(f"{name} must have {N_JOINTS} entries (one per joint), got {values!r}")
    out = []
    for k, entry in enumerate(values):
        rows = []
        for pair in entry:
            lo, hi = check.pair(pair, f"{name}[{k}]", unit="radians", error=ValueError)
            rows.append((math.degrees(lo), math.degrees(hi)))
        out.append(rows)
    return out


def projection_bars_html(
    artificial: Sequence[JointLimits | Sequence[float] | None],
    covered: Sequence[Sequence[Sequence[float]]],
    uncovered: Sequence[Sequence[Sequence[float]]],
    failures: Sequence[int],
) -> str:
    """One bar per joint over [-180, 180] degrees: projection, ``A_i`` and lost lock angles.

    Each bar is an inline SVG (no scripts, no external resources): a light
    grey track, the covered projection in green, the artificial range ``A_i``
    outlined in dark and, for failure-prone joints, the uncovered lock angles
    of ``A_i`` in red, with one line of text under it. Inputs are in
    radians; the bars and their text speak degrees.

    Parameters
    ----------
    artificial : sequence of 3 JointLimits or (lo, hi)
        The artificial ranges in radians (a range may cross +-pi; one of
        ``2 pi`` or ``None`` is a full circle).
    covered : sequence of 3 lists of (lo, hi)
        The projections in radians, for example
        :func:`~ftws.gui.cube.covered_intervals` per joint.
    uncovered : sequence of 3 lists of (lo, hi)
        Per joint, the lock angles (radians) of ``A_i`` after which the point
        is lost (``Workspace.explain(point)[f"W{i}"].uncovered_locks``).
        Ignored for joints not in ``failures``.
    failures : sequence of int
        The failure-prone joints.

    Returns
    -------
    str
        An HTML ``<div>``; each bar's element carries ``data-joint="k"`` and
        ``data-uncovered="n"`` (the number of uncovered intervals listed for
        that joint, 0 for a joint not in ``failures``).

    Examples
    --------
    >>> r = math.radians
    >>> html = projection_bars_html(
    ...     [(r(-11), r(11)), (r(-100), r(100)), (r(-150), r(150))],
    ...     [[(-math.pi, math.pi)], [(r(-120), r(120))], [(r(-97.3), r(97.3))]],
    ...     [[], [], [(r(-150), r(-97.3)), (r(97.3), r(150))]],
    ...     (1, 3),
    ... )
    >>> html.count("data-joint="), 'data-joint="3" data-uncovered="2"' in html
    (3, True)
    >>> "q3: A3 uncovered in [-150.0, -97.3]°, [97.3, 150.0]°" in html
    True
    >>> "q2: not failure-prone" in html
    True
    """
    art = [
        (math.degrees(lim.lower), math.degrees(lim.upper))
        for lim in check.joint_limits(artificial, "artificial")
    ]
    covered_deg = _check_interval_lists(covered, "covered")
    uncovered_deg = _check_interval_lists(uncovered, "uncovered")
    fails = check.failure_set(failures)
    bars = []
    for k in range(N_JOINTS):
        joint = k + 1
        a_lo, a_hi = art[k]
        lost = uncovered_deg[k] if joint in fails else []
        a_text = f"A{joint} = [{a_lo:.1f}, {a_hi:.1f}]°"
        if joint not in fails:
            text = f"q{joint}: not failure-prone"
        elif not lost:
            text = f"q{joint}: projection covers {a_text}"
        else:
            spans = ", ".join(f"[{lo:.1f}, {hi:.1f}]°" for lo, hi in lost)
            text = f"q{joint}: A{joint} uncovered in {spans}"
        shapes = [
            f'<rect class="track" x="0" y="3" width="360" height="8" fill="{BAR_TRACK_COLOR}"/>'
        ]
        shapes += _rects(covered_deg[k], f'fill="{BAR_COVERED_COLOR}"', "covered")
        shapes += _rects(lost, f'fill="{BAR_UNCOVERED_COLOR}"', "uncovered")
        shapes += _rects(
            [(a_lo, a_hi)],
            f'fill="none" stroke="{BAR_OUTLINE_COLOR}" stroke-width="1.5" '
            'vector-effect="non-scaling-stroke"',
            "artificial",
        )
        shapes.append(
            f'<line x1="180" y1="0" x2="180" y2="14" stroke="{BAR_OUTLINE_COLOR}" '
            'stroke-width="1" vector-effect="non-scaling-stroke"/>'
        )
        svg = (
            '<svg xmlns="http://www.w3.org/2000/svg" width="100%" height="14" '
            'viewBox="0 0 360 14" preserveAspectRatio="none" style="display:block">'
            + "".join(shapes)
            + "</svg>"
        )
        bars.append(
            f'<div class="ftws-bar" data-joint="{joint}" data-uncovered="{len(lost)}" '
            'style="margin:0 0 6px 0">'
            + svg
            + f'<div style="font-size:11px;line-height:1.3">{text}</div></div>'
        )
    return (
        '<div class="ftws-projection-bars" style="font-family:sans-serif">'
        + "".join(bars)
        + "</div>"
    )


def verdict_markdown(verdicts: Mapping[str, Verdict], failures: Sequence[int]) -> str:
    r"""Markdown lines, one per region, for the verdicts of ``Workspace.explain``.

    Parameters
    ----------
    verdicts : mapping of str to Verdict
        The dict returned by :meth:`ftws.Workspace.explain`.
    failures : sequence of int
        The failure-prone joints; a ``W_i`` of another joint is marked
        "(joint i not in F)".

    Returns
    -------
    str
        Lines ``"✓ W3 in — …"`` or ``"✗ W3 out — …"`` joined by markdown line
        breaks; the W0 line gives its witness configuration in degrees.

    Examples
    --------
    >>> v = {"W0": Verdict("W0", True, "reached", configuration=(0.0, np.pi / 2, 0.0)),
    ...      "W2": Verdict("W2", False, "lost")}
    >>> verdict_markdown(v, (1, 3)).split("  \n")
    ['✓ W0 in — reached, q = (0.0, 90.0, 0.0)°', '✗ W2 out — lost (joint 2 not in F)']
    """
    fails = check.failure_set(failures)
    if not isinstance(verdicts, Mapping):
        raise ValueError(f"verdicts must be the dict of Workspace.explain, got {verdicts!r}")
    lines = []
    names = [n for n in REGION_NAMES if n in verdicts] + sorted(
        n for n in verdicts if n not in REGION_NAMES
    )
    for name in names:
        v = verdicts[name]
        if not isinstance(v, Verdict):
            raise ValueError(f"verdicts[{name!r}] must be a Verdict, got {v!r}")
        mark = "✓" if v.member else "✗"
        line = f"{mark} {name} {'in' if v.member else 'out'} — {v.reason}"
        if name == "W0" and v.configuration is not None:
            line += f", q = {format_q_deg(np.asarray(v.configuration, dtype=float))}°"
        if name in POST_FAILURE and locked_joint(name) not in fails:
            line += f" (joint {locked_joint(name)} not in F)"
        lines.append(line)
    return "  \n".join(lines)
