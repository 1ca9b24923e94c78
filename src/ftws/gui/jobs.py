"""The design studies' background jobs: Sweep on a thread, Optimise in a process.

* :class:`SweepJob` computes WF over the values of one parameter on a thread,
  with progress and cancel (the GUI feeds the points into its
  :class:`~ftws.gui.studies.AreaCurve`).
* :class:`OptimiseJob` runs :func:`ftws.optimize` in a separate *process*
  (its evaluations are pure Python and would otherwise hold the GIL against
  the GUI's own worker), reports progress through a queue and stops early
  when cancelled, keeping the best design found so far.
  :func:`optimise_kwargs` turns the GUI's :class:`OptimiseOptions` into its arguments.
"""

from __future__ import annotations

import dataclasses
import multiprocessing
import queue as queue_module
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from ..design import DEFAULT_MAXITER, OptimizeResult, optimize
from ..names import FAILURE_TOLERANT, JOINTS
from ..objectives import OBJECTIVES
from ..probabilities import failure_weights
from .constants import LINK_RANGE
from .design import Design, compute_design
from .parameters import parameter, parameter_value, with_parameter

__all__ = [
    "OptimiseJob",
    "OptimiseOptions",
    "SweepJob",
    "design_from_result",
    "optimise_kwargs",
]

#: Seconds between progress messages from the optimiser process.
_PROGRESS_INTERVAL_S = 0.1
#: Seconds a cancelled optimiser gets to hand back its best design before it is killed.
_CANCEL_GRACE_S = 10.0
#: Seconds the monitor waits for the optimiser process to exit after its result.
_EXIT_WAIT_S = 1.0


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
        self.vary = parameter(vary).name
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
                ws = compute_design(design)
                area, pieces = ws.area(FAILURE_TOLERANT), ws.components(FAILURE_TOLERANT)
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
    objective : {"WF", "expected"}
        Maximise WF's area, or the expected area that stays reachable after
        one failure of F (:func:`ftws.tolerance.expected_area`).
    failure_probability : tuple of 3 float, optional
        Each joint's failure probability, for ``objective="expected"``.
    """

    symmetric: bool = True
    connected: bool = True
    optimize_links: bool = False
    fixed: tuple[int, ...] = ()
    seed: int = 0
    maxiter: int = DEFAULT_MAXITER
    objective: str = "WF"
    failure_probability: tuple[float, float, float] | None = None


def optimise_kwargs(design: Design, options: OptimiseOptions) -> dict[str, Any]:
    """Keyword arguments of :func:`ftws.optimize` for the GUI's design and options.

    Link lengths searched stay inside the GUI's :data:`LINK_RANGE`.

    Examples
    --------
    >>> from ftws.gui.presets import PRESETS
    >>> kw = optimise_kwargs(PRESETS["Fig. 1"], OptimiseOptions(fixed=(1,)))
    >>> kw["fixed"], kw["symmetric"], "total_length" in kw
    ({1: (-11.0, 11.0)}, True, False)
    >>> optimise_kwargs(PRESETS["Fig. 1"], OptimiseOptions(fixed=(4,)))
    Traceback (most recent call last):
    ...
    ValueError: fixed: unknown joint 4; valid joints are 1, 2, 3
    >>> kw = optimise_kwargs(PRESETS["Fig. 1"], OptimiseOptions(objective="expected",
    ...                                                          failure_probability=(0.1, 0, 0)))
    >>> kw["objective"], kw["failure_probability"]
    ('expected', (0.1, 0, 0))
    >>> optimise_kwargs(PRESETS["Fig. 1"], OptimiseOptions(objective="expected",
    ...                                                    failure_probability=(0, 0, 0)))
    Traceback (most recent call last):
    ...
    ValueError: failure_probability must be positive for at least one joint of the failure set (1, 2, 3), got (0.0, 0.0, 0.0)
    """  # noqa: E501
    for joint in options.fixed:
        if isinstance(joint, bool) or joint not in JOINTS:
            valid = ", ".join(map(str, JOINTS))
            raise ValueError(f"fixed: unknown joint {joint!r}; valid joints are {valid}")
    if options.objective not in OBJECTIVES:
        raise ValueError(
            f"objective must be one of {', '.join(OBJECTIVES)}, got {options.objective!r}"
        )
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
    if options.objective == "expected":
        # Checked here, before a process starts: the message names the field.
        failure_weights(design.failures, options.failure_probability)
        kwargs["objective"] = "expected"
        kwargs["failure_probability"] = options.failure_probability
    if options.optimize_links:
        total = design.reach
        lo, hi = LINK_RANGE
        kwargs["total_length"] = total
        kwargs["bounds"] = {f"L{k}": (lo, min(hi, total)) for k in JOINTS}
    return kwargs


def design_from_result(design: Design, result: OptimizeResult) -> Design:
    """The GUI design with the optimum's links and artificial limits."""
    return dataclasses.replace(design, links=result.links, artificial=result.artificial)


def _optimise_child(
    kwargs: dict[str, Any], out: Any, cancel: Any, run: Callable[..., OptimizeResult] = optimize
) -> None:
    """Body of the optimiser process: progress and the result go back through ``out``."""
    last = [0.0]

    def progress(fraction: float, best: float) -> bool:
        now = time.monotonic()
        if fraction >= 1.0 or now - last[0] >= _PROGRESS_INTERVAL_S:
            last[0] = now
            out.put(("progress", float(fraction), float(best)))
        return not cancel.is_set()

    try:
        result = run(**kwargs, progress=progress)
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
    run : callable, optional
        The search to run, a module-level function taking ``kwargs`` and
        ``progress`` as :func:`ftws.optimize` does (default); e.g.
        :func:`ftws.design_for_task` for the Task folder.
    """

    def __init__(
        self,
        kwargs: dict[str, Any],
        *,
        on_progress: Callable[[float, float], None],
        on_done: Callable[[OptimizeResult], None],
        on_error: Callable[[str], None],
        run: Callable[..., OptimizeResult] = optimize,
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
            args=(self.kwargs, self._queue, self._cancel, run),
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
            self._process.join(_EXIT_WAIT_S)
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
