"""The design atlas: the best WF over a grid of link proportions at a fixed total length.

:func:`atlas` runs one :func:`ftws.optimize` per cell of a grid of
proportions ``(l2/l1, l3/l1)``, with the links scaled to a fixed total
length, and returns an :class:`Atlas`: per cell (:class:`AtlasCell`) the
best artificial limits, WF's area and pieces, the objective's ``score``,
whether the search succeeded, its cost. The objective is WF's area
(``objective="WF"``) or the expected area that survives one failure
(``objective="expected"`` with ``failure_probability``), as in
:func:`ftws.optimize`. :func:`atlas_figure` draws the heat map of the score.
The cells run on a local process pool (default), on any
:class:`concurrent.futures.Executor`, or on a Dask ``distributed`` cluster
(optional extra ``ftws[distributed]``, imported only when a scheduler address
or a client is given); :mod:`ftws.atlas_run` runs them, resumes a file and
survives faults.

**Determinism.** Cell ``(i, j)`` (``i`` indexes ``l2/l1``, ``j`` indexes
``l3/l1``) starts its search from the optima of its finished neighbours
``(i - 1, j)`` and ``(i, j - 1)``, in that order (``optimize(initial=...)``),
with the seed ``SeedSequence([seed, i, j])``, and is started only when both
neighbours are finished: whatever the number of workers, or the order in
which cells finish, every cell gets the same inputs, so the same arguments
give the same atlas. Cells of one anti-diagonal ``i + j = k`` depend only on
earlier ones and run in parallel; the longest chain of dependent cells is
``n2 + n3 - 1`` long, so about ``n2 * n3 / (n2 + n3 - 1)`` cells run at once
on average. With ``warm_start=False`` the cells are independent (any number
of workers keeps busy) and still deterministic.

Angles are in degrees, as in :func:`ftws.optimize`. matplotlib is imported
inside :func:`atlas_figure` only.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from .atlas_run import (
    ATLAS_FORMAT,
    DEFAULT_CONNECT_TIMEOUT,
    FAULT_ENV,
    HEADER_DEFAULTS,
    AtlasCell,
    AtlasFile,
    CellRunner,
    CellTask,
    Progress,
    check_atlas_header,
    read_atlas_lines,
    run_cells,
    warm_start_neighbours,
)
from .objectives import OBJECTIVES
from .optimizer import DEFAULT_MAXITER, DEFAULT_POLISH_EVALS, DEFAULT_POPSIZE, optimize
from .probabilities import check_failure_probability
from .robot import N_JOINTS
from .workspace import Workspace, compute

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "ATLAS_FORMAT",
    "DEFAULT_CONNECT_TIMEOUT",
    "FAULT_ENV",
    "OBJECTIVES",
    "Atlas",
    "AtlasCell",
    "atlas",
    "atlas_figure",
]

# The objectives an atlas maximises are optimize's named ones (OBJECTIVES, imported
# above): "WF" and "expected". What their scores are called in figures and texts:
_SCORE_LABELS = {"WF": "WF area", "expected": "expected area"}

# Heat map: colour of failed and unfinished cells, and of the optimum's star;
# atlases up to this many values per axis get each cell's area printed in it.
_MAX_LABELLED = 12
_GREY = "#d0d0d0"
_BEST_COLOR = "#E69F00"

Pair = tuple[float, float]
Index = tuple[int, int]


# -- the record -------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Atlas:
    """The best design per pair of link proportions, from :func:`atlas`.

    Attributes
    ----------
    total_length : float
        Sum of the link lengths of every cell.
    l2_ratio, l3_ratio : (lo, hi, n)
        The grids of ``l2/l1`` and ``l3/l1``: ``n`` evenly spaced values.
    failures : tuple of int
        The failure set.
    physical : tuple of 3 (pair or None), or None
        Physical limits in degrees, as searched inside.
    symmetric, connected : bool
        The search options of :func:`ftws.optimize`.
    objective : str
        What each cell's search maximised, as in :func:`ftws.optimize`:
        ``"WF"`` (WF's area) or ``"expected"`` (the expected area that
        survives one failure); a file without it is ``"WF"``.
    seed, maxiter, popsize, polish_evals : int
        The search settings (``seed`` of the whole atlas).
    warm_start : bool
        Whether each cell started from its neighbours' optima.
    failure_probability : tuple of 3 floats, or None
        ``p_i`` per joint for ``objective="expected"`` (checked); None for ``"WF"``.
    cells : tuple of AtlasCell
        The finished cells, sorted by index; fewer than ``n2 * n3`` when the
        run was stopped or is still being resumed (see :attr:`complete`).
    """

    total_length: float
    l2_ratio: tuple[float, float, int]
    l3_ratio: tuple[float, float, int]
    failures: tuple[int, ...]
    physical: tuple[Pair | None, Pair | None, Pair | None] | None
    symmetric: bool
    connected: bool
    objective: str
    seed: int
    maxiter: int
    popsize: int
    polish_evals: int
    warm_start: bool = True
    failure_probability: tuple[float, float, float] | None = None
    cells: tuple[AtlasCell, ...] = field(default=())

    # -- the grid --
    @property
    def l2_values(self) -> tuple[float, ...]:
        """The values of ``l2/l1`` (grid axis 0)."""
        return _grid_values(self.l2_ratio)

    @property
    def l3_values(self) -> tuple[float, ...]:
        """The values of ``l3/l1`` (grid axis 1)."""
        return _grid_values(self.l3_ratio)

    @property
    def shape(self) -> tuple[int, int]:
        """``(n2, n3)``: the number of values of ``l2/l1`` and of ``l3/l1``."""
        return (int(self.l2_ratio[2]), int(self.l3_ratio[2]))

    @property
    def complete(self) -> bool:
        """Whether every cell of the grid is finished (failed cells included)."""
        return len(self.cells) == self.shape[0] * self.shape[1]

    @property
    def failed(self) -> tuple[AtlasCell, ...]:
        """The cells recorded as failed."""
        return tuple(c for c in self.cells if c.failed)

    def cell(self, i: int, j: int) -> AtlasCell | None:
        """The cell at grid index ``(i, j)``, or None when it is not finished."""
        for c in self.cells:
            if c.index == (i, j):
                return c
        return None

    @property
    def score_label(self) -> str:
        """What the cells' ``score`` is, in words: ``"WF area"`` or ``"expected area"``."""
        return _SCORE_LABELS.get(self.objective, self.objective)

    def best(self) -> AtlasCell | None:
        """The successful cell with the largest score (the first by index on ties), or None.

        The score is the objective's value: WF's area for ``"WF"``.
        """
        found = [c for c in self.cells if c.success and not c.failed]
        if not found:
            return None
        return max(found, key=lambda c: (c.score, -c.index[0], -c.index[1]))

    def cell_at(self, l2_ratio: float, l3_ratio: float) -> AtlasCell | None:
        """The cell whose heat-map square holds the point ``(l2_ratio, l3_ratio)``.

        Parameters
        ----------
        l2_ratio, l3_ratio : float
            A point of the heat map (for instance where it was clicked).

        Returns
        -------
        AtlasCell or None
            The cell with the nearest grid values, or None when the point lies
            outside the grid's squares or that cell is not finished.

        Raises
        ------
        ValueError
            For a NaN or infinite coordinate.

        Examples
        --------
        >>> a = Atlas.from_json('{"ftws_atlas": 1, "total_length": 3, "l2_ratio": [1, 2, 2],'
        ...     ' "l3_ratio": [1, 1, 1], "cells": []}')
        >>> a.cell_at(1.2, 1.0) is None  # inside the grid, not computed
        True
        """
        i = _nearest(self.l2_values, _finite(l2_ratio, "l2_ratio"))
        j = _nearest(self.l3_values, _finite(l3_ratio, "l3_ratio"))
        return None if i is None or j is None else self.cell(i, j)

    def grid(self, name: str = "area") -> npt.NDArray[np.float64]:
        """One field of every cell as an array of shape ``(n2, n3)``.

        Parameters
        ----------
        name : str
            ``"area"`` (WF's), ``"score"`` (the objective's), ``"pieces"``,
            ``"success"``, ``"evaluations"`` or ``"seconds"``.

        Returns
        -------
        ndarray, shape (n2, n3)
            Indexed ``[i, j]`` like the cells; NaN where a cell is not
            finished, and for ``"area"``, ``"score"`` and ``"pieces"`` where
            it failed.

        Examples
        --------
        >>> a = Atlas.from_json('{"ftws_atlas": 1, "total_length": 3, "l2_ratio": [1, 2, 2],'
        ...     ' "l3_ratio": [1, 1, 1], "cells": []}')
        >>> a.grid("area").shape
        (2, 1)
        >>> a.grid("colour")  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        ValueError: grid name must be one of area, score, ..., seconds; got 'colour'
        """
        names = ("area", "score", "pieces", "success", "evaluations", "seconds")
        if name not in names:
            raise ValueError(f"grid name must be one of {', '.join(names)}; got {name!r}")
        out = np.full(self.shape, np.nan)
        for c in self.cells:
            if c.failed and name in ("area", "score", "pieces"):
                continue
            out[c.index] = float(getattr(c, name))
        return out

    def workspace(self, cell: AtlasCell) -> Workspace:
        """Compute every region of a cell's design (its links and best limits).

        Raises
        ------
        ValueError
            For a failed cell (it has no design).
        """
        if cell.artificial is None:
            raise ValueError(f"cell {cell.index} failed and has no design: {cell.error}")
        return compute(cell.links, cell.artificial, self.physical, self.failures)

    def figure(self, *, title: str | None = None) -> Figure:
        """The heat map of the best score; see :func:`atlas_figure`."""
        return atlas_figure(self, title=title)

    # -- plain data --
    def params(self) -> dict[str, Any]:
        """The atlas's parameters as plain data (the header line of its file)."""
        return {
            "ftws_atlas": ATLAS_FORMAT,
            "total_length": self.total_length,
            "l2_ratio": list(self.l2_ratio),
            "l3_ratio": list(self.l3_ratio),
            "failures": list(self.failures),
            "physical": None
            if self.physical is None
            else [None if p is None else list(p) for p in self.physical],
            "symmetric": self.symmetric,
            "connected": self.connected,
            "objective": self.objective,
            "seed": self.seed,
            "maxiter": self.maxiter,
            "popsize": self.popsize,
            "polish_evals": self.polish_evals,
            "warm_start": self.warm_start,
            "failure_probability": None
            if self.failure_probability is None
            else list(self.failure_probability),
        }

    def to_json(self) -> str:
        """The atlas as one JSON document: the parameters and a list ``"cells"``."""
        return json.dumps({**self.params(), "cells": [c.to_dict() for c in self.cells]})

    @classmethod
    def from_json(cls, text: str) -> Atlas:
        """Read :meth:`to_json`'s document.

        Missing search settings take :func:`atlas`'s defaults (a document
        without ``"objective"`` is a WF atlas, without probabilities).

        Raises
        ------
        ValueError
            For text that is not an atlas document.

        Examples
        --------
        >>> a = Atlas.from_json('{"ftws_atlas": 1, "total_length": 3, "l2_ratio": [1, 2, 2],'
        ...     ' "l3_ratio": [1, 1, 1], "cells": []}')
        >>> a.l2_values, a.complete
        ((1.0, 2.0), False)
        >>> Atlas.from_json("[]")
        Traceback (most recent call last):
        ...
        ValueError: not an ftws atlas: expected a JSON object with "ftws_atlas", got list
        """
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise ValueError(f"not an ftws atlas: invalid JSON ({exc})") from None
        header = check_atlas_header(data)
        cells = data.get("cells", [])
        if not isinstance(cells, list):
            raise ValueError(f'atlas "cells" must be a list, got {type(cells).__name__}')
        return _atlas_from_header(header, [AtlasCell.from_dict(c) for c in cells])

    @classmethod
    def from_jsonl(cls, path: str | os.PathLike[str]) -> Atlas:
        """Read an atlas file written by :func:`atlas` with ``out=path`` (JSON lines).

        A truncated last line (a run killed while writing) is ignored with a
        warning; a file still being written gives the cells finished so far.

        Raises
        ------
        ValueError
            For a file without an atlas header, or a malformed line other than
            the last.
        OSError
            When the file cannot be read.
        """
        header, cells, _ = read_atlas_lines(Path(path))
        if header is None:
            raise ValueError(f"{os.fspath(path)!r} is empty, not an ftws atlas file")
        return _atlas_from_header(header, list(cells.values()))

    def to_csv(self) -> str:
        """The cells as CSV text: one row per cell, limits in degrees, empty fields when failed.

        Examples
        --------
        >>> a = Atlas.from_json('{"ftws_atlas": 1, "total_length": 3, "l2_ratio": [1, 1, 1],'
        ...     ' "l3_ratio": [1, 1, 1], "cells": []}')
        >>> a.to_csv().splitlines()[0][:40]
        'i,j,l2_ratio,l3_ratio,l1,l2,l3,A1_lo,A1_'
        """
        fields = ["i", "j", "l2_ratio", "l3_ratio", "l1", "l2", "l3"]
        fields += [f"A{k}_{end}" for k in range(1, N_JOINTS + 1) for end in ("lo", "hi")]
        fields += ["area", "score", "pieces", "success", "evaluations", "seconds", "seed"]
        fields += ["error"]
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(fields)
        for c in self.cells:
            limits: list[object] = (
                [""] * (2 * N_JOINTS)
                if c.artificial is None
                else [v for pair in c.artificial for v in pair]
            )
            writer.writerow(
                [
                    *c.index,
                    repr(c.l2_ratio),
                    repr(c.l3_ratio),
                    *(repr(v) for v in c.links),
                    *(repr(v) if isinstance(v, float) else v for v in limits),
                    "" if c.failed else repr(c.area),
                    "" if c.failed else repr(c.score),
                    c.pieces,
                    int(c.success),
                    c.evaluations,
                    f"{c.seconds:.3f}",
                    c.seed,
                    c.error or "",
                ]
            )
        return buffer.getvalue()


