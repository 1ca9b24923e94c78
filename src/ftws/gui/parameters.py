"""The design parameters a study runs over: the core's :class:`ftws.sweeps.SweepParameter`.

``"A<k>"`` is the half-width of joint k's artificial range, ``"A<k>.lo"`` and
``"A<k>.hi"`` one of its ends (degrees), ``"L<k>"`` a link length. The one
grammar and type of such a parameter is :class:`~ftws.sweeps.SweepParameter`
(its value in a design, a design with a new value, its range); this module
adds what the GUI needs on top: its names in the dropdown's order, the range
of the GUI's controls, the parameter a drag changed, axis labels and curve
families. Values are in degrees or link-length units.
"""

from __future__ import annotations

import numpy as np

from ..names import JOINTS
from ..robot import Design
from ..sweeps import SWEEP_PARAMETERS, SweepParameter
from .constants import ANGLE_RANGE_DEG, LINK_RANGE
from .design import with_artificial

__all__ = [
    "DEFAULT_PARAMETER",
    "PARAMETERS",
    "SWEEP_POINTS",
    "VALUE_DIGITS",
    "Parameter",
    "changed_parameter",
    "family",
    "parameter",
    "parameter_label",
    "parameter_range",
    "parameter_value",
    "sweep_grid",
    "with_parameter",
]

#: Values a sweep computes over a parameter's whole range.
SWEEP_POINTS = 73
#: Digits a parameter value is rounded to (degrees or length units): closer
#: values are one point of a curve.
VALUE_DIGITS = 9

#: The type of a study's parameter: the core's (one sweep-parameter type).
Parameter = SweepParameter
#: Every parameter name, in the order the GUI lists them.
PARAMETERS: tuple[str, ...] = tuple(p.name for p in SWEEP_PARAMETERS)
#: The parameter of the paper's Fig. 2 story, plotted before the user drags anything.
DEFAULT_PARAMETER = "A3"


def parameter(vary: object) -> SweepParameter:
    """The :class:`~ftws.sweeps.SweepParameter` named ``vary``.

    Raises
    ------
    ValueError
        For a name that is not a parameter (the message lists them).

    Examples
    --------
    >>> parameter("A2.lo")
    SweepParameter(kind='A', joint=2, part='lo')
    >>> parameter("B3")
    Traceback (most recent call last):
    ...
    ValueError: parameter must be one of A1, A2, A3 (half-width), A1.lo ... A3.hi, L1, L2, L3; got 'B3'
    """  # noqa: E501
    return SweepParameter.parse(vary, "parameter")


def parameter_value(design: Design, vary: str) -> float:
    """Return the value of parameter ``vary`` in ``design`` (degrees or length units).

    ``"A<k>"`` is the half-width of joint k's range (its half span, whatever
    its centre), ``"A<k>.lo"``/``"A<k>.hi"`` one end, ``"L<k>"`` a link length.

    Examples
    --------
    >>> d = Design.from_values([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> parameter_value(d, "A3"), parameter_value(d, "L2")
    (150.0, 2.0)
    """
    return parameter(vary).value(design)


def with_parameter(design: Design, vary: str, value: float) -> Design:
    """Return ``design`` with parameter ``vary`` set to ``value``.

    ``"A<k>"`` sets joint k's artificial limits to ``(-value, value)``, as
    :func:`ftws.sweep` does.

    Examples
    --------
    >>> d = Design.from_values([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> with_parameter(d, "A3", 100).artificial[2]
    (-100.0, 100.0)
    >>> with_parameter(d, "A3.lo", -20).artificial[2]
    (-20.0, 150.0)
    """
    return parameter(vary).with_value(design, value)


