"""The GUI's "Design studies" panel: WF area against a parameter, Sweep and Optimise.

A panel of :class:`ftws.app.Session`, used through
:class:`ftws.gui.session.SessionInterface` only. It reads handles, calls the
pure logic of :mod:`ftws.gui.studies`, :mod:`ftws.gui.jobs` and
:mod:`ftws.gui.texts`, and writes handles.

* The plot shows WF's area (and its number of pieces, dashed, on the right
  axis) against the parameter being dragged: every computed frame adds a
  point, so the curve fills in as the user drags; **Sweep** computes the
  whole range on a thread.
* **Optimise** runs :func:`ftws.optimize` in a separate process with a
  progress bar and **Cancel**, then moves the sliders to the optimum.
* **Atlas** (a folder of its own, :mod:`ftws.app_atlas`) loads an atlas file,
  shows its heat map and loads a cell's design.
"""

from __future__ import annotations

import threading
import time
from typing import Any

from .app_atlas import AtlasPanel
from .design import OptimizeResult
from .gui import texts
from .gui.constants import MAX_GENERATIONS, MAX_SEED
from .gui.design import Design, clamp_design
from .gui.frame import Frame
from .gui.jobs import OptimiseJob, OptimiseOptions, SweepJob, design_from_result, optimise_kwargs
from .gui.parameters import PARAMETERS, changed_parameter, sweep_grid
from .gui.session import SessionInterface
from .gui.studies import AreaCurve, uplot_layout
from .names import FAILURE_TOLERANT, JOINTS

__all__ = ["StudiesPanel"]

#: Width over height of the plot.
_PLOT_ASPECT = 1.4