# -- validation and the grid ----------------------------------------------------------
def _finite(value: object, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be a number, got {value!r}")
    out = float(value)
    if not math.isfinite(out):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    return out


def _check_ratio(value: object, name: str) -> tuple[float, float, int]:
    """Check ``(lo, hi, n)``: positive finite ratios ``lo <= hi``, an integer ``n >= 1``."""
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence | np.ndarray):
        raise ValueError(f"{name} must be (lo, hi, n), got {value!r}")
    if len(value) != 3:
        raise ValueError(f"{name} must be (lo, hi, n), got {value!r}")
    lo = _finite(value[0], f"{name} lo")
    hi = _finite(value[1], f"{name} hi")
    n = value[2]
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"{name}: n must be an integer >= 1, got {n!r}")
    if lo <= 0.0 or hi <= 0.0:
        raise ValueError(f"{name}: ratios must be positive, got lo={lo!r}, hi={hi!r}")
    if lo > hi:
        raise ValueError(f"{name}: lo must be <= hi, got lo={lo!r}, hi={hi!r}")
    if (n == 1) != (lo == hi):
        rule = "n = 1 needs lo == hi" if n == 1 else "lo == hi needs n = 1"
        raise ValueError(f"{name}: {rule} (one value), got lo={lo!r}, hi={hi!r}, n={n!r}")
    return lo, hi, int(n)


