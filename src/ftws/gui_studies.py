"""Pure logic of the GUI's design studies: the WF-area plot and the background jobs.

Nothing here imports viser; :mod:`ftws.app` wires it to handles.

* :class:`AreaCurve` collects WF's area and pieces against one parameter
  (a joint's half-width, one end of its range, or a link length) while the
  user drags that parameter's slider, and restarts whenever anything else
  changes, so the curve always belongs to one design family.
* :class:`SweepJob` fills such a curve over the parameter's whole range on a
  thread, with progress and cancel.
* :class:`OptimiseJob` runs :func:`ftws.optimize` in a separate *process*
  (its evaluations are pure Python and would otherwise hold the GIL against
  the GUI's own worker), reports progress through a queue and stops early
  when cancelled, keeping the best design found so far.
"""

from __future__ import annotations

import dataclasses
import math
import multiprocessing
import queue as queue_module
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from . import palette
from .design import DEFAULT_MAXITER, OptimizeResult, optimize
from .gui_state import ANGLE_RANGE_DEG, LINK_RANGE, Design
from .robot import N_JOINTS
from .workspace import compute

__all__ = [
    "PARAMETERS",
    "AreaCurve",
    "OptimiseJob",
    "OptimiseOptions",
    "SweepJob",
    "changed_parameter",
    "curve_summary",
    "design_from_result",
    "optimise_kwargs",
    "parameter_label",
    "parameter_range",
    "parameter_value",
    "sweep_grid",
    "uplot_layout",
    "with_parameter",
]

#: Parameters a curve can run over, as :func:`ftws.sweep` names them.
PARAMETERS: tuple[str, ...] = (
    *(f"A{k}" for k in range(1, N_JOINTS + 1)),
    *(f"A{k}.{end}" for k in range(1, N_JOINTS + 1) for end in ("lo", "hi")),
    *(f"L{k}" for k in range(1, N_JOINTS + 1)),
)
#: The parameter of the paper's Fig. 2 story, plotted before the user drags anything.
DEFAULT_PARAMETER = "A3"
#: Values a sweep computes over a parameter's whole range.
SWEEP_POINTS = 73
#: Most points one curve keeps (a long drag adds one per computed frame).
MAX_CURVE_POINTS = 4000
#: Changes of WF's number of pieces the curve's summary lists.
_MAX_TRANSITIONS = 4
#: Values closer than this (degrees or length units) are one point of a curve.
_VALUE_DIGITS = 9
#: Seconds between progress messages from the optimiser process.
_PROGRESS_INTERVAL_S = 0.1
#: Seconds a cancelled optimiser gets to hand back its best design before it is killed.
_CANCEL_GRACE_S = 10.0

WF_COLOR = palette.WF_COLOR
PIECES_COLOR = "#444444"


# -- parameters of a design ---------------------------------------------------------


def _check_parameter(vary: object) -> str:
    if vary not in PARAMETERS:
        raise ValueError(f"parameter must be one of {', '.join(PARAMETERS)}; got {vary!r}")
    return str(vary)


def parameter_value(design: Design, vary: str) -> float:
    """Return the value of parameter ``vary`` in ``design`` (degrees or length units).

    ``"A<k>"`` is the half-width of joint k's range (its half span, whatever
    its centre), ``"A<k>.lo"``/``"A<k>.hi"`` one end, ``"L<k>"`` a link length.

    Examples
    --------
    >>> from ftws.gui_state import PRESETS
    >>> parameter_value(PRESETS["Fig. 1"], "A3"), parameter_value(PRESETS["Fig. 1"], "L2")
    (150.0, 2.0)
    >>> parameter_value(PRESETS["Fig. 1"], "B3")
    Traceback (most recent call last):
    ...
    ValueError: parameter must be one of A1, A2, A3, A1.lo, A1.hi, A2.lo, A2.hi, A3.lo, A3.hi, L1, L2, L3; got 'B3'
    """  # noqa: E501
    vary = _check_parameter(vary)
    k = int(vary[1]) - 1
    if vary[0] == "L":
        return float(design.links[k])
    lo, hi = design.artificial[k]
    if vary.endswith(".lo"):
        return float(lo)
    if vary.endswith(".hi"):
        return float(hi)
    return float(hi - lo) / 2.0