class StudiesPanel:
    """The controls, plot and background jobs of one session's design studies.

    Parameters
    ----------
    session : SessionInterface
        The owner: its GUI, lock, design and submit are used; it sends every frame.
    """

    def __init__(self, session: SessionInterface) -> None:
        self.session = session
        self.curve = AreaCurve()
        self._shown_generation = -1
        self._scales: dict[str, Any] = {}
        self._last_design: Design | None = None
        self._last_wf: tuple[float, int] = (0.0, 0)
        self.sweep_job: SweepJob | None = None
        self.optimise_job: OptimiseJob | None = None
        #: The last optimiser result (also a cancelled one), for tests and the status line.
        self.last_result: OptimizeResult | None = None
        self._optimise_from: Design | None = None
        self._optimise_t0 = 0.0
        self._job_lock = threading.Lock()
        self._build()
        session.subscribe(self.on_frame)

    # -- controls ----------------------------------------------------------------------
    def _build(self) -> None:
        gui = self.session.gui
        with gui.add_folder("Design studies"):
            layout = uplot_layout(self.curve.vary)
            empty = AreaCurve().arrays()
            self.gui_plot = gui.add_uplot(
                empty,
                layout["series"],
                axes=layout["axes"],
                scales=layout["scales"],
                title="WF area",
                aspect=_PLOT_ASPECT,
            )
            self.gui_story = gui.add_markdown(texts.STUDIES_PROMPT)
            self.gui_vary = gui.add_dropdown(
                "Plot against", (texts.FOLLOW, *PARAMETERS), initial_value=texts.FOLLOW
            )
            self.gui_vary.on_update(self._on_vary)
            self.gui_sweep = gui.add_button("Sweep", hint="Compute WF over the whole range")
            self.gui_sweep.on_click(lambda event: self.start_sweep())
            with gui.add_folder("Optimise", expand_by_default=False):
                self.gui_symmetric = gui.add_checkbox("Symmetric limits ±a", True)
                self.gui_connected = gui.add_checkbox("WF in one piece", True)
                self.gui_links = gui.add_checkbox("Also link lengths (same total)", False)
                self.gui_fixed = [gui.add_checkbox(f"Keep A{j} as it is", False) for j in JOINTS]
                self.gui_objective = gui.add_dropdown(
                    "Objective",
                    tuple(texts.OPTIMISE_OBJECTIVES),
                    hint="Maximise WF's area, or the expected area that stays reachable "
                    "after one failure (with the tolerance map's probabilities p1-p3)",
                )
                self.gui_seed = gui.add_number("Seed", 0, min=0, max=MAX_SEED, step=1)
                self.gui_maxiter = gui.add_slider(
                    "Generations", 1, MAX_GENERATIONS, 1, OptimiseOptions().maxiter
                )
                self.gui_optimise = gui.add_button(
                    "Optimise", hint="Search artificial limits that maximise the objective"
                )
                self.gui_optimise.on_click(lambda event: self.start_optimise())
            self.gui_job = gui.add_markdown("", visible=False)
            self.gui_progress = gui.add_progress_bar(0.0, visible=False)
            self.gui_cancel = gui.add_button("Cancel", visible=False, color="red")
            self.gui_cancel.on_click(lambda event: self.cancel())
            #: Load an atlas file, see its heat map, load a cell's design.
            self.atlas = AtlasPanel(self.session)

    def options(self) -> OptimiseOptions:
        """The Optimise options the controls show."""
        return OptimiseOptions(
            symmetric=bool(self.gui_symmetric.value),
            connected=bool(self.gui_connected.value),
            optimize_links=bool(self.gui_links.value),
            fixed=tuple(j for j, box in zip(JOINTS, self.gui_fixed) if box.value),
            seed=int(self.gui_seed.value),
            maxiter=int(self.gui_maxiter.value),
            objective=texts.OPTIMISE_OBJECTIVES[str(self.gui_objective.value)],
            failure_probability=self.session.failure_probability,
        )

    def _on_vary(self, event: Any) -> None:
        self.plot_against(str(event.target.value))

    def plot_against(self, choice: str) -> None:
        """Pin the plot to parameter ``choice``, or follow the dragged slider (:data:`FOLLOW`)."""
        with self.session.locked():
            self.curve.set_follow(None if choice == texts.FOLLOW else choice)
            design, (area, pieces) = self._last_design, self._last_wf
            if design is not None:
                self.curve.observe(design, area, pieces)
                self._show(design, area, pieces)

    # -- the curve -----------------------------------------------------------------------
    def on_frame(self, frame: Frame) -> None:
        """Add a computed frame to the curve (the session calls it under its lock)."""
        design = frame.design
        ws = frame.workspace
        area, pieces = ws.area(FAILURE_TOLERANT), ws.components(FAILURE_TOLERANT)
        dragged = (
            None if self._last_design is None else changed_parameter(self._last_design, design)
        )
        self.curve.observe(design, area, pieces, dragged=dragged)
        self._last_design, self._last_wf = design, (area, pieces)
        self._show(design, area, pieces)

    def _show(self, design: Design, area: float, pieces: int) -> None:
        x, areas, counts = self.curve.arrays()
        layout = uplot_layout(self.curve.vary, int(counts.max()) if len(counts) else 0)
        if self._shown_generation != self.curve.generation:
            self.gui_plot.series = layout["series"]
            self.gui_plot.axes = layout["axes"]
            self._shown_generation = self.curve.generation
        scales = layout["scales"]
        if scales != self._scales:
            self.gui_plot.scales = scales
            self._scales = scales
        self.gui_plot.data = (x, areas, counts)
        self.gui_plot.title = texts.plot_title(self.curve.vary)
        self.gui_story.content = texts.curve_summary(self.curve, design, area, pieces)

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

    def start_sweep(self) -> SweepJob | None:
        """Start a sweep of the plotted parameter over its range (None if a job runs)."""
        with self._job_lock:
            if self.busy():
                return None
            with self.session.locked():
                design, vary = self.session.design, self.curve.vary
                values = sweep_grid(design, vary)
                self._job_started(texts.sweep_started(vary, values))
            job = SweepJob(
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
        with self.session.locked():
            self.gui_progress.value = round(100.0 * fraction, 1)
            job = self.sweep_job
            if job is None or self.curve.vary != job.vary or not self.curve.accepts(design):
                return  # the user moved on to another design: keep its curve clean
            self.curve.observe(design, area, pieces)
            last = self._last_design
            if last is not None:
                self._show(last, *self._last_wf)

    def _sweep_done(self, cancelled: bool) -> None:
        with self.session.locked():
            self._job_ended(texts.sweep_ended(cancelled, len(self.curve)))

    def _job_error(self, message: str) -> None:
        with self.session.locked():
            self._job_ended(texts.job_failed(message))

    def start_optimise(self) -> OptimiseJob | None:
        """Start the optimiser on the current design and options (None if a job runs)."""
        with self._job_lock:
            if self.busy():
                return None
            with self.session.locked():
                design = self.session.design
                try:
                    kwargs = optimise_kwargs(design, self.options())
                except ValueError as exc:
                    self._job_ended(texts.optimise_invalid(exc))
                    self.gui_job.visible = True
                    return None
                self._job_started(texts.OPTIMISE_STARTING)
                self._optimise_from = design
                self._optimise_t0 = time.perf_counter()
            job = OptimiseJob(
                kwargs,
                on_progress=self._optimise_progress,
                on_done=self._optimise_done,
                on_error=self._job_error,
            )
            self.optimise_job = job
            return job.start()

    def _optimise_progress(self, fraction: float, best: float) -> None:
        with self.session.locked():
            elapsed = time.perf_counter() - self._optimise_t0
            self.gui_progress.value = round(100.0 * min(max(fraction, 0.0), 1.0), 1)
            job = self.optimise_job
            objective = "WF" if job is None else str(job.kwargs.get("objective", "WF"))
            self.gui_job.content = texts.optimise_progress(fraction, best, elapsed, objective)

    def _optimise_done(self, result: OptimizeResult) -> None:
        self.last_result = result
        start = self._optimise_from
        assert start is not None  # set by start_optimise before the job starts
        summary = texts.optimum_summary(result, start.links)
        if result.stopped or not result.success:
            with self.session.locked():
                self._job_ended(texts.optimise_ended(result, summary))
            return
        with self.session.locked():
            design, note = clamp_design(design_from_result(self.session.design, result))
            self._job_ended(texts.optimise_ended(result, summary, note))
            self.session.submit(design, texts.optimum_applied(summary))

    def cancel(self) -> None:
        """Cancel the running sweep or optimisation."""
        for job in (self.sweep_job, self.optimise_job):
            if job is not None and job.running:
                job.cancel()
        with self.session.locked():
            self.gui_job.content = texts.CANCELLING

    def close(self) -> None:
        """Cancel any job (the tab closed)."""
        for job in (self.sweep_job, self.optimise_job):
            if job is not None and job.running:
                job.cancel()