def _grid_values(ratio: tuple[float, float, int]) -> tuple[float, ...]:
    lo, hi, n = ratio
    return tuple(float(v) for v in np.linspace(lo, hi, int(n)))


def _nearest(values: Sequence[float], x: float) -> int | None:
    """Index of the value nearest ``x``, or None outside the heat map's squares."""
    edges = _edges(values)
    if not edges[0] <= x <= edges[-1]:
        return None
    return int(np.argmin(np.abs(np.asarray(values, dtype=float) - x)))


def _cell_links(total: float, r2: float, r3: float) -> tuple[float, float, float]:
    """Links ``total * (1, r2, r3) / (1 + r2 + r3)``."""
    scale = total / (1.0 + r2 + r3)
    return (scale, scale * r2, scale * r3)


def _no_neighbours(index: Index) -> tuple[Index, ...]:
    """No warm starts: every cell is independent."""
    return ()


def _cell_seed(seed: int, index: Index) -> int:
    """A seed for cell ``index``, independent of the other cells' and of the worker."""
    return int(np.random.SeedSequence([seed, index[0], index[1]]).generate_state(1)[0])


def _atlas_from_header(header: Mapping[str, Any], cells: Sequence[AtlasCell]) -> Atlas:
    try:
        physical = header.get("physical")
        probability = header.get("failure_probability", HEADER_DEFAULTS["failure_probability"])
        l2 = _check_ratio(list(header["l2_ratio"]), "l2_ratio")
        l3 = _check_ratio(list(header["l3_ratio"]), "l3_ratio")
        out = Atlas(
            total_length=float(header["total_length"]),
            l2_ratio=l2,
            l3_ratio=l3,
            failures=tuple(int(k) for k in header.get("failures", (1, 2, 3))),
            physical=None
            if physical is None
            else tuple(None if p is None else (float(p[0]), float(p[1])) for p in physical),  # type: ignore[arg-type]
            symmetric=bool(header.get("symmetric", True)),
            connected=bool(header.get("connected", True)),
            objective=str(header.get("objective", HEADER_DEFAULTS["objective"])),
            seed=int(header.get("seed", 0)),
            maxiter=int(header.get("maxiter", DEFAULT_MAXITER)),
            popsize=int(header.get("popsize", DEFAULT_POPSIZE)),
            polish_evals=int(header.get("polish_evals", DEFAULT_POLISH_EVALS)),
            warm_start=bool(header.get("warm_start", True)),
            failure_probability=None
            if probability is None
            else (float(probability[0]), float(probability[1]), float(probability[2])),
        )
    except (KeyError, TypeError, IndexError) as exc:
        raise ValueError(f"malformed atlas header {dict(header)!r}: {exc!r}") from None
    n2, n3 = out.shape
    by_index: dict[Index, AtlasCell] = {}
    for c in cells:
        if not (0 <= c.index[0] < n2 and 0 <= c.index[1] < n3):
            raise ValueError(f"atlas cell index {c.index} is outside the {n2} x {n3} grid")
        by_index[c.index] = c  # a later record of a cell replaces an earlier one
    return replace(out, cells=tuple(by_index[k] for k in sorted(by_index)))


