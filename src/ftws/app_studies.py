"""The GUI's "Design studies" panel: WF area against a parameter, Sweep and Optimise.

Used by :class:`ftws.app.Session`; like the rest of the GUI it only reads
handles, calls the pure logic of :mod:`ftws.gui_studies` and writes handles.
It does not import viser: it builds its controls on the session's target.

* The plot shows WF's area (and its number of pieces, dashed, on the right
  axis) against the parameter being dragged: every computed frame adds a
  point, so the curve fills in as the user drags; **Sweep** computes the
  whole range on a thread.
* **Optimise** runs :func:`ftws.optimize` in a separate process with a
  progress bar and **Cancel**, then moves the sliders to the optimum.
"""

from __future__ import annotations

import threading
import time
from typing import TYPE_CHECKING, Any

from . import gui_studies as st
from .design import OptimizeResult
from .gui_state import Design, Frame, clamp_design
from .robot import N_JOINTS

if TYPE_CHECKING:  # pragma: no cover
    from .app import Session

__all__ = ["StudiesPanel"]

#: Dropdown entry that makes the plot follow the slider being dragged.
FOLLOW = "the slider you drag"


def _fmt_limits(artificial: tuple[tuple[float, float], ...]) -> str:
    return ", ".join(f"A{k + 1} = [{lo:.2f}, {hi:.2f}]°" for k, (lo, hi) in enumerate(artificial))