def with_parameter(design: Design, vary: str, value: float) -> Design:
    """Return ``design`` with parameter ``vary`` set to ``value``.

    ``"A<k>"`` sets joint k's artificial limits to ``(-value, value)``, as
    :func:`ftws.sweep` does.

    Examples
    --------
    >>> from ftws.gui_state import PRESETS
    >>> with_parameter(PRESETS["Fig. 1"], "A3", 100).artificial[2]
    (-100.0, 100.0)
    >>> with_parameter(PRESETS["Fig. 1"], "A3.lo", -20).artificial[2]
    (-20.0, 150.0)
    """
    vary = _check_parameter(vary)
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"value of {vary} must be finite, got {value!r}")
    k = int(vary[1]) - 1
    if vary[0] == "L":
        links = list(design.links)
        links[k] = value
        return dataclasses.replace(design, links=(links[0], links[1], links[2]))
    art = list(design.artificial)
    lo, hi = art[k]
    if vary.endswith(".lo"):
        art[k] = (value, hi)
    elif vary.endswith(".hi"):
        art[k] = (lo, value)
    else:
        art[k] = (-value, value)
    return dataclasses.replace(design, artificial=(art[0], art[1], art[2]))


def changed_parameter(before: Design, after: Design) -> str | None:
    """Return the one parameter a slider drag changed from ``before`` to ``after``.

    A symmetric range that stays symmetric is its half-width ``"A<k>"``;
    otherwise the end that moved. ``None`` when nothing, or more than one
    slider's worth, changed (a preset, a loaded file, an optimum).

    Examples
    --------
    >>> from ftws.gui_state import PRESETS, with_artificial, with_failure
    >>> d = PRESETS["Fig. 1"]
    >>> changed_parameter(d, with_artificial(d, 3, (-120, 120)))
    'A3'
    >>> changed_parameter(d, with_artificial(d, 3, (-150, 120)))
    'A3.hi'
    >>> changed_parameter(d, with_failure(d, 2, False)) is None
    True
    """
    changes: list[str] = []
    for k in range(N_JOINTS):
        if before.links[k] != after.links[k]:
            changes.append(f"L{k + 1}")
        (lo0, hi0), (lo1, hi1) = before.artificial[k], after.artificial[k]
        if (lo0, hi0) == (lo1, hi1):
            continue
        if lo1 == -hi1 and lo0 == -hi0:
            changes.append(f"A{k + 1}")
        elif lo0 == lo1:
            changes.append(f"A{k + 1}.hi")
        elif hi0 == hi1:
            changes.append(f"A{k + 1}.lo")
        else:
            return None
    if before.physical != after.physical or before.failures != after.failures:
        return None
    return changes[0] if len(changes) == 1 else None


def parameter_range(design: Design, vary: str) -> tuple[float, float]:
    """Return the range parameter ``vary`` can take in ``design`` (the GUI's limits).

    Half-widths run from 0 to 180 degrees, or to the largest symmetric range
    inside the joint's physical limits; an end runs between the physical
    limit (or +-180) and the other end; a link over :data:`LINK_RANGE`.

    Examples
    --------
    >>> from ftws.gui_state import PRESETS, with_physical
    >>> parameter_range(with_physical(PRESETS["Fig. 1"], 3, (-120, 170)), "A3")
    (0.0, 120.0)
    >>> parameter_range(PRESETS["Fig. 1"], "A3.lo")
    (-180.0, 150.0)
    """
    vary = _check_parameter(vary)
    k = int(vary[1]) - 1
    if vary[0] == "L":
        return (float(LINK_RANGE[0]), float(LINK_RANGE[1]))
    lo_deg, hi_deg = ANGLE_RANGE_DEG
    phys = design.physical[k]
    b_lo, b_hi = (lo_deg, hi_deg) if phys is None else phys
    lo, hi = design.artificial[k]
    if vary.endswith(".lo"):
        return (float(b_lo), float(hi))
    if vary.endswith(".hi"):
        return (float(lo), float(b_hi))
    return (0.0, float(max(0.0, min(-b_lo, b_hi))))


