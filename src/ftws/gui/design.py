"""The design the GUI edits: a planar 3R robot in degrees, its edits and the GUI's checks.

The GUI is an edge of the package, so angles here are in **degrees**, as the
user types them; they turn into radians once, inside :func:`ftws.compute`.

- :class:`Design`, the record: the core :class:`ftws.Design` itself (its JSON
  form is :meth:`~ftws.Design.to_dict`; reading a file back, with the GUI's
  range checks, is :mod:`ftws.gui.design_file`'s job);
- the edits one control makes (:func:`with_link`, :func:`with_artificial`,
  :func:`with_physical`, :func:`with_failure`);
- :func:`check_design` (a design fits the GUI's controls) and
  :func:`clamp_design` (keep it inside them, saying what changed);
- :func:`compute_design`, the engine's regions of a design;
- :func:`default_physical` and :func:`arm_q_deg`, two values the controls start from.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Sequence
from typing import TypeVar

from ..names import N_JOINTS
from ..robot import Design
from ..workspace import Workspace, compute
from .constants import ANGLE_RANGE_DEG, DEFAULT_PHYSICAL_DEG, LINK_RANGE

__all__ = [
    "Design",
    "Pair",
    "arm_q_deg",
    "check_design",
    "clamp_design",
    "compute_design",
    "default_physical",
    "with_artificial",
    "with_failure",
    "with_link",
    "with_physical",
]

#: A joint range ``(lo, hi)`` in degrees.
Pair = tuple[float, float]
_T = TypeVar("_T")


def _triple(values: Iterable[_T]) -> tuple[_T, _T, _T]:
    """One value per joint, as a tuple (a design is a 3R arm)."""
    out = tuple(values)
    if len(out) != N_JOINTS:
        raise ValueError(f"expected {N_JOINTS} entries (one per joint), got {len(out)}")
    return (out[0], out[1], out[2])


def compute_design(design: Design) -> Workspace:
    """Compute every region of ``design`` (:func:`ftws.compute`, degrees in).

    Raises
    ------
    ValueError
        From :func:`ftws.compute`, for a design the engine rejects.

    Examples
    --------
    >>> ws = compute_design(Design.from_values([1, 1, 1], [(-180, 180)] * 3))
    >>> ws.components("WF")
    0
    """
    physical = None if all(b is None for b in design.physical) else list(design.physical)
    return compute(design.links, list(design.artificial), physical, design.failures)


def check_design(design: Design) -> Design:
    """Check that a design fits the GUI's controls; return it unchanged.

    The engine checks the rest (positive lengths, artificial inside physical).

    Raises
    ------
    ValueError
        For a link outside :data:`~ftws.gui.constants.LINK_RANGE`, an angle
        outside :data:`~ftws.gui.constants.ANGLE_RANGE_DEG` or a range with ``lo > hi``.

    Examples
    --------
    >>> check_design(Design.from_values([1, 9, 1], [(-1, 1)] * 3))
    Traceback (most recent call last):
    ...
    ValueError: links[1] (l2) must lie in [0.1, 5], got 9.0
    """
    lo_len, hi_len = LINK_RANGE
    for k, length in enumerate(design.links):
        if not lo_len <= length <= hi_len:
            raise ValueError(
                f"links[{k}] (l{k + 1}) must lie in [{lo_len:g}, {hi_len:g}], got {length!r}"
            )
    lo_deg, hi_deg = ANGLE_RANGE_DEG
    ranges = [("artificial", k, a) for k, a in enumerate(design.artificial)]
    ranges += [("physical", k, b) for k, b in enumerate(design.physical) if b is not None]
    for kind, k, (lo, hi) in ranges:
        if not lo_deg <= lo <= hi <= hi_deg:
            raise ValueError(
                f"{kind}[{k}] (joint {k + 1}) must satisfy {lo_deg:g} <= lo <= hi <= "
                f"{hi_deg:g} degrees, got lo={lo!r}, hi={hi!r}"
            )
    return design


def clamp_design(design: Design) -> tuple[Design, str]:
    """Keep link lengths in range and artificial limits inside physical ones.

    Returns
    -------
    design : Design
        The clamped design (the same object when nothing changed).
    message : str
        What was clamped, one sentence per joint or link; ``""`` when nothing was.

    Examples
    --------
    >>> d = Design.from_values([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)],
    ...                        [None, None, (-120, 120)])
    >>> clamped, message = clamp_design(d)
    >>> clamped.artificial[2], message
    ((-120.0, 120.0), 'Joint 3: artificial limits clamped to [-120°, 120°] to stay inside its physical limits [-120°, 120°].')
    """  # noqa: E501
    notes: list[str] = []
    lo_len, hi_len = LINK_RANGE
    links = list(design.links)
    for k, length in enumerate(links):
        clipped = min(max(length, lo_len), hi_len)
        if clipped != length:
            notes.append(
                f"Link {k + 1}: length clamped to {clipped:g} (range {lo_len:g}–{hi_len:g})."
            )
            links[k] = clipped
    artificial = list(design.artificial)
    for k, (a, b) in enumerate(zip(design.artificial, design.physical, strict=True)):
        if b is None:
            continue
        lo, hi = min(max(a[0], b[0]), b[1]), min(max(a[1], b[0]), b[1])
        if (lo, hi) != a:
            notes.append(
                f"Joint {k + 1}: artificial limits clamped to [{lo:g}°, {hi:g}°] to stay inside "
                f"its physical limits [{b[0]:g}°, {b[1]:g}°]."
            )
            artificial[k] = (lo, hi)
    if not notes:
        return design, ""
    out = dataclasses.replace(design, links=_triple(links), artificial=_triple(artificial))
    return out, " ".join(notes)


def with_link(design: Design, joint: int, length: float) -> Design:
    """Return the design with link ``joint`` (1-based) set to ``length``.

    Examples
    --------
    >>> with_link(Design.from_values([1, 2, 1], [(0, 0)] * 3), 2, 1.5).links
    (1.0, 1.5, 1.0)
    """
    links = list(design.links)
    links[joint - 1] = float(length)
    return dataclasses.replace(design, links=_triple(links))


def with_artificial(design: Design, joint: int, limits: Sequence[float]) -> Design:
    """Return the design with the artificial limits of ``joint`` (1-based) set, in degrees.

    Examples
    --------
    >>> with_artificial(Design.from_values([1, 2, 1], [(0, 0)] * 3), 3, (-9, 9)).artificial[2]
    (-9.0, 9.0)
    """
    art = list(design.artificial)
    art[joint - 1] = (float(limits[0]), float(limits[1]))
    return dataclasses.replace(design, artificial=_triple(art))


def with_physical(design: Design, joint: int, limits: Sequence[float] | None) -> Design:
    """Return the design with the physical limits of ``joint`` set (``None``: a free joint).

    Examples
    --------
    >>> with_physical(Design.from_values([1, 2, 1], [(0, 0)] * 3), 1, (-5, 5)).physical
    ((-5.0, 5.0), None, None)
    """
    phys = list(design.physical)
    phys[joint - 1] = None if limits is None else (float(limits[0]), float(limits[1]))
    return dataclasses.replace(design, physical=_triple(phys))


def with_failure(design: Design, joint: int, may_fail: bool) -> Design:
    """Return the design with ``joint`` added to or removed from the failure set.

    Examples
    --------
    >>> with_failure(Design.from_values([1, 2, 1], [(0, 0)] * 3), 2, False).failures
    (1, 3)
    """
    fails = set(design.failures)
    if may_fail:
        fails.add(joint)
    else:
        fails.discard(joint)
    return dataclasses.replace(design, failures=tuple(sorted(fails)))


def default_physical(artificial: Sequence[float]) -> Pair:
    """Return the physical range first offered for a joint: ``+-170`` deg, widened to hold A.

    Examples
    --------
    >>> default_physical((-11, 11)), default_physical((-175, 0))
    ((-170.0, 170.0), (-175.0, 170.0))
    """
    lo_deg, hi_deg = ANGLE_RANGE_DEG
    lo = max(lo_deg, min(float(artificial[0]), -DEFAULT_PHYSICAL_DEG))
    hi = min(hi_deg, max(float(artificial[1]), DEFAULT_PHYSICAL_DEG))
    return (lo, hi)


def arm_q_deg(design: Design) -> tuple[float, float, float]:
    """Return a configuration inside the artificial limits, their midpoints, in degrees.

    Examples
    --------
    >>> arm_q_deg(Design.from_values([1, 2, 1], [(0, 20), (-5, 5), (-150, 140)]))
    (10.0, 0.0, -5.0)
    """
    return _triple((lo + hi) / 2.0 for lo, hi in design.artificial)