class StudiesPanel:
    """The controls, plot and background jobs of one session's design studies.

    Parameters
    ----------
    session : Session
        The owner: its lock, design, submit and status line are used.
    """

    def __init__(self, session: Session) -> None:
        self.session = session
        self.curve = st.AreaCurve()
        self._shown_generation = -1
        self._scales: dict[str, Any] = {}
        self._last_design: Design | None = None
        self._last_wf: tuple[float, int] = (0.0, 0)
        self.sweep_job: st.SweepJob | None = None
        self.optimise_job: st.OptimiseJob | None = None
        #: The last optimiser result (also a cancelled one), for tests and the status line.
        self.last_result: OptimizeResult | None = None
        self._job_lock = threading.Lock()
        self._build()

    # -- controls ----------------------------------------------------------------------
    def _build(self) -> None:
        gui = self.session.target.gui
        with gui.add_folder("Design studies"):
            layout = st.uplot_layout(self.curve.vary)
            empty = st.AreaCurve().arrays()
            self.gui_plot = gui.add_uplot(
                empty,
                layout["series"],
                axes=layout["axes"],
                scales=layout["scales"],
                title="WF area",
                aspect=1.4,
            )
            self.gui_story = gui.add_markdown("Drag a slider to plot WF's area against it.")
            self.gui_vary = gui.add_dropdown(
                "Plot against", (FOLLOW, *st.PARAMETERS), initial_value=FOLLOW
            )
            self.gui_vary.on_update(self._on_vary)
            self.gui_sweep = gui.add_button("Sweep", hint="Compute WF over the whole range")
            self.gui_sweep.on_click(lambda event: self.start_sweep())
            with gui.add_folder("Optimise", expand_by_default=False):
                self.gui_symmetric = gui.add_checkbox("Symmetric limits ±a", True)
                self.gui_connected = gui.add_checkbox("WF in one piece", True)
                self.gui_links = gui.add_checkbox("Also link lengths (same total)", False)
                self.gui_fixed = [
                    gui.add_checkbox(f"Keep A{k + 1} as it is", False) for k in range(N_JOINTS)
                ]
                self.gui_seed = gui.add_number("Seed", 0, min=0, max=2**31 - 1, step=1)
                self.gui_maxiter = gui.add_slider(
                    "Generations", 1, 60, 1, st.OptimiseOptions().maxiter
                )
                self.gui_optimise = gui.add_button(
                    "Optimise", hint="Search artificial limits that maximise WF's area"
                )
                self.gui_optimise.on_click(lambda event: self.start_optimise())
            self.gui_job = gui.add_markdown("", visible=False)
            self.gui_progress = gui.add_progress_bar(0.0, visible=False)
            self.gui_cancel = gui.add_button("Cancel", visible=False, color="red")
            self.gui_cancel.on_click(lambda event: self.cancel())

    def options(self) -> st.OptimiseOptions:
        """The Optimise options the controls show."""
        return st.OptimiseOptions(
            symmetric=bool(self.gui_symmetric.value),
            connected=bool(self.gui_connected.value),
            optimize_links=bool(self.gui_links.value),
            fixed=tuple(k + 1 for k, box in enumerate(self.gui_fixed) if box.value),
            seed=int(self.gui_seed.value),
            maxiter=int(self.gui_maxiter.value),
        )

    def _on_vary(self, event: Any) -> None:
        choice = str(event.target.value)
        with self.session._lock:
            self.curve.set_follow(None if choice == FOLLOW else choice)
            design, (area, pieces) = self._last_design, self._last_wf
            if design is not None:
                self.curve.observe(design, area, pieces)
                self._show(design, area, pieces)

    # -- the curve -----------------------------------------------------------------------
    def on_frame(self, frame: Frame) -> None:
        """Add a computed frame to the curve (called by the session under its lock)."""
        design = frame.design
        ws = frame.workspace
        area, pieces = ws.area("WF"), ws.components("WF")
        dragged = (
            None if self._last_design is None else st.changed_parameter(self._last_design, design)
        )
        self.curve.observe(design, area, pieces, dragged=dragged)
        self._last_design, self._last_wf = design, (area, pieces)
        self._show(design, area, pieces)

    def _show(self, design: Design, area: float, pieces: int) -> None:
        x, areas, counts = self.curve.arrays()
        layout = st.uplot_layout(self.curve.vary, int(counts.max()) if len(counts) else 0)
        if self._shown_generation != self.curve.generation:
            self.gui_plot.series = layout["series"]
            self.gui_plot.axes = layout["axes"]
            self._shown_generation = self.curve.generation
        scales = layout["scales"]
        if scales != self._scales:
            self.gui_plot.scales = scales
            self._scales = scales
        self.gui_plot.data = (x, areas, counts)
        self.gui_plot.title = f"WF area against {self.curve.vary}"
        self.gui_story.content = st.curve_summary(self.curve, design, area, pieces)

    # -- jobs ----------------------------------------------------------------------------
    def busy(self) -> bool:
        """Whether a sweep or an optimisation is running."""
        jobs = (self.sweep_job, self.optimise_job)
        return any(job is not None and job.running for job in jobs)

    def _job_started(self, text: str) -> None:
        self.gui_job.content = text
        self.gui_job.visible = True
        self.gui_progress.value = 0.0
        self.gui_progress.visible = True
        self.gui_cancel.visible = True
        self.gui_sweep.disabled = True
        self.gui_optimise.disabled = True

    def _job_ended(self, text: str) -> None:
        self.gui_job.content = text
        self.gui_progress.visible = False
        self.gui_cancel.visible = False
        self.gui_sweep.disabled = False
        self.gui_optimise.disabled = False

    def start_sweep(self) -> st.SweepJob | None:
        """Start a sweep of the plotted parameter over its range (None if a job runs)."""
        with self._job_lock:
            if self.busy():
                return None
            with self.session._lock:
                design, vary = self.session.design, self.curve.vary
                values = st.sweep_grid(design, vary)
                self._job_started(f"Sweeping {vary} over {values[0]:g} … {values[-1]:g}…")
            job = st.SweepJob(
                design,
                vary,
                values,
                on_point=self._sweep_point,
                on_done=self._sweep_done,
                on_error=self._job_error,
            )
            self.sweep_job = job
            return job.start()

    def _sweep_point(self, design: Design, area: float, pieces: int, fraction: float) -> None:
        with self.session._lock:
            self.gui_progress.value = round(100.0 * fraction, 1)
            job = self.sweep_job
            if job is None or self.curve.vary != job.vary or not self.curve.accepts(design):
                return  # the user moved on to another design: keep its curve clean
            self.curve.observe(design, area, pieces)
            last = self._last_design
            if last is not None:
                self._show(last, *self._last_wf)

    def _sweep_done(self, cancelled: bool) -> None:
        with self.session._lock:
            n = len(self.curve)
            self._job_ended(f"Sweep {'cancelled' if cancelled else 'done'}: {n} points.")

    def _job_error(self, message: str) -> None:
        with self.session._lock:
            self._job_ended(f"⚠ **{message}**")

    def start_optimise(self) -> st.OptimiseJob | None:
        """Start the optimiser on the current design and options (None if a job runs)."""
        with self._job_lock:
            if self.busy():
                return None
            with self.session._lock:
                design = self.session.design
                try:
                    kwargs = st.optimise_kwargs(design, self.options())
                except ValueError as exc:
                    self._job_ended(f"⚠ **Optimise:** {exc}")
                    self.gui_job.visible = True
                    return None
                self._job_started("Optimising: starting the search process…")
                self._optimise_from = design
                self._optimise_t0 = time.perf_counter()
            job = st.OptimiseJob(
                kwargs,
                on_progress=self._optimise_progress,
                on_done=self._optimise_done,
                on_error=self._job_error,
            )
            self.optimise_job = job
            return job.start()

    def _optimise_progress(self, fraction: float, best: float) -> None:
        with self.session._lock:
            elapsed = time.perf_counter() - self._optimise_t0
            self.gui_progress.value = round(100.0 * min(max(fraction, 0.0), 1.0), 1)
            self.gui_job.content = (
                f"Optimising: {100 * fraction:.0f} % · best WF so far {best:.4f} · {elapsed:.0f} s"
            )

    def _optimise_done(self, result: OptimizeResult) -> None:
        self.last_result = result
        head = (
            f"WF {result.area:.4f} in {result.components} piece"
            f"{'s' * (result.components != 1)} with {_fmt_limits(result.artificial)}"
        )
        if result.links != self._optimise_from.links:
            head += ", L = " + ", ".join(f"{v:.3f}" for v in result.links)
        done = f"{result.evaluations} designs in {result.seconds:.1f} s"
        if result.stopped:
            with self.session._lock:
                self._job_ended(f"Cancelled after {done}. Best so far: {head}. Sliders unchanged.")
            return
        if not result.success:
            with self.session._lock:
                self._job_ended(f"No design with WF in one piece was found ({done}).")
            return
        with self.session._lock:
            design, note = clamp_design(st.design_from_result(self.session.design, result))
            self._job_ended(f"Optimum ({done}): {head}. {note}".strip())
            self.session._submit(design, f"Optimum applied: {head}.", time.perf_counter())

    def cancel(self) -> None:
        """Cancel the running sweep or optimisation."""
        for job in (self.sweep_job, self.optimise_job):
            if job is not None and job.running:
                job.cancel()
        with self.session._lock:
            self.gui_job.content = "Cancelling…"

    def close(self) -> None:
        """Cancel any job (the tab closed)."""
        for job in (self.sweep_job, self.optimise_job):
            if job is not None and job.running:
                job.cancel()
