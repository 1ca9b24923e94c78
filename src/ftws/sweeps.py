"""Sweeps: every region's area and pieces while one design parameter runs over values.

:class:`SweepParameter` is the one grammar of a swept parameter (``"A3"``:
joint 3's half-width, limits ``(-a, a)``; ``"A3.lo"`` / ``"A3.hi"``: one
end; ``"L2"``: a link length), with its label, its value in a
:class:`~ftws.robot.Design`, a design with a new value and its range.
:func:`sweep` recomputes every region for each value, :func:`sweep_values`
makes an evenly stepped list of values and :func:`sweep_figure` plots WF's
area and pieces against it (matplotlib is imported inside it only).

Angles are in **degrees** here, as in :func:`ftws.compute`: these functions
are user-facing edges; every evaluation goes through :func:`ftws.compute`.
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

from . import validation as check
from .names import JOINTS, N_JOINTS, REGION_NAMES, check_region_name
from .palette import WF_COLOR
from .robot import Design, Robot
from .tolerances import STEP_SLACK
from .workspace import compute

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "SWEEP_PARAMETERS",
    "SweepParameter",
    "SweepRow",
    "sweep",
    "sweep_figure",
    "sweep_values",
]

#: Largest number of values :func:`sweep_values` generates.
MAX_SWEEP_VALUES = 10_000
#: Half of a full joint range, degrees: the widest symmetric half-width.
_HALF_DEG = 180.0

_VARY_RE = re.compile(r"^(?:(A)([123])(?:\.(lo|hi))?|(L)([123]))$", re.IGNORECASE)
_VARY_HELP = "A1, A2, A3 (half-width), A1.lo ... A3.hi, L1, L2, L3"

Pair = tuple[float, float]


@dataclass(frozen=True)
class SweepParameter:
    """One parameter of a design a sweep or a plot runs over.

    Attributes
    ----------
    kind : {"A", "L"}
        An artificial range or a link length.
    joint : int
        The joint (or link), 1-based.
    part : {"half", "lo", "hi", ""}
        For a range: its half-width (limits ``(-a, a)``) or one end; ``""`` for a link.

    Examples
    --------
    >>> p = SweepParameter.parse("a3.LO")
    >>> p.name, p.label
    ('A3.lo', 'A3 lower limit (degrees)')
    >>> d = Design.from_values([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> a3 = SweepParameter.parse("A3")
    >>> a3.value(d), a3.with_value(d, 90).artificial[2]
    (150.0, (-90.0, 90.0))
    >>> SweepParameter.parse("B3")
    Traceback (most recent call last):
    ...
    ValueError: vary must be one of A1, A2, A3 (half-width), A1.lo ... A3.hi, L1, L2, L3; got 'B3'
    """

    kind: str
    joint: int
    part: str

    @classmethod
    def parse(cls, text: object, field: str = "vary") -> SweepParameter:
        """Read ``"A<k>"``, ``"A<k>.lo"``, ``"A<k>.hi"`` or ``"L<k>"`` (any case)."""
        if isinstance(text, SweepParameter):
            return text
        match = _VARY_RE.match(text) if isinstance(text, str) else None
        if match is None:
            raise ValueError(f"{field} must be one of {_VARY_HELP}; got {text!r}")
        if match.group(1):
            return cls("A", int(match.group(2)), (match.group(3) or "half").lower())
        return cls("L", int(match.group(5)), "")

    @property
    def name(self) -> str:
        """The canonical spelling, ``"A3"``, ``"A3.lo"`` or ``"L2"``."""
        if self.kind == "L":
            return f"L{self.joint}"
        return f"A{self.joint}" + ("" if self.part == "half" else f".{self.part}")

    @property
    def label(self) -> str:
        """An axis label with the unit."""
        k = self.joint
        if self.kind == "L":
            return f"l{k} (link-length units)"
        if self.part == "half":
            return f"A{k} half-width a (limits ±a, degrees)"
        return f"A{k} {'lower' if self.part == 'lo' else 'upper'} limit (degrees)"

    def value(self, design: Design) -> float:
        """The parameter's value in ``design`` (degrees, or link-length units).

        A half-width is half the range's span, whatever its centre.
        """
        k = self.joint - 1
        if self.kind == "L":
            return float(design.links[k])
        lo, hi = design.artificial[k]
        if self.part == "lo":
            return float(lo)
        if self.part == "hi":
            return float(hi)
        return float(hi - lo) / 2.0

    def _apply(self, links: list[object], artificial: list[object], value: float) -> None:
        """Set the parameter in plain lists (the other end of a range is kept)."""
        k = self.joint - 1
        if self.kind == "L":
            links[k] = value
            return
        if self.part == "half":
            artificial[k] = (-value, value)
            return
        lo, hi = check.pair(artificial[k], f"artificial[{k}] (joint {self.joint})")
        artificial[k] = (value, hi) if self.part == "lo" else (lo, value)

    def with_value(self, design: Design, value: float) -> Design:
        """``design`` with the parameter set to ``value`` (``"A<k>"`` sets ``(-value, value)``)."""
        value = check.number(value, f"value of {self.name}")
        links: list[object] = list(design.links)
        art: list[object] = list(design.artificial)
        self._apply(links, art, value)
        return dataclasses.replace(
            design,
            links=(float(links[0]), float(links[1]), float(links[2])),  # type: ignore[arg-type]  # numbers, set above
            artificial=(art[0], art[1], art[2]),  # type: ignore[arg-type]  # pairs, set above
        )

    def range(
        self,
        design: Design,
        *,
        link_range: Pair = (0.0, math.inf),
        angle_range: Pair = (-180.0, 180.0),
    ) -> Pair:
        """The values the parameter can take in ``design``.

        A half-width runs from 0 to the largest symmetric range inside the
        joint's physical limits (or ``angle_range``); an end between the
        physical limit (or the end of ``angle_range``) and the other end; a
        link over ``link_range``.

        Examples
        --------
        >>> d = Design.from_values([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)],
        ...                        [None, None, (-120, 170)])
        >>> SweepParameter.parse("A3").range(d), SweepParameter.parse("A3.lo").range(d)
        ((0.0, 120.0), (-120.0, 150.0))
        """
        k = self.joint - 1
        if self.kind == "L":
            return (float(link_range[0]), float(link_range[1]))
        phys = design.physical[k]
        b_lo, b_hi = angle_range if phys is None else phys
        lo, hi = design.artificial[k]
        if self.part == "lo":
            return (float(b_lo), float(hi))
        if self.part == "hi":
            return (float(lo), float(b_hi))
        return (0.0, float(max(0.0, min(-b_lo, b_hi))))


#: Every parameter, in the order the GUI lists them.
SWEEP_PARAMETERS: tuple[SweepParameter, ...] = (
    *(SweepParameter("A", k, "half") for k in JOINTS),
    *(SweepParameter("A", k, end) for k in JOINTS for end in ("lo", "hi")),
    *(SweepParameter("L", k, "") for k in JOINTS),
)


@dataclass(frozen=True)
class SweepRow:
    """One row of :func:`sweep`: the parameter value and every region's area and pieces.

    Attributes
    ----------
    value : float
        The value of the varied parameter (degrees for limits, link-length
        units for lengths).
    areas : tuple of 5 floats
        Exact areas of W0, W1, W2, W3, WF (in that order, :data:`ftws.REGION_NAMES`).
    components : tuple of 5 int
        Their numbers of pieces.
    """

    value: float
    areas: tuple[float, ...]
    components: tuple[int, ...]

    def area(self, name: str) -> float:
        """Area of region ``name`` (``"W0"`` ... ``"WF"``)."""
        return self.areas[_region_index(name)]

    def pieces(self, name: str) -> int:
        """Number of pieces of region ``name``."""
        return self.components[_region_index(name)]

    def as_dict(self) -> dict[str, float | int]:
        """Flat plain data: ``value``, each region's area, and ``<region>_pieces``."""
        out: dict[str, float | int] = {"value": self.value}
        out.update(zip(REGION_NAMES, self.areas))
        out.update({f"{n}_pieces": c for n, c in zip(REGION_NAMES, self.components)})
        return out


def _region_index(name: str) -> int:
    return REGION_NAMES.index(check_region_name(name))


def sweep(
    links: Sequence[float],
    artificial: Sequence[Sequence[float]],
    vary: str,
    values: Sequence[float],
    physical: Sequence[Sequence[float] | None] | None = None,
    failures: Sequence[int] = JOINTS,
) -> list[SweepRow]:
    """Recompute every region while one parameter runs over ``values``.

    A user-facing edge: limits and values are in **degrees** (radians only
    inside the engine).

    Parameters
    ----------
    links : sequence of 3 floats
        Link lengths.
    artificial : sequence of 3 pairs
        Artificial limits in degrees; the varied entry is replaced.
    vary : str
        ``"A<k>"`` sets joint k's limits to ``(-v, v)``; ``"A<k>.lo"`` or
        ``"A<k>.hi"`` sets one end; ``"L<k>"`` sets link k's length
        (k = 1, 2, 3).
    values : sequence of float
        The values of the parameter, in degrees for limits and link-length
        units for lengths.
    physical, failures
        As in :func:`ftws.compute`.

    Returns
    -------
    list of SweepRow
        One row per value, in order. Regions not changed by the parameter
        are reused from the engine's cache.

    Raises
    ------
    ValueError
        For an unknown ``vary``, or a value giving an invalid robot (the
        message names ``vary``, the value and the engine's reason); every
        value is checked before anything is computed.

    Examples
    --------
    >>> rows = sweep((1, 2, 1), [(-11, 11), (-100, 100), (0, 0)], "A3", [100, 90])
    >>> [row.pieces("WF") for row in rows]
    [1, 2]
    >>> sweep((1, 2, 1), [(-11, 11), (-100, 100), (0, 0)], "B3", [100])
    Traceback (most recent call last):
    ...
    ValueError: vary must be one of A1, A2, A3 (half-width), A1.lo ... A3.hi, L1, L2, L3; got 'B3'
    """
    param = SweepParameter.parse(vary)
    if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
        raise ValueError(f"values must be a sequence of numbers, got {values!r}")
    numbers = [check.number(v, f"values[{i}]") for i, v in enumerate(values)]
    if isinstance(artificial, (str, bytes)) or not hasattr(artificial, "__len__"):
        raise ValueError(f"artificial must be a sequence of 3 pairs, got {artificial!r}")
    if not hasattr(links, "__len__"):
        raise ValueError(f"links must be a sequence of 3 lengths, got {links!r}")
    if param.kind == "A" and param.part != "half":
        if len(artificial) != N_JOINTS:
            raise ValueError(f"artificial must have {N_JOINTS} pairs, got {artificial!r}")
        k = param.joint
        check.pair(artificial[k - 1], f"artificial[{k - 1}] (joint {k})")
    robots = []
    for v in numbers:
        new_links: list[object] = list(links)
        new_art: list[object] = list(artificial)
        param._apply(new_links, new_art, v)
        try:
            Robot.from_degrees(
                cast("list[float]", new_links), cast("list[Pair]", new_art), physical, failures
            )
        except ValueError as exc:
            raise ValueError(f"sweep {vary}={v:g}: {exc}") from None
        robots.append((v, new_links, new_art))
    rows = []
    for v, new_links, new_art in robots:
        ws = compute(new_links, new_art, physical, failures)  # type: ignore[arg-type]  # checked above
        rows.append(
            SweepRow(
                value=v,
                areas=tuple(ws.area(n) for n in REGION_NAMES),
                components=tuple(ws.components(n) for n in REGION_NAMES),
            )
        )
    return rows


def sweep_values(start: float, stop: float, step: float) -> list[float]:
    """Values from ``start`` towards ``stop`` (inclusive when it lands) in steps of ``step``.

    The direction follows ``stop - start``; ``step`` is its size. Values are
    ``start + k * step`` rounded to 10 decimals, so ``150, 145, ..., 20`` print cleanly.

    Raises
    ------
    ValueError
        For a non-positive or non-finite ``step``, or more than 10 000 values.

    Examples
    --------
    >>> sweep_values(150, 135, 5)
    [150.0, 145.0, 140.0, 135.0]
    >>> sweep_values(0, 1, 0)
    Traceback (most recent call last):
    ...
    ValueError: step must be positive, got 0.0
    """
    start = check.number(start, "start")
    stop = check.number(stop, "stop")
    step = check.number(step, "step")
    if step <= 0.0:
        raise ValueError(f"step must be positive, got {step!r}")
    count = math.floor(abs(stop - start) / step + STEP_SLACK) + 1
    if count > MAX_SWEEP_VALUES:
        raise ValueError(
            f"start={start:g}, stop={stop:g}, step={step:g} gives {count} values; "
            f"at most {MAX_SWEEP_VALUES} are allowed"
        )
    sign = 1.0 if stop >= start else -1.0
    return [round(start + sign * k * step, 10) for k in range(count)]


def sweep_figure(rows: Sequence[SweepRow], vary: str, *, title: str | None = None) -> Figure:
    """Plot WF's area (left axis) and number of pieces (right axis) against the parameter.

    Parameters
    ----------
    rows : sequence of SweepRow
        The output of :func:`sweep`.
    vary : str
        The swept parameter (labels the x axis).
    title : str, optional
        Figure title; none by default.

    Returns
    -------
    matplotlib.figure.Figure
        A headless figure (no pyplot); save it with ``fig.savefig(...)``.

    Examples
    --------
    >>> fig = sweep_figure([], "A3")  # no rows: empty axes
    >>> fig.axes[0].get_ylabel()
    'WF area'
    """
    param = SweepParameter.parse(vary)
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator

    fig = Figure(figsize=(7.0, 4.0))
    ax = fig.add_subplot()
    x = [r.value for r in rows]
    ax.plot(x, [r.area("WF") for r in rows], "o-", color=WF_COLOR, ms=3, label="WF area")
    ax.set_xlabel(param.label)
    ax.set_ylabel("WF area")
    ax.grid(True, alpha=0.3)
    twin = ax.twinx()
    pieces = [r.pieces("WF") for r in rows]
    twin.step(x, pieces, "s-", where="mid", color="#0072B2", ms=3, label="WF pieces")
    twin.set_ylabel("WF pieces")
    twin.yaxis.set_major_locator(MaxNLocator(integer=True))
    twin.set_ylim(bottom=0)
    handles = ax.get_legend_handles_labels()[0] + twin.get_legend_handles_labels()[0]
    ax.legend(handles=handles, loc="best", fontsize="small")
    if title:
        ax.set_title(title)
    fig.tight_layout()
    return fig