def sweep_grid(design: Design, vary: str, count: int = SWEEP_POINTS) -> list[float]:
    """Return ``count`` evenly spaced values over :func:`parameter_range`, ends included.

    Examples
    --------
    >>> from ftws.gui_state import PRESETS
    >>> sweep_grid(PRESETS["Fig. 1"], "A3", 5)
    [0.0, 45.0, 90.0, 135.0, 180.0]
    """
    if isinstance(count, bool) or not isinstance(count, int) or count < 2:
        raise ValueError(f"count must be an integer >= 2, got {count!r}")
    lo, hi = parameter_range(design, vary)
    return [round(float(v), _VALUE_DIGITS) for v in np.linspace(lo, hi, count)]


def parameter_label(vary: str) -> str:
    """Axis label of a parameter.

    Examples
    --------
    >>> parameter_label("A3"), parameter_label("L1")
    ('A3 half-width a (limits ±a, °)', 'link length l1')
    """
    vary = _check_parameter(vary)
    k = vary[1]
    if vary[0] == "L":
        return f"link length l{k}"
    if vary.endswith(".lo"):
        return f"A{k} lower limit (°)"
    if vary.endswith(".hi"):
        return f"A{k} upper limit (°)"
    return f"A{k} half-width a (limits ±a, °)"


def _context(design: Design, vary: str) -> Design:
    """The design with ``vary`` blanked: two designs on one curve share it."""
    if vary[0] == "A" and "." not in vary:  # keep the range's centre, blank its width
        k = int(vary[1]) - 1
        art = list(design.artificial)
        centre = (art[k][0] + art[k][1]) / 2.0
        art[k] = (centre, centre)
        return dataclasses.replace(design, artificial=(art[0], art[1], art[2]))
    return with_parameter(design, vary, 0.0)


# -- the WF-area curve ------------------------------------------------------------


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
    >>> from ftws.gui_state import PRESETS
    >>> curve = AreaCurve()
    >>> d = PRESETS["Fig. 1"]
    >>> curve.observe(d, 1.79, 1)
    True
    >>> curve.observe(with_parameter(d, "A3", 100.0), 5.29, 1, dragged="A3")
    False
    >>> curve.arrays()[0].tolist()
    [100.0, 150.0]
    """

    def __init__(self, follow: str | None = None) -> None:
        self.follow = None if follow is None else _check_parameter(follow)
        self.vary = self.follow or DEFAULT_PARAMETER
        self._context: Design | None = None
        self._points: dict[float, tuple[float, int]] = {}
        #: Incremented whenever the curve restarts (a new parameter or design family).
        self.generation = 0

    def set_follow(self, follow: str | None) -> None:
        """Follow the dragged slider (``None``) or stay on one parameter."""
        self.follow = None if follow is None else _check_parameter(follow)
        if self.follow is not None and self.follow != self.vary:
            self.vary = self.follow
            self._restart(None)

    def _restart(self, context: Design | None) -> None:
        self._context = context
        self._points = {}
        self.generation += 1

    def accepts(self, design: Design) -> bool:
        """Whether ``design`` lies on the current curve (same family, other parameters equal)."""
        return self._context is not None and _context(design, self.vary) == self._context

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
            :func:`changed_parameter`); in follow mode the curve moves to it.
        """
        restarted = False
        if self.follow is None and dragged is not None and dragged != self.vary:
            self.vary = _check_parameter(dragged)
            self._restart(None)
            restarted = True
        context = _context(design, self.vary)
        if context != self._context:
            self._restart(context)
            restarted = True
        if len(self._points) >= MAX_CURVE_POINTS:
            self._points.pop(next(iter(self._points)))
        value = round(parameter_value(design, self.vary), _VALUE_DIGITS)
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


