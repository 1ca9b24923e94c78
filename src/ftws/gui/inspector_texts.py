"""The inspector's verdict lines and per-joint projection bars (markdown and HTML).

Inputs are in radians, like every angle inside the package; only the texts
speak degrees. The inspector's other texts (prompt, legend, headings, the
what-if's joint labels) are :mod:`ftws.gui.texts`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from .. import validation as check
from ..angles import JointLimits
from ..names import N_JOINTS, POST_FAILURE, REGION_NAMES, locked_joint
from ..whatif import format_q_deg
from ..workspace import Verdict
from .style import BAR_COVERED_COLOR, BAR_OUTLINE_COLOR, BAR_TRACK_COLOR, BAR_UNCOVERED_COLOR

__all__ = ["projection_bars_html", "verdict_markdown"]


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
