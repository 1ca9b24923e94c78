"""The design-studies plot: WF's area and pieces against one parameter, and its uPlot layout.

:class:`AreaCurve` collects WF's area and pieces against one parameter (a
joint's half-width, one end of its range, or a link length) while the user
drags that parameter's slider, and restarts whenever anything else changes,
so the curve always belongs to one design family. The background jobs that
fill it (Sweep) or search the best design (Optimise) are :mod:`ftws.gui.jobs`;
the text under the plot is :func:`ftws.gui.texts.curve_summary`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from .design import Design
from .parameters import (
    DEFAULT_PARAMETER,
    VALUE_DIGITS,
    family,
    parameter,
    parameter_label,
    parameter_value,
)
from .style import PIECES_COLOR, WF_COLOR

__all__ = ["MAX_CURVE_POINTS", "AreaCurve", "uplot_layout"]

#: Most points one curve keeps (a long drag adds one per computed frame).
MAX_CURVE_POINTS = 4000
#: The pieces axis shows at least 0..this.
_MIN_PIECES_TOP = 3


class AreaCurve:
    """WF's area and pieces against one parameter, for designs that differ only in it.

    Not thread-safe: one GUI session owns it and uses it under its lock.

    Parameters
    ----------
    follow : str or None
        ``None`` follows the slider the user drags (the curve switches to it);
        a parameter name keeps the curve on that parameter.

    Examples
    --------
    >>> from ftws.gui.parameters import with_parameter
    >>> curve = AreaCurve()
    >>> d = Design.from_values([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)])
    >>> curve.observe(d, 1.79, 1)
    True
    >>> curve.observe(with_parameter(d, "A3", 100.0), 5.29, 1, dragged="A3")
    False
    >>> curve.arrays()[0].tolist()
    [100.0, 150.0]
    """

    def __init__(self, follow: str | None = None) -> None:
        self.follow = None if follow is None else parameter(follow).name
        self.vary = self.follow or DEFAULT_PARAMETER
        self._context: Design | None = None
        self._points: dict[float, tuple[float, int]] = {}
        #: Incremented whenever the curve restarts (a new parameter or design family).
        self.generation = 0

    def set_follow(self, follow: str | None) -> None:
        """Follow the dragged slider (``None``) or stay on one parameter."""
        self.follow = None if follow is None else parameter(follow).name
        if self.follow is not None and self.follow != self.vary:
            self.vary = self.follow
            self._restart(None)

    def _restart(self, context: Design | None) -> None:
        self._context = context
        self._points = {}
        self.generation += 1

    def accepts(self, design: Design) -> bool:
        """Whether ``design`` lies on the current curve (same family, other parameters equal)."""
        return self._context is not None and family(design, self.vary) == self._context

    def observe(self, design: Design, area: float, pieces: int, dragged: str | None = None) -> bool:
        """Add one computed design; return True when the curve restarted for it.

        Parameters
        ----------
        design : Design
        area : float
            WF's area for ``design``.
        pieces : int
            WF's number of pieces.
        dragged : str, optional
            The parameter the user changed to reach ``design`` (see
            :func:`~ftws.gui.parameters.changed_parameter`); in follow mode
            the curve moves to it.
        """
        restarted = False
        if self.follow is None and dragged is not None and dragged != self.vary:
            self.vary = parameter(dragged).name
            self._restart(None)
            restarted = True
        context = family(design, self.vary)
        if context != self._context:
            self._restart(context)
            restarted = True
        if len(self._points) >= MAX_CURVE_POINTS:
            self._points.pop(next(iter(self._points)))
        value = round(parameter_value(design, self.vary), VALUE_DIGITS)
        self._points[value] = (float(area), int(pieces))
        return restarted

    def __len__(self) -> int:
        return len(self._points)

    def arrays(
        self,
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Return ``(values, areas, pieces)`` sorted by value (uPlot wants ascending x)."""
        keys = sorted(self._points)
        x = np.asarray(keys, dtype=float)
        area = np.asarray([self._points[k][0] for k in keys], dtype=float)
        pieces = np.asarray([self._points[k][1] for k in keys], dtype=float)
        return x, area, pieces


def uplot_layout(vary: str, max_pieces: int = 2) -> dict[str, Any]:
    """Series, axes and scales for viser's ``add_uplot`` of WF area and pieces against ``vary``.

    Examples
    --------
    >>> layout = uplot_layout("A3")
    >>> [s["label"] for s in layout["series"]]
    ['A3 half-width a (limits ±a, °)', 'WF area', 'WF pieces']
    """
    label = parameter_label(vary)
    top = float(max(_MIN_PIECES_TOP, max_pieces + 1))
    return {
        "series": (
            {"label": label},
            {
                "label": "WF area",
                "stroke": WF_COLOR,
                "width": 2.0,
                "scale": "area",
                "points": {"show": True, "size": 4.0, "fill": WF_COLOR},
            },
            {
                "label": "WF pieces",
                "stroke": PIECES_COLOR,
                "width": 1.5,
                "dash": (5.0, 4.0),
                "scale": "pieces",
                "points": {"show": False},
            },
        ),
        "axes": (
            {"label": label},
            {"label": "WF area", "scale": "area"},
            {"label": "pieces", "scale": "pieces", "side": 1, "grid": {"show": False}},
        ),
        "scales": {
            "x": {"time": False, "auto": True},
            "area": {"auto": True},
            "pieces": {"auto": False, "range": (0.0, top)},
        },
    }