def curve_summary(curve: AreaCurve, design: Design, area: float, pieces: int) -> str:
    """One markdown paragraph telling the curve's story: now, peak, where WF splits.

    The changes of WF's number of pieces are listed in increasing parameter order.

    Examples
    --------
    >>> from ftws.gui_state import PRESETS
    >>> curve = AreaCurve()
    >>> d = PRESETS["Fig. 1"]
    >>> for a, area, n in ((150, 1.79, 1), (100, 5.29, 1), (90, 4.9, 2)):
    ...     _ = curve.observe(with_parameter(d, "A3", a), area, n)
    >>> for line in curve_summary(curve, with_parameter(d, "A3", 90), 4.9, 2).splitlines():
    ...     print(line.strip())
    **A3 = 90.0°**: WF 4.9000 in 2 pieces
    Peak so far 5.2900 at 100.0° (1 piece) · 2 → 1 pieces between 90.0° and 100.0°
    """
    unit = "" if curve.vary[0] == "L" else "°"
    value = parameter_value(design, curve.vary)
    name = curve.vary.replace(".lo", " lo").replace(".hi", " hi")
    head = f"**{name} = {value:.1f}{unit}**: WF {area:.4f} in {pieces} piece{'s' * (pieces != 1)}"
    x, areas, counts = curve.arrays()
    if len(x) < 2:
        return head + "  \nDrag the slider, or press Sweep, to draw the curve."
    best = int(np.argmax(areas))
    n_best = int(counts[best])
    parts = [
        f"Peak so far {areas[best]:.4f} at {x[best]:.1f}{unit} "
        f"({n_best} piece{'s' * (n_best != 1)})"
    ]
    changes = np.flatnonzero(counts[1:] != counts[:-1])
    for i in changes[:_MAX_TRANSITIONS]:
        a, b = int(counts[i]), int(counts[i + 1])
        parts.append(f"{a} → {b} pieces between {x[i]:.1f}{unit} and {x[i + 1]:.1f}{unit}")
    if len(changes) > _MAX_TRANSITIONS:
        parts.append(f"{len(changes) - _MAX_TRANSITIONS} more changes")
    return head + "  \n" + " · ".join(parts)


def uplot_layout(vary: str, max_pieces: int = 2) -> dict[str, Any]:
    """Series, axes and scales for viser's ``add_uplot`` of WF area and pieces against ``vary``.

    Examples
    --------
    >>> layout = uplot_layout("A3")
    >>> [s["label"] for s in layout["series"]]
    ['A3 half-width a (limits ±a, °)', 'WF area', 'WF pieces']
    """
    label = parameter_label(vary)
    top = float(max(3, max_pieces + 1))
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


# -- the sweep job ------------------------------------------------------------------


class SweepJob:
    """Compute WF over ``values`` of one parameter on a thread, with progress and cancel.

    Parameters
    ----------
    design : Design
        The design whose parameter ``vary`` runs over ``values``.
    vary : str
    values : sequence of float
    on_point : callable(design, area, pieces, fraction)
        Called after every value (on the job's thread).
    on_done : callable(cancelled: bool)
        Called once at the end.
    on_error : callable(message)
        Called instead of ``on_done`` when a value fails (the message names it).
    """

    def __init__(
        self,
        design: Design,
        vary: str,
        values: Sequence[float],
        *,
        on_point: Callable[[Design, float, int, float], None],
        on_done: Callable[[bool], None],
        on_error: Callable[[str], None],
    ) -> None:
        self.vary = _check_parameter(vary)
        self.designs = [with_parameter(design, vary, v) for v in values]
        if not self.designs:
            raise ValueError("values must not be empty")
        self._on_point, self._on_done, self._on_error = on_point, on_done, on_error
        self._cancel = threading.Event()
        self._thread = threading.Thread(target=self._run, name="ftws-sweep", daemon=True)

    def start(self) -> SweepJob:
        """Start the thread; return the job."""
        self._thread.start()
        return self

    def cancel(self) -> None:
        """Stop after the value being computed."""
        self._cancel.set()

    @property
    def running(self) -> bool:
        """Whether the thread is still working."""
        return self._thread.is_alive()

    def join(self, timeout: float | None = None) -> bool:
        """Wait for the job; return whether it finished."""
        self._thread.join(timeout)
        return not self._thread.is_alive()

    def _run(self) -> None:
        n = len(self.designs)
        for i, design in enumerate(self.designs):
            if self._cancel.is_set():
                self._on_done(True)
                return
            try:
                ws = compute(**design.compute_kwargs())  # type: ignore[arg-type]
                area, pieces = ws.area("WF"), ws.components("WF")
            except ValueError as exc:
                value = parameter_value(design, self.vary)
                self._on_error(f"sweep {self.vary} = {value:g}: {exc}")
                return
            except Exception as exc:  # noqa: BLE001 - reported to the user, not raised on a thread
                value = parameter_value(design, self.vary)
                self._on_error(f"sweep {self.vary} = {value:g}: {type(exc).__name__}: {exc}")
                return
            self._on_point(design, area, pieces, (i + 1) / n)
        self._on_done(False)


