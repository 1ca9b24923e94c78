"""Deprecated: the point inspector's pieces have moved; this module only re-exports them.

- The failure what-if and the end-effector drag are core code in
  :mod:`ftws.whatif` (``what_if``, ``WhatIf``, ``ik_follow``, ``clamp_pose``,
  ``interpolate``; also ``ftws.what_if``).
- The joint-space cube's geometry is the GUI's, in radians, in
  :mod:`ftws.gui.cube` (``manifold_segments``, ``box_segments``,
  ``lock_plane``, ``covered_intervals``).
- The inspector's texts are :mod:`ftws.gui.inspector_texts` (``verdict_markdown``,
  ``projection_bars_html``, whose inputs are now in radians).

Every name imported from here still works and raises a ``DeprecationWarning``
that names its new home. ``covered_intervals`` and ``projection_bars_html``
keep their old interface here (intervals in degrees); their new homes speak
radians.

>>> import warnings
>>> with warnings.catch_warnings(record=True) as caught:
...     warnings.simplefilter("always")
...     from ftws.inspector import lock_plane
>>> caught[0].category.__name__, "ftws.gui.cube" in str(caught[0].message)
('DeprecationWarning', True)
"""

from __future__ import annotations

import importlib
import math
import warnings
from collections.abc import Sequence
from typing import Any

# Every name is served by the module's __getattr__ (with its warning).
__all__ = [  # noqa: F822
    "WhatIf",
    "box_segments",
    "clamp_pose",
    "covered_intervals",
    "ik_follow",
    "interpolate",
    "lock_plane",
    "manifold_segments",
    "projection_bars_html",
    "verdict_markdown",
    "what_if",
]

#: Where each name lives now.
_MOVED = {
    "WhatIf": "ftws.whatif",
    "clamp_pose": "ftws.whatif",
    "ik_follow": "ftws.whatif",
    "interpolate": "ftws.whatif",
    "what_if": "ftws.whatif",
    "box_segments": "ftws.gui.cube",
    "lock_plane": "ftws.gui.cube",
    "manifold_segments": "ftws.gui.cube",
    "verdict_markdown": "ftws.gui.inspector_texts",
}

Intervals = Sequence[Sequence[Sequence[float]]]


def _covered_intervals_deg(manifolds: Any, joint: int) -> list[tuple[float, float]]:
    """The old ``covered_intervals``: :func:`ftws.gui.cube.covered_intervals` in degrees."""
    from .gui.cube import covered_intervals

    return [(math.degrees(a), math.degrees(b)) for a, b in covered_intervals(manifolds, joint)]


def _projection_bars_html_deg(
    artificial_deg: Sequence[Sequence[float]],
    covered_deg: Intervals,
    uncovered_deg: Intervals,
    failures: Sequence[int],
) -> str:
    """The old ``projection_bars_html``: every interval in degrees."""
    from .gui.inspector_texts import projection_bars_html

    def radians(rows: Sequence[Sequence[float]]) -> list[tuple[float, float]]:
        return [(math.radians(lo), math.radians(hi)) for lo, hi in rows]

    return projection_bars_html(
        radians(artificial_deg),
        [radians(rows) for rows in covered_deg],
        [radians(rows) for rows in uncovered_deg],
        failures,
    )


#: The names whose interface stays the old one (degrees) here.
_DEGREE_INTERFACES = {
    "covered_intervals": ("ftws.gui.cube", _covered_intervals_deg),
    "projection_bars_html": ("ftws.gui.inspector_texts", _projection_bars_html_deg),
}


def __getattr__(name: str) -> Any:
    if name in _DEGREE_INTERFACES:
        home, function = _DEGREE_INTERFACES[name]
        warnings.warn(
            f"ftws.inspector.{name} is deprecated; use {home}.{name} (radians)",
            DeprecationWarning,
            stacklevel=2,
        )
        return function
    if name in _MOVED:
        home = _MOVED[name]
        warnings.warn(
            f"ftws.inspector.{name} is deprecated; use {home}.{name}",
            DeprecationWarning,
            stacklevel=2,
        )
        return getattr(importlib.import_module(home), name)
    raise AttributeError(f"module 'ftws.inspector' has no attribute {name!r}")
