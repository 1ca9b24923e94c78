"""Running the cells of a design atlas: tasks, workers, the atlas file, faults.

:func:`ftws.atlas` describes what each cell computes; this module runs the
cells. :func:`run_cells` submits cell ``(i, j)`` once its warm-start
neighbours ``(i - 1, j)`` and ``(i, j - 1)`` (:func:`warm_start_neighbours`)
are finished, so a cell's inputs never depend on the order in which cells
finish or on the number of workers; cells of one anti-diagonal ``i + j = k``
run in parallel. :class:`CellRunner` puts the cells on a local process pool
(spawned), on a :class:`concurrent.futures.Executor`, or on a Dask cluster
(``distributed``, imported only then). :func:`run_cell` is the function the
workers run. :class:`AtlasFile` is the JSON-lines file of a run: a header
line with the atlas's parameters, then one line per finished cell, flushed
and synced as it finishes.

**Faults.** A cell that raises, or whose worker process dies, is retried
once and then recorded as failed with its message; the run goes on. After
a worker death the local pool is renewed and the cells that were running
with the dead one are rerun one at a time, so that only a cell that kills
its worker when running alone is blamed.

**Test hook.** The environment variable :data:`FAULT_ENV`
(``FTWS_ATLAS_FAULT``) injects faults inside :func:`run_cell`:
``"raise@1,2"`` makes cell ``(1, 2)`` raise ``RuntimeError`` on every
attempt, ``"exit@1,2"`` makes its worker process exit (``os._exit``; only
on a process pool: in a thread it would end the whole process), and
``"raise-first@1,2"`` / ``"exit-first@1,2"`` do so on the first attempt
only; faults are separated by ``;``. Workers read it when they run a cell
(a spawned pool inherits the environment of the process that starts it).
"""

from __future__ import annotations

import concurrent.futures as cf
import json
import math
import os
import time
import warnings
from collections import deque
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .optimizer import optimize

__all__ = [
    "ATLAS_FORMAT",
    "DEFAULT_CONNECT_TIMEOUT",
    "FAULT_ENV",
    "HEADER_DEFAULTS",
    "AtlasCell",
    "AtlasFile",
    "CellRunner",
    "CellTask",
    "check_atlas_header",
    "read_atlas_lines",
    "run_cell",
    "run_cells",
    "warm_start_neighbours",
]

#: Version of the atlas file format (the header's ``"ftws_atlas"`` field).
ATLAS_FORMAT = 1
#: Seconds to wait for a Dask scheduler to answer before giving up.
DEFAULT_CONNECT_TIMEOUT = 5.0
#: Environment variable of the fault-injection test hook (see the module docstring).
FAULT_ENV = "FTWS_ATLAS_FAULT"
#: Header fields that files written before them lack, and what such a file means by them.
HEADER_DEFAULTS: Mapping[str, Any] = {"objective": "WF", "failure_probability": None}

# Attempts per cell: the first run and one retry.
_ATTEMPTS = 2
# Exit status of a worker killed by the "exit" fault hook.
_FAULT_EXIT_STATUS = 70
_FAULT_KINDS = ("raise", "exit", "raise-first", "exit-first")

Pair = tuple[float, float]
Index = tuple[int, int]
#: progress(done, total, best_score) -> False to stop.
Progress = Callable[[int, int, "float | None"], object]


