"""Batched one-dimensional searches over curve parameters (plain numbers, no geometry).

:func:`section_search` narrows many brackets at once toward where a
predicate stops holding: the ends of the runs where a candidate family is
defined (:mod:`ftws.boundaries`) and of the stretches where a curve retraces
an arc (:mod:`ftws.arrangement`). Each step evaluates the predicate once, at
``SECTIONS`` points of every bracket, so a vectorised predicate costs a few
calls instead of one per bisection step and bracket.

>>> good, bad = section_search(lambda t, k: t < 0.3, np.array([0.0]), np.array([1.0]), 40)
>>> bool(good[0] < 0.3 <= bad[0]), round(float(bad[0] - good[0]) * 2**40, 6)  # 10 steps
(True, 1.0)
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from .tolerances import SECTIONS

__all__ = ["section_search"]

Array = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]


def section_search(
    pred: Callable[[Array, IntArray], npt.NDArray[np.bool_]], good: Array, bad: Array, bits: int
) -> tuple[Array, Array]:
    """Narrow brackets from ``good`` (``pred`` true) toward ``bad`` to ``2**-bits`` (batched).

    A multi-section search: each step evaluates ``pred`` at ``SECTIONS``
    evenly spaced points of every bracket in one call and keeps the
    sub-interval of the first point where it fails (the end of the run that
    starts at ``good``), so with 15 points each step does the work of 4
    bisection steps. ``pred(t, k)`` maps parameters ``t`` of shape (M,) in
    brackets ``k`` (M,) to booleans (M,).
    Returns the narrowed ``(good, bad)``.
    """
    good, bad = np.array(good, dtype=float), np.array(bad, dtype=float)
    if len(good) == 0:
        return good, bad
    frac = np.arange(1, SECTIONS + 1) / (SECTIONS + 1)
    rows = np.arange(len(good))
    owner = np.repeat(rows, SECTIONS)
    for _ in range(math.ceil(bits / math.log2(SECTIONS + 1))):
        pts = good[:, None] + frac[None, :] * (bad - good)[:, None]
        ok = pred(pts.ravel(), owner).reshape(pts.shape)
        # Index of the first failing point (SECTIONS when all pass).
        first_bad = np.where(ok.all(axis=1), SECTIONS, np.argmin(ok, axis=1))
        new_bad = np.where(
            first_bad < SECTIONS, pts[rows, np.minimum(first_bad, SECTIONS - 1)], bad
        )
        new_good = np.where(first_bad > 0, pts[rows, np.maximum(first_bad - 1, 0)], good)
        good, bad = new_good, new_bad
    return good, bad