# -- the optimiser job ----------------------------------------------------------------


@dataclass(frozen=True)
class OptimiseOptions:
    """What the GUI's Optimise button searches (see :func:`ftws.optimize`).

    Attributes
    ----------
    symmetric : bool
        Search ``+-a_i`` per joint.
    connected : bool
        Accept only a WF in one piece.
    optimize_links : bool
        Also search link lengths, their sum held at the current one.
    fixed : tuple of int
        Joints whose current artificial limits are kept.
    seed : int
    maxiter : int
        Generations of differential evolution.
    """

    symmetric: bool = True
    connected: bool = True
    optimize_links: bool = False
    fixed: tuple[int, ...] = ()
    seed: int = 0
    maxiter: int = DEFAULT_MAXITER


def optimise_kwargs(design: Design, options: OptimiseOptions) -> dict[str, Any]:
    """Keyword arguments of :func:`ftws.optimize` for the GUI's design and options.

    Link lengths searched stay inside the GUI's :data:`LINK_RANGE`.

    Examples
    --------
    >>> from ftws.gui_state import PRESETS
    >>> kw = optimise_kwargs(PRESETS["Fig. 1"], OptimiseOptions(fixed=(1,)))
    >>> kw["fixed"], kw["symmetric"], "total_length" in kw
    ({1: (-11.0, 11.0)}, True, False)
    >>> optimise_kwargs(PRESETS["Fig. 1"], OptimiseOptions(fixed=(4,)))
    Traceback (most recent call last):
    ...
    ValueError: fixed: unknown joint 4; valid joints are 1, 2, 3
    """
    for joint in options.fixed:
        if isinstance(joint, bool) or joint not in (1, 2, 3):
            raise ValueError(f"fixed: unknown joint {joint!r}; valid joints are 1, 2, 3")
    physical = None if all(b is None for b in design.physical) else list(design.physical)
    kwargs: dict[str, Any] = {
        "links": design.links,
        "failures": design.failures,
        "physical": physical,
        "symmetric": options.symmetric,
        "connected": options.connected,
        "fixed": {j: design.artificial[j - 1] for j in sorted(set(options.fixed))} or None,
        "optimize_links": options.optimize_links,
        "seed": options.seed,
        "maxiter": options.maxiter,
    }
    if options.optimize_links:
        total = design.reach
        lo, hi = LINK_RANGE
        kwargs["total_length"] = total
        kwargs["bounds"] = {f"L{k}": (lo, min(hi, total)) for k in (1, 2, 3)}
    return kwargs


def design_from_result(design: Design, result: OptimizeResult) -> Design:
    """The GUI design with the optimum's links and artificial limits."""
    return dataclasses.replace(design, links=result.links, artificial=result.artificial)