# -- records --------------------------------------------------------------------
@dataclass(frozen=True)
class AtlasCell:
    """One cell of an :class:`Atlas`: the best design found for one pair of proportions.

    Attributes
    ----------
    index : tuple of 2 int
        ``(i, j)``: the positions of ``l2_ratio`` and ``l3_ratio`` in the grid.
    l2_ratio, l3_ratio : float
        The proportions ``l2/l1`` and ``l3/l1``.
    links : tuple of 3 floats
        Link lengths, summing to the atlas's total length.
    artificial : tuple of 3 pairs, or None
        Best artificial limits ``(lo, hi)`` per joint, in degrees; None for a
        failed cell.
    area : float
        Exact WF area of this design (``ftws.compute`` gives exactly this
        number), whatever the atlas's objective; NaN for a failed cell.
    pieces : int
        Number of pieces of WF (0 for a failed cell).
    success : bool
        Whether the search found an acceptable design (with ``connected``,
        one whose WF is in one piece or empty), as in
        :class:`ftws.OptimizeResult`.
    evaluations : int
        Number of distinct designs evaluated.
    seconds : float
        Wall time of the cell's search (of its last attempt).
    seed : int
        The seed of the cell's search.
    started_from : tuple of index pairs
        The neighbours whose optima started the search (warm starts).
    error : str or None
        Why the cell failed (after its retry), or None.
    score : float
        The objective's value for this design, as :attr:`ftws.OptimizeResult.score`:
        ``area`` for ``"WF"``, the expected surviving area for ``"expected"``
        (``ws.expected_area(p)``); NaN for a failed cell. Left out, it is
        ``area`` (the WF objective's value, as in files written before scores).
    """

    index: Index
    l2_ratio: float
    l3_ratio: float
    links: tuple[float, float, float]
    artificial: tuple[Pair, Pair, Pair] | None
    area: float
    pieces: int
    success: bool
    evaluations: int
    seconds: float
    seed: int
    started_from: tuple[Index, ...] = ()
    error: str | None = None
    score: float = math.nan

    def __post_init__(self) -> None:
        if math.isnan(self.score) and not math.isnan(self.area):
            object.__setattr__(self, "score", self.area)

    @property
    def failed(self) -> bool:
        """Whether the cell's search raised or its worker died (twice)."""
        return self.error is not None

    def to_dict(self) -> dict[str, Any]:
        """The cell as plain data, ready for JSON (a NaN area becomes None)."""
        return {
            "index": list(self.index),
            "l2_ratio": self.l2_ratio,
            "l3_ratio": self.l3_ratio,
            "links": list(self.links),
            "artificial": None if self.artificial is None else [list(p) for p in self.artificial],
            "area": None if math.isnan(self.area) else self.area,
            "pieces": self.pieces,
            "success": self.success,
            "evaluations": self.evaluations,
            "seconds": self.seconds,
            "seed": self.seed,
            "started_from": [list(ij) for ij in self.started_from],
            "error": self.error,
            "score": None if math.isnan(self.score) else self.score,
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> AtlasCell:
        """Build a cell from :meth:`to_dict`'s plain data.

        Raises
        ------
        ValueError
            For missing or malformed fields.

        Examples
        --------
        >>> cell = AtlasCell.from_dict({"index": [0, 1], "l2_ratio": 1, "l3_ratio": 2,
        ...     "links": [0.75, 0.75, 1.5], "artificial": None, "area": None, "pieces": 0,
        ...     "success": False, "evaluations": 0, "seconds": 0.0, "seed": 7,
        ...     "error": "RuntimeError: boom"})
        >>> cell.failed, cell.area
        (True, nan)
        """
        try:
            art = data["artificial"]
            area = data["area"]
            score = data.get("score")  # files written before scores: the area (WF)
            return cls(
                index=(int(data["index"][0]), int(data["index"][1])),
                l2_ratio=float(data["l2_ratio"]),
                l3_ratio=float(data["l3_ratio"]),
                links=tuple(float(v) for v in data["links"]),  # type: ignore[arg-type]
                artificial=None if art is None else tuple((float(lo), float(hi)) for lo, hi in art),  # type: ignore[arg-type]
                area=math.nan if area is None else float(area),
                pieces=int(data["pieces"]),
                success=bool(data["success"]),
                evaluations=int(data["evaluations"]),
                seconds=float(data["seconds"]),
                seed=int(data["seed"]),
                started_from=tuple((int(a), int(b)) for a, b in data.get("started_from", ())),
                error=None if data.get("error") is None else str(data["error"]),
                score=math.nan if score is None else float(score),
            )
        except (KeyError, TypeError, ValueError, IndexError) as exc:
            raise ValueError(f"malformed atlas cell {dict(data)!r}: {exc!r}") from None


# -- the cell function (runs in the workers) --------------------------------------------
@dataclass(frozen=True)
class CellTask:
    """Everything one cell's search needs; picklable, so it can go to any worker."""

    index: Index
    l2_ratio: float
    l3_ratio: float
    links: tuple[float, float, float]
    failures: tuple[int, ...]
    physical: tuple[Pair | None, Pair | None, Pair | None] | None
    symmetric: bool
    connected: bool
    seed: int
    maxiter: int
    popsize: int
    polish_evals: int
    initial: tuple[tuple[Pair, Pair, Pair], ...]
    started_from: tuple[Index, ...]
    attempt: int
    objective: str = "WF"
    failure_probability: tuple[float, float, float] | None = None


def _injected_fault(index: Index, attempt: int) -> str | None:
    """The fault :data:`FAULT_ENV` asks for at this cell and attempt, if any."""
    spec = os.environ.get(FAULT_ENV, "").strip()
    for item in filter(None, (s.strip() for s in spec.split(";"))):
        kind, _, where = item.partition("@")
        try:
            at = tuple(int(v) for v in where.split(","))
        except ValueError:
            at = ()
        if kind not in _FAULT_KINDS or len(at) != 2:
            raise ValueError(
                f"{FAULT_ENV}: expected KIND@I,J with KIND one of {', '.join(_FAULT_KINDS)}, "
                f"got {item!r}"
            )
        if at == index and (not kind.endswith("-first") or attempt == 1):
            return kind.removesuffix("-first")
    return None


def run_cell(task: CellTask) -> AtlasCell:
    """Search one cell (in a worker process, thread or Dask worker)."""
    fault = _injected_fault(task.index, task.attempt)
    if fault == "exit":
        os._exit(_FAULT_EXIT_STATUS)
    if fault == "raise":
        raise RuntimeError(f"fault injected by {FAULT_ENV} at cell {task.index}")
    start = time.perf_counter()
    result = optimize(
        task.links,
        task.failures,
        task.physical,
        symmetric=task.symmetric,
        connected=task.connected,
        seed=task.seed,
        maxiter=task.maxiter,
        popsize=task.popsize,
        polish_evals=task.polish_evals,
        initial=task.initial or None,
        objective=task.objective,
        failure_probability=task.failure_probability,
    )
    return AtlasCell(
        index=task.index,
        l2_ratio=task.l2_ratio,
        l3_ratio=task.l3_ratio,
        links=task.links,
        artificial=result.artificial,
        area=result.area,
        pieces=result.components,
        success=result.success,
        evaluations=result.evaluations,
        seconds=time.perf_counter() - start,
        seed=task.seed,
        started_from=task.started_from,
        score=result.score,
    )


# -- the out file ------------------------------------------------------------------------
def check_atlas_header(data: object) -> dict[str, Any]:
    """Check that ``data`` (a parsed JSON value) is an atlas header of a format this ftws reads.

    Raises
    ------
    ValueError
        For anything else, saying what was found.

    Examples
    --------
    >>> check_atlas_header({"ftws_atlas": 1})
    {'ftws_atlas': 1}
    >>> check_atlas_header({"ftws_atlas": 99})
    Traceback (most recent call last):
    ...
    ValueError: atlas format 99 is not supported (this ftws reads 1)
    """
    if not isinstance(data, dict) or "ftws_atlas" not in data:
        kind = type(data).__name__
        raise ValueError(f'not an ftws atlas: expected a JSON object with "ftws_atlas", got {kind}')
    if data["ftws_atlas"] != ATLAS_FORMAT:
        raise ValueError(
            f"atlas format {data['ftws_atlas']!r} is not supported (this ftws reads {ATLAS_FORMAT})"
        )
    return data


def read_atlas_lines(path: Path) -> tuple[dict[str, Any] | None, dict[Index, AtlasCell], int]:
    """Header, cells by index, and the byte length of the file's complete lines.

    A last line without its newline, or that is not valid JSON, was cut off by
    a killed run: it is left out (with a warning), and the returned length
    ends before it so that appending can overwrite it.
    """
    data = path.read_bytes()
    keep = len(data)
    lines = data.split(b"\n")
    if lines and lines[-1] == b"":
        lines.pop()
    header: dict[str, Any] | None = None
    cells: dict[Index, AtlasCell] = {}
    offset = 0
    for number, raw in enumerate(lines, start=1):
        last = number == len(lines)
        complete = offset + len(raw) < len(data)  # followed by a newline
        try:
            if not complete:
                raise ValueError("no newline at the end")
            record = json.loads(raw)
        except ValueError as exc:
            if last:
                warnings.warn(
                    f"{os.fspath(path)!r}: ignoring its truncated last line {number} ({exc})",
                    RuntimeWarning,
                    stacklevel=3,
                )
                keep = offset
                break
            raise ValueError(
                f"{os.fspath(path)!r} line {number} is not valid JSON ({exc}); only the last line "
                "of an atlas file may be cut off"
            ) from None
        if number == 1:
            try:
                header = check_atlas_header(record)
            except ValueError as exc:
                raise ValueError(f"{os.fspath(path)!r}: {exc}") from None
        else:
            if not isinstance(record, dict):
                raise ValueError(f"{os.fspath(path)!r} line {number} is not an atlas cell")
            cell = AtlasCell.from_dict(record)
            cells[cell.index] = cell
        offset += len(raw) + 1
    return header, cells, keep


def _differences(found: Mapping[str, Any], wanted: Mapping[str, Any]) -> list[str]:
    out = []
    for key in wanted:
        value = found.get(key, HEADER_DEFAULTS.get(key))
        if value != wanted[key]:
            out.append(f"{key}={value!r} in the file, {wanted[key]!r} now")
    return out


class AtlasFile:
    """The JSON-lines file of a run: opened for appending, one synced line per cell.

    Parameters
    ----------
    path : Path
        The file. A missing or empty one gets ``header`` as its first line; an
        existing one must have been made with the same parameters (every key
        of ``header``; a key it lacks has its :data:`HEADER_DEFAULTS` value),
        and its cells are read into :attr:`cells` (a
        truncated last line is dropped, with a warning, and overwritten).
    header : dict
        The atlas's parameters as plain data.

    Raises
    ------
    ValueError
        For an existing file of another atlas (naming every difference), or
        one that is not an atlas file.
    """

    def __init__(self, path: Path, header: dict[str, Any]) -> None:
        self.path = path
        self.cells: dict[Index, AtlasCell] = {}
        keep = 0
        if path.exists() and path.stat().st_size > 0:
            found, self.cells, keep = read_atlas_lines(path)
            if found is None:  # only a truncated header line: start afresh
                keep = 0
            else:
                diff = _differences(found, header)
                if diff:
                    raise ValueError(
                        f"out file {os.fspath(path)!r} holds an atlas made with other parameters "
                        f"({'; '.join(diff)}): use another file, or the same parameters to resume"
                    )
        self.stream = open(path, "r+b" if path.exists() else "wb")  # noqa: SIM115
        self.stream.truncate(keep)
        self.stream.seek(keep)
        if keep == 0:
            self.cells = {}
            self.write(header)

    def write(self, record: Mapping[str, Any]) -> None:
        """Append one JSON line, flushed and synced to disk before returning."""
        self.stream.write(json.dumps(record).encode() + b"\n")
        self.stream.flush()
        os.fsync(self.stream.fileno())

    def close(self) -> None:
        """Close the file."""
        self.stream.close()


# -- executors ---------------------------------------------------------------------------
class CellRunner:
    """Submits cell tasks to the chosen executor; renews the local pool when a worker dies.

    Parameters
    ----------
    executor : None, Executor, str or distributed.Client
        None for a local pool of ``workers`` spawned processes; an executor,
        used as it is; a Dask scheduler address, connected to within
        ``connect_timeout`` seconds; or a ``distributed.Client``.
    workers : int or None
        Cells run at once (:attr:`capacity`): by default the CPU count, or a
        Dask cluster's number of threads.
    connect_timeout : float
        Seconds to wait for a scheduler given by address.

    Raises
    ------
    ConnectionError
        When no scheduler answers in time.
    ImportError
        When a scheduler is asked for and ``distributed`` is not installed.
    TypeError
        For an ``executor`` of another kind.
    """

    def __init__(
        self,
        executor: object,
        workers: int | None,
        connect_timeout: float,
    ) -> None:
        self.own_pool = False
        self.client: Any = None
        self.close_client = isinstance(executor, str)
        self.workers = workers
        if executor is None:
            self.own_pool = True
            self.executor: cf.Executor = self._new_pool()
        elif isinstance(executor, cf.Executor):
            self.executor = executor
        elif isinstance(executor, str) or _is_dask_client(executor):
            self.client = _dask_client(executor, connect_timeout)
            try:
                self.executor = self.client.get_executor(pure=False)
                if not self.client.nthreads():
                    warnings.warn(
                        f"the Dask cluster of {self.client.scheduler.address} has no workers "
                        "yet: the cells wait until one joins (dask worker ADDRESS)",
                        RuntimeWarning,
                        stacklevel=3,
                    )
            except BaseException:
                self.close()
                raise
        else:
            raise TypeError(
                "executor must be None (a local process pool), a concurrent.futures.Executor, "
                f"a Dask scheduler address or a distributed.Client; got {executor!r}"
            )

    @property
    def capacity(self) -> int:
        """How many cells to keep running.

        ``workers`` when given; else the CPU count, or the Dask cluster's
        threads at this moment (workers may join or leave during a run).
        """
        if self.workers is not None:
            return self.workers
        if self.client is not None:
            return max(sum(self.client.nthreads().values()), 1)
        return os.cpu_count() or 1

    def _new_pool(self) -> cf.Executor:
        import multiprocessing

        # spawn, as the GUI's optimiser does: fork is unsafe in a threaded process.
        ctx = multiprocessing.get_context("spawn")
        return cf.ProcessPoolExecutor(max_workers=self.capacity, mp_context=ctx)

    def submit(self, task: CellTask) -> cf.Future[AtlasCell]:
        """Start :func:`run_cell` on ``task``.

        A pool found broken gives a future failed with its error, so that the
        scheduler handles it as it does a worker death during a cell (once for
        every cell of that pool; renewing here would cancel new cells then).
        """
        try:
            return self.executor.submit(run_cell, task)
        except cf.BrokenExecutor as exc:
            future: cf.Future[AtlasCell] = cf.Future()
            future.set_exception(exc)
            return future

    def renew(self) -> None:
        """Replace a broken local pool; a broken executor of the caller's is an error."""
        if not self.own_pool:
            raise RuntimeError(
                "the executor broke (a worker died) and is not ours to renew; the finished cells "
                "are kept in out, so run again to resume"
            )
        self.executor.shutdown(wait=True, cancel_futures=True)
        self.executor = self._new_pool()

    def close(self) -> None:
        """Shut the local pool down, or close a client this runner connected."""
        if self.own_pool:
            self.executor.shutdown(wait=True, cancel_futures=True)
        if self.client is not None and self.close_client:
            self.client.close()


def _is_dask_client(obj: object) -> bool:
    """Whether ``obj`` is a ``distributed.Client`` (without importing distributed)."""
    return type(obj).__module__.startswith("distributed") and hasattr(obj, "get_executor")


def _dask_client(executor: object, connect_timeout: float) -> Any:
    """The given client, or a new one connected to the scheduler at address ``executor``."""
    if not isinstance(executor, str):
        return executor
    try:
        from distributed import Client
    except ImportError:
        raise ImportError(
            f"a Dask scheduler ({executor!r}) needs the optional dependency distributed: "
            "pip install 'ftws[distributed]'"
        ) from None
    try:
        return Client(executor, timeout=connect_timeout, set_as_default=False)
    except ValueError as exc:
        raise ValueError(f"scheduler address {executor!r}: {exc}") from None
    except OSError as exc:
        raise ConnectionError(
            f"no Dask scheduler answered at {executor!r} within {connect_timeout:g} s ({exc}); "
            "start one with `dask scheduler`, or check the address and the port"
        ) from None


# -- the scheduler ----------------------------------------------------------------------
def warm_start_neighbours(index: Index) -> tuple[Index, ...]:
    """The cells whose optima warm-start ``index``, in order: (i - 1, j), (i, j - 1).

    Examples
    --------
    >>> warm_start_neighbours((2, 1)), warm_start_neighbours((0, 0))
    (((1, 1), (2, 0)), ())
    """
    i, j = index
    return tuple(c for c in ((i - 1, j), (i, j - 1)) if c[0] >= 0 and c[1] >= 0)


def _failed_cell(task: CellTask, message: str) -> AtlasCell:
    return AtlasCell(
        index=task.index,
        l2_ratio=task.l2_ratio,
        l3_ratio=task.l3_ratio,
        links=task.links,
        artificial=None,
        area=math.nan,
        pieces=0,
        success=False,
        evaluations=0,
        seconds=0.0,
        seed=task.seed,
        started_from=task.started_from,
        error=message,
        score=math.nan,
    )


def _error_text(exc: BaseException) -> str:
    return " ".join(f"{type(exc).__name__}: {exc}".split())


def run_cells(
    shape: tuple[int, int],
    done: dict[Index, AtlasCell],
    runner: CellRunner,
    make_task: Callable[[Index, tuple[AtlasCell, ...], int], CellTask],
    record: Callable[[AtlasCell], None],
    progress: Progress | None = None,
    neighbours: Callable[[Index], tuple[Index, ...]] = warm_start_neighbours,
) -> bool:
    """Run every cell of the grid not in ``done``, each once its warm-start neighbours are done.

    Parameters
    ----------
    shape : (n2, n3)
        The grid.
    done : dict index -> AtlasCell
        Finished cells (for instance from a resumed file); every cell is added
        to it as it finishes.
    runner : CellRunner
        Where the cells run.
    make_task : callable(index, starts, attempt) -> CellTask
        The task of a cell, given its finished neighbours with a design (in
        :func:`warm_start_neighbours` order) and its attempt (1, 2, ...).
    record : callable(AtlasCell)
        Called with every finished cell (failed ones too), in this process.
    progress : callable(done, total, best_score), optional
        Called at the start and after every finished cell, with the best
        successful cell's score so far (None before any); returning False
        stops the run (the running cells are finished first).
    neighbours : callable(index) -> indices
        The cells a cell waits for and starts from (:func:`warm_start_neighbours`;
        ``lambda index: ()`` for independent cells).

    Returns
    -------
    bool
        False when ``progress`` stopped the run.
    """
    n2, n3 = shape
    total = n2 * n3
    # Waiting cells in wavefront order (anti-diagonals): the order only decides
    # which ready cell goes first, never a cell's inputs.
    waiting = sorted(
        ((i, j) for i in range(n2) for j in range(n3) if (i, j) not in done),
        key=lambda c: (c[0] + c[1], c[0]),
    )
    in_flight: dict[cf.Future[AtlasCell], CellTask] = {}
    failures: dict[Index, int] = {}
    submissions: dict[Index, int] = {}
    isolate: deque[Index] = deque()  # cells to rerun alone after a worker death
    stopped = False

    def best_score() -> float | None:
        scores = [c.score for c in done.values() if c.success and not c.failed]
        return max(scores) if scores else None

    def report() -> None:
        nonlocal stopped
        if progress is not None and progress(len(done), total, best_score()) is False:
            stopped = True

    def submit(index: Index) -> None:
        submissions[index] = submissions.get(index, 0) + 1
        starts = tuple(
            done[nb] for nb in neighbours(index) if nb in done and done[nb].artificial is not None
        )
        task = make_task(index, starts, submissions[index])
        in_flight[runner.submit(task)] = task

    def finish(cell: AtlasCell) -> None:
        done[cell.index] = cell
        record(cell)
        report()

    def failed_attempt(task: CellTask, message: str, *, blamed: bool, died: bool) -> None:
        """Count a failed attempt (when the cell is to blame), then retry or give up.

        A cell retried after a worker death runs alone, so that a second death
        is its own; a cell retried after an exception goes first in the queue.
        """
        if blamed:
            failures[task.index] = failures.get(task.index, 0) + 1
        if failures.get(task.index, 0) >= _ATTEMPTS:
            finish(_failed_cell(task, f"{message} (attempt {task.attempt}, after a retry)"))
        elif died:
            isolate.append(task.index)
        else:
            waiting.insert(0, task.index)

    report()
    while True:
        if not stopped:
            if isolate:
                if not in_flight:
                    submit(isolate.popleft())
            else:
                while len(in_flight) < runner.capacity:
                    ready = next(
                        (c for c in waiting if all(nb in done for nb in neighbours(c))),
                        None,
                    )
                    if ready is None:
                        break
                    waiting.remove(ready)
                    submit(ready)
        if not in_flight:
            break
        finished, _ = cf.wait(in_flight, return_when=cf.FIRST_COMPLETED)
        if any(isinstance(f.exception(), cf.BrokenExecutor) for f in finished):
            # A worker died and took the pool with it: every running cell fails
            # soon with the same error. Keep the ones that finished first.
            cf.wait(in_flight)
            finished = set(in_flight)
        died = []
        for future in sorted(finished, key=lambda f: in_flight[f].index):
            task = in_flight.pop(future)
            exc = future.exception()
            if exc is None:
                finish(future.result())
            elif isinstance(exc, cf.BrokenExecutor):
                died.append(task)
            else:
                # An exception of the cell itself: it alone is to blame.
                failed_attempt(task, _error_text(exc), blamed=True, died=False)
        if died:
            runner.renew()
            message = "the worker process died (BrokenProcessPool)"
            for task in died:
                # Only a cell that was running alone is known to have killed its
                # worker; the others are rerun one at a time to find out.
                failed_attempt(task, message, blamed=len(died) == 1, died=True)
    # The first waiting cell in wavefront order always has its neighbours done.
    assert stopped or not (waiting or isolate), "cells left unscheduled"
    return not stopped