# -- the run ----------------------------------------------------------------------
def atlas(
    total_length: float,
    l2_ratio: Sequence[float] = (0.3, 3.0, 10),
    l3_ratio: Sequence[float] = (0.3, 3.0, 10),
    failures: Sequence[int] = (1, 2, 3),
    physical: Sequence[Sequence[float] | None] | None = None,
    symmetric: bool = True,
    connected: bool = True,
    objective: str = "WF",
    seed: int = 0,
    executor: object = None,
    workers: int | None = None,
    out: str | os.PathLike[str] | None = None,
    progress: Progress | None = None,
    *,
    failure_probability: Sequence[float] | None = None,
    maxiter: int = DEFAULT_MAXITER,
    popsize: int = DEFAULT_POPSIZE,
    polish_evals: int = DEFAULT_POLISH_EVALS,
    warm_start: bool = True,
    connect_timeout: float = DEFAULT_CONNECT_TIMEOUT,
) -> Atlas:
    """Optimise the artificial limits over a grid of link proportions at a fixed total length.

    Cell ``(i, j)`` is one :func:`ftws.optimize` (with this ``objective`` and
    ``failure_probability``) of the links
    ``total_length * (1, r2, r3) / (1 + r2 + r3)`` with ``r2`` the ``i``-th
    value of ``l2_ratio`` and ``r3`` the ``j``-th of ``l3_ratio``, warm-started
    from the optima of cells ``(i - 1, j)`` and ``(i, j - 1)``, with a seed
    derived from ``(seed, i, j)``: the same arguments give the same atlas
    whatever the executor and the number of workers (see the module
    docstring).

    Parameters
    ----------
    total_length : float
        Sum of the three link lengths, positive.
    l2_ratio, l3_ratio : (lo, hi, n)
        ``n`` evenly spaced values of ``l2/l1`` and of ``l3/l1`` from ``lo``
        to ``hi`` (positive; ``n = 1`` with ``lo == hi`` for one value).
    failures, physical, symmetric, connected
        As in :func:`ftws.optimize` (physical limits in degrees).
    objective : {"WF", "expected"}
        What each cell maximises, as in :func:`ftws.optimize`: ``"WF"``,
        WF's exact area; ``"expected"``, the expected area that stays
        reachable after one joint of F fails, ``sum_i w_i area(W0 & W_i)``
        (``ws.expected_area(failure_probability)``), which needs
        ``failure_probability``. Every cell records WF's ``area`` and the
        objective's ``score`` (equal for ``"WF"``).
    seed : int
        Seed of the whole atlas, ``>= 0``.
    executor : None, Executor, str or distributed.Client
        None: a local pool of ``workers`` processes (spawned, so scripts
        calling this need an ``if __name__ == "__main__":`` guard). A
        :class:`concurrent.futures.Executor`: used as it is, with at most
        ``workers`` cells at a time. A string: the address of a Dask
        scheduler (``"tcp://HOST:8786"``), connected to within
        ``connect_timeout`` seconds (needs ``ftws[distributed]``). A
        ``distributed.Client``: its cluster.
    workers : int, optional
        Cells run at once: the local pool's size (default: the CPU count),
        or the limit on an executor or cluster (default: the CPU count, or
        the cluster's threads).
    out : path, optional
        JSON-lines file the cells are appended to as they finish; an
        existing file of the same atlas is resumed.
    progress : callable(done, total, best_score), optional
        Called at the start (``done`` counts the cells already in ``out``)
        and after every finished cell, with the best successful score so far
        (WF's area for ``"WF"``; None before any). Returning ``False`` stops the run: no new cell
        starts, the running ones are finished and recorded.
    failure_probability : sequence of 3 floats, optional
        ``p_i`` per joint, in ``[0, 1]``, for ``objective="expected"`` only;
        checked as :func:`ftws.optimize` checks it (the same messages), and
        kept in the file's header.
    maxiter, popsize, polish_evals : int
        The search settings of every cell (:func:`ftws.optimize`); small
        values give a quick, coarse atlas.
    warm_start : bool
        Start each cell from its neighbours' optima (so a cell waits for
        them: on an ``n x n`` grid about ``n / 2`` cells can run at once on
        average). ``False`` makes the cells independent, for clusters with
        more workers than that; the atlas is deterministic either way.
    connect_timeout : float
        Seconds to wait for a Dask scheduler given by address.

    Returns
    -------
    Atlas
        Every cell (failed ones recorded with their message); incomplete
        only when ``progress`` stopped the run.

    Raises
    ------
    ValueError
        For a non-positive ``total_length``, malformed ratios (``n < 1``,
        ratios ``<= 0``, ``lo > hi``), an unknown ``objective``,
        ``"expected"`` without ``failure_probability`` (or probabilities
        with ``"WF"``), bad probabilities (negative, NaN, above 1, all zero
        over F, not one per joint), a bad ``seed`` or ``workers``, any input
        :func:`ftws.optimize` refuses, a malformed scheduler address, or an
        ``out`` file of another atlas (another objective or probabilities
        included: the message names the field).
    ConnectionError
        When no Dask scheduler answers at the address within ``connect_timeout``.
    ImportError
        When a scheduler is given and ``distributed`` is not installed.
    TypeError
        For an ``executor`` of another kind.

    Examples
    --------
    >>> from concurrent.futures import ThreadPoolExecutor
    >>> with ThreadPoolExecutor(1) as pool:  # one cell, a tiny search, in this process
    ...     a = atlas(3.0, (1, 1, 1), (1, 1, 1), executor=pool, maxiter=0, popsize=2,
    ...               polish_evals=0)
    >>> a.cells[0].links, a.complete
    ((1.0, 1.0, 1.0), True)
    >>> with ThreadPoolExecutor(1) as pool:  # the expected surviving area instead of WF's
    ...     e = atlas(3.0, (1, 1, 1), (1, 1, 1), objective="expected",
    ...               failure_probability=(0.5, 0.3, 0.2), executor=pool, maxiter=0, popsize=2,
    ...               polish_evals=0)
    >>> e.objective, e.cells[0].score >= e.cells[0].area  # WF lies in every W0 & W_i
    ('expected', True)
    >>> atlas(3.0, l2_ratio=(0.3, 3.0, 0))
    Traceback (most recent call last):
    ...
    ValueError: l2_ratio: n must be an integer >= 1, got 0
    """
    total = _finite(total_length, "total_length")
    if total <= 0.0:
        raise ValueError(f"total_length must be positive, got {total!r}")
    l2 = _check_ratio(l2_ratio, "l2_ratio")
    l3 = _check_ratio(l3_ratio, "l3_ratio")
    if not isinstance(objective, str) or objective not in OBJECTIVES:
        raise ValueError(f"objective must be one of {', '.join(OBJECTIVES)}; got {objective!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
    if workers is not None and (
        isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1
    ):
        raise ValueError(f"workers must be None or an integer >= 1, got {workers!r}")
    timeout = _finite(connect_timeout, "connect_timeout")
    if timeout <= 0.0:
        raise ValueError(f"connect_timeout must be positive, got {timeout!r}")
    if progress is not None and not callable(progress):
        raise ValueError(f"progress must be callable(done, total, best_score), got {progress!r}")
    # Check the rest exactly as every cell will: optimize the first cell's robot,
    # stopping at its first evaluation (its checks all come before it).
    probe = optimize(
        _cell_links(total, l2[0], l3[0]),
        failures,
        physical,
        symmetric=bool(symmetric),
        connected=bool(connected),
        maxiter=maxiter,
        popsize=popsize,
        polish_evals=polish_evals,
        progress=lambda fraction, best: False,
        objective=objective,
        failure_probability=failure_probability,
    )
    probability = (
        None
        if failure_probability is None
        else check_failure_probability(failure_probability, probe.failures)
    )
    spec = Atlas(
        total_length=total,
        l2_ratio=l2,
        l3_ratio=l3,
        failures=probe.failures,
        physical=probe.physical,
        symmetric=bool(symmetric),
        connected=bool(connected),
        objective=objective,
        seed=int(seed),
        maxiter=int(maxiter),
        popsize=int(popsize),
        polish_evals=int(polish_evals),
        warm_start=bool(warm_start),
        failure_probability=probability,
    )
    l2s, l3s = spec.l2_values, spec.l3_values

    def make_task(index: Index, starts: tuple[AtlasCell, ...], attempt: int) -> CellTask:
        i, j = index
        return CellTask(
            index=index,
            l2_ratio=l2s[i],
            l3_ratio=l3s[j],
            links=_cell_links(total, l2s[i], l3s[j]),
            failures=spec.failures,
            physical=spec.physical,
            symmetric=spec.symmetric,
            connected=spec.connected,
            seed=_cell_seed(spec.seed, index),
            maxiter=spec.maxiter,
            popsize=spec.popsize,
            polish_evals=spec.polish_evals,
            initial=tuple(c.artificial for c in starts if c.artificial is not None),
            started_from=tuple(c.index for c in starts),
            attempt=attempt,
            objective=spec.objective,
            failure_probability=spec.failure_probability,
        )

    file = None if out is None else AtlasFile(Path(out), spec.params())
    done: dict[Index, AtlasCell] = {} if file is None else dict(file.cells)

    def record(cell: AtlasCell) -> None:
        if file is not None:
            file.write(cell.to_dict())

    try:
        runner = CellRunner(executor, None if workers is None else int(workers), timeout)
        try:
            neighbours = warm_start_neighbours if spec.warm_start else _no_neighbours
            run_cells(spec.shape, done, runner, make_task, record, progress, neighbours)
        finally:
            runner.close()
    finally:
        if file is not None:
            file.close()
    return replace(spec, cells=tuple(done[k] for k in sorted(done)))


# -- the figure -----------------------------------------------------------------------------
def _edges(values: Sequence[float]) -> npt.NDArray[np.float64]:
    """Cell edges around evenly spaced centres (half a step out; one value: +-5 %)."""
    v = np.asarray(values, dtype=float)
    half = 0.5 * (v[-1] - v[0]) / (len(v) - 1) if len(v) > 1 else 0.05 * abs(v[0])
    return np.concatenate([v - half, [v[-1] + half]])


def atlas_figure(atlas: Atlas, *, title: str | None = None, ax: Axes | None = None) -> Figure:
    """Heat map of the best score over ``(l2/l1, l3/l1)``, the optimum marked.

    The colours are the objective's value (``AtlasCell.score``: WF's area
    for ``"WF"``, the expected surviving area for ``"expected"``), and the
    colour bar and the title say which. Cells whose best design has WF in
    several pieces (an unsuccessful search with ``connected``, or any split WF
    without it) are hatched; failed and unfinished cells are grey.

    Parameters
    ----------
    atlas : Atlas
        The atlas to draw.
    title : str, optional
        Figure title; by default it names the objective, the total length,
        the failure set and the failure probabilities.
    ax : matplotlib Axes, optional
        Draw into these axes instead of a new figure.

    Returns
    -------
    matplotlib.figure.Figure
        A headless figure (no pyplot); save it with ``fig.savefig(...)``.

    Examples
    --------
    >>> a = Atlas.from_json('{"ftws_atlas": 1, "total_length": 3, "l2_ratio": [1, 2, 2],'
    ...     ' "l3_ratio": [1, 2, 2], "cells": []}')
    >>> fig = atlas_figure(a)  # nothing computed yet: all grey, no optimum
    >>> fig.axes[0].get_xlabel()
    'l2 / l1'
    """
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch, Rectangle

    if ax is None:
        fig = Figure(figsize=(6.4, 5.2))
        ax = fig.add_subplot()
    else:
        fig = ax.figure  # type: ignore[assignment]
    x_edges, y_edges = _edges(atlas.l2_values), _edges(atlas.l3_values)
    score = np.ma.masked_invalid(atlas.grid("score"))
    import matplotlib as mpl

    cmap = mpl.colormaps["viridis"].with_extremes(bad=_GREY)
    mesh = ax.pcolormesh(x_edges, y_edges, score.T, cmap=cmap, shading="flat")
    fig.colorbar(mesh, ax=ax, label=f"best {atlas.score_label}")
    handles: list[Any] = []
    split = False
    for c in atlas.cells:
        if not c.failed and c.pieces > 1:
            i, j = c.index
            ax.add_patch(
                Rectangle(
                    (x_edges[i], y_edges[j]),
                    x_edges[i + 1] - x_edges[i],
                    y_edges[j + 1] - y_edges[j],
                    fill=False,
                    hatch="//",
                    edgecolor="white",
                    linewidth=0.0,
                )
            )
            split = True
    if split:
        handles.append(Patch(facecolor="#888888", hatch="//", label="WF in several pieces"))
    if len(atlas.cells) < atlas.shape[0] * atlas.shape[1] or atlas.failed:
        handles.append(Patch(facecolor=_GREY, label="failed or not computed"))
    best = atlas.best()
    if best is not None:
        (marker,) = ax.plot(
            [best.l2_ratio],
            [best.l3_ratio],
            marker="*",
            markersize=16,
            color=_BEST_COLOR,
            markeredgecolor="black",
            linestyle="none",
            label=f"best: {best.score:.4g} at ({best.l2_ratio:.3g}, {best.l3_ratio:.3g})",
        )
        handles.append(marker)
    ax.set_xlabel("l2 / l1")
    ax.set_ylabel("l3 / l1")
    ax.set_xlim(x_edges[0], x_edges[-1])
    ax.set_ylim(y_edges[0], y_edges[-1])
    n2, n3 = atlas.shape
    raw = atlas.grid("score")
    finite = raw[np.isfinite(raw)]
    lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 0.0)

    def shade(value: float) -> float:
        return (value - lo) / (hi - lo) if hi > lo else 0.0

    if n2 <= _MAX_LABELLED and n3 <= _MAX_LABELLED:
        # Small atlases: print each cell's score in its square, readable on any colour.
        for c in atlas.cells:
            if c.failed or c is best:  # the star and the legend give the best one's score
                continue
            light = shade(c.score) > 0.6  # viridis is light at the top
            ax.text(
                c.l2_ratio,
                c.l3_ratio,
                f"{c.score:.3g}",
                ha="center",
                va="center",
                fontsize="x-small",
                color="black" if light else "white",
            )
    if handles:
        # Below the axes, so that it hides no cell.
        ax.legend(
            handles=handles,
            loc="upper center",
            bbox_to_anchor=(0.5, -0.12),
            ncol=len(handles),
            fontsize="small",
            frameon=False,
        )
    if title is None:
        fails = ", ".join(str(k) for k in atlas.failures)
        title = f"Best {atlas.score_label}, l1 + l2 + l3 = {atlas.total_length:g}, F = {{{fails}}}"
        if atlas.failure_probability is not None:
            p = ", ".join(f"{v:g}" for v in atlas.failure_probability)
            title += f"\nfailure probabilities p = ({p})"
    ax.set_title(title, fontsize="medium")
    fig.tight_layout()
    return fig