def changed_parameter(before: Design, after: Design) -> str | None:
    """Return the one parameter a slider drag changed from ``before`` to ``after``.

    A symmetric range that stays symmetric is its half-width ``"A<k>"``;
    otherwise the end that moved. ``None`` when nothing, or more than one
    slider's worth, changed (a preset, a loaded file, an optimum).

    Examples
    --------
    >>> from ftws.gui.design import with_failure
    >>> d = Design.from_values([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> changed_parameter(d, with_artificial(d, 3, (-120, 120)))
    'A3'
    >>> changed_parameter(d, with_artificial(d, 3, (-150, 120)))
    'A3.hi'
    >>> changed_parameter(d, with_failure(d, 2, False)) is None
    True
    """
    changes: list[str] = []
    for j, link0, link1, (lo0, hi0), (lo1, hi1) in zip(
        JOINTS, before.links, after.links, before.artificial, after.artificial
    ):
        if link0 != link1:
            changes.append(f"L{j}")
        if (lo0, hi0) == (lo1, hi1):
            continue
        if lo1 == -hi1 and lo0 == -hi0:
            changes.append(f"A{j}")
        elif lo0 == lo1:
            changes.append(f"A{j}.hi")
        elif hi0 == hi1:
            changes.append(f"A{j}.lo")
        else:
            return None
    if before.physical != after.physical or before.failures != after.failures:
        return None
    return changes[0] if len(changes) == 1 else None


def parameter_range(design: Design, vary: str) -> tuple[float, float]:
    """Return the range parameter ``vary`` can take in ``design`` (the GUI's limits).

    Half-widths run from 0 to 180 degrees, or to the largest symmetric range
    inside the joint's physical limits; an end runs between the physical
    limit (or +-180) and the other end; a link over
    :data:`~ftws.gui.constants.LINK_RANGE`.

    Examples
    --------
    >>> from ftws.gui.design import with_physical
    >>> d = Design.from_values([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> parameter_range(with_physical(d, 3, (-120, 170)), "A3")
    (0.0, 120.0)
    >>> parameter_range(d, "A3.lo")
    (-180.0, 150.0)
    """
    return parameter(vary).range(design, link_range=LINK_RANGE, angle_range=ANGLE_RANGE_DEG)


def sweep_grid(design: Design, vary: str, count: int = SWEEP_POINTS) -> list[float]:
    """Return ``count`` evenly spaced values over :func:`parameter_range`, ends included.

    Examples
    --------
    >>> d = Design.from_values([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> sweep_grid(d, "A3", 5)
    [0.0, 45.0, 90.0, 135.0, 180.0]
    """
    if isinstance(count, bool) or not isinstance(count, int) or count < 2:
        raise ValueError(f"count must be an integer >= 2, got {count!r}")
    lo, hi = parameter_range(design, vary)
    return [round(float(v), VALUE_DIGITS) for v in np.linspace(lo, hi, count)]


def parameter_label(vary: str) -> str:
    """Axis label of a parameter.

    Examples
    --------
    >>> parameter_label("A3"), parameter_label("L1")
    ('A3 half-width a (limits ±a, °)', 'link length l1')
    """
    p = parameter(vary)
    if p.kind == "L":
        return f"link length l{p.joint}"
    if p.part == "lo":
        return f"A{p.joint} lower limit (°)"
    if p.part == "hi":
        return f"A{p.joint} upper limit (°)"
    return f"A{p.joint} half-width a (limits ±a, °)"


def family(design: Design, vary: str) -> Design:
    """The design with ``vary`` blanked: two designs on one curve of ``vary`` share it.

    A half-width keeps its range's centre (a curve of ``A3`` on a range centred
    at 20 degrees is another family than one centred at 0).

    Examples
    --------
    >>> d = Design.from_values([1, 2, 1], [(-11, 11), (-100, 100), (-100, 140)])
    >>> family(d, "A3").artificial[2], family(d, "L1").links
    ((20.0, 20.0), (0.0, 2.0, 1.0))
    """
    p = parameter(vary)
    if p.part == "half":
        lo, hi = design.artificial[p.joint - 1]
        centre = (lo + hi) / 2.0
        return with_artificial(design, p.joint, (centre, centre))
    return with_parameter(design, vary, 0.0)