def _optimise_child(kwargs: dict[str, Any], out: Any, cancel: Any) -> None:
    """Body of the optimiser process: progress and the result go back through ``out``."""
    last = [0.0]

    def progress(fraction: float, best: float) -> bool:
        now = time.monotonic()
        if fraction >= 1.0 or now - last[0] >= _PROGRESS_INTERVAL_S:
            last[0] = now
            out.put(("progress", float(fraction), float(best)))
        return not cancel.is_set()

    try:
        result = optimize(**kwargs, progress=progress)
    except ValueError as exc:
        out.put(("error", str(exc)))
        return
    except Exception as exc:  # noqa: BLE001 - reported to the GUI, not lost in a child
        out.put(("error", f"{type(exc).__name__}: {exc}"))
        return
    out.put(("done", result))


class OptimiseJob:
    """Run :func:`ftws.optimize` in a spawned process; report progress and the result.

    Parameters
    ----------
    kwargs : dict
        Arguments of :func:`ftws.optimize` (e.g. from :func:`optimise_kwargs`),
        without ``progress``.
    on_progress : callable(fraction, best_area)
        Called from the job's monitor thread, at most every 0.1 s.
    on_done : callable(OptimizeResult)
        Called with the result, also after :meth:`cancel` (then
        ``result.stopped`` is True and it holds the best design so far).
    on_error : callable(message)
        Called instead of ``on_done`` for invalid options (the message of
        :func:`ftws.optimize`'s ``ValueError``) or a process that died.
    """

    def __init__(
        self,
        kwargs: dict[str, Any],
        *,
        on_progress: Callable[[float, float], None],
        on_done: Callable[[OptimizeResult], None],
        on_error: Callable[[str], None],
    ) -> None:
        if "progress" in kwargs:
            raise ValueError("kwargs must not hold 'progress'; the job reports progress itself")
        self.kwargs = dict(kwargs)
        self._on_progress, self._on_done, self._on_error = on_progress, on_done, on_error
        ctx = multiprocessing.get_context("spawn")  # fork is unsafe in a threaded server
        self._queue = ctx.Queue()
        self._cancel = ctx.Event()
        self._process = ctx.Process(
            target=_optimise_child,
            args=(self.kwargs, self._queue, self._cancel),
            name="ftws-optimise",
            daemon=True,
        )
        self._monitor = threading.Thread(
            target=self._watch, name="ftws-optimise-watch", daemon=True
        )
        self.cancelled_at: float | None = None

    def start(self) -> OptimiseJob:
        """Start the process and its monitor thread; return the job."""
        self._process.start()
        self._monitor.start()
        return self

    def cancel(self) -> None:
        """Ask the search to stop; it hands back its best design so far."""
        if self.cancelled_at is None:
            self.cancelled_at = time.monotonic()
        self._cancel.set()

    @property
    def running(self) -> bool:
        """Whether the monitor thread is still waiting for the result."""
        return self._monitor.is_alive()

    def join(self, timeout: float | None = None) -> bool:
        """Wait for the job to end; return whether it ended."""
        self._monitor.join(timeout)
        return not self._monitor.is_alive()

    def _watch(self) -> None:
        try:
            self._watch_queue()
        finally:
            self._process.join(1.0)
            if self._process.is_alive():
                self._process.kill()

    def _watch_queue(self) -> None:
        while True:
            try:
                kind, *payload = self._queue.get(timeout=_PROGRESS_INTERVAL_S)
            except queue_module.Empty:
                if not self._process.is_alive():
                    code = self._process.exitcode
                    self._on_error(f"the optimiser process stopped unexpectedly (exit code {code})")
                    return
                if (
                    self.cancelled_at is not None
                    and time.monotonic() - self.cancelled_at > _CANCEL_GRACE_S
                ):
                    self._process.kill()
                    self._on_error("the optimiser did not stop when cancelled and was killed")
                    return
                continue
            if kind == "progress":
                self._on_progress(float(payload[0]), float(payload[1]))
            elif kind == "done":
                self._on_done(payload[0])
                return
            else:
                self._on_error(str(payload[0]))
                return
