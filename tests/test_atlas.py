"""Tests of ftws.atlas and ftws.atlas_run: the design atlas over link proportions (issue 13)."""

from __future__ import annotations

import concurrent.futures as cf
import csv
import io
import json
import math
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import ftws
from ftws.atlas import Atlas, AtlasCell, atlas, atlas_figure
from ftws.atlas_run import FAULT_ENV, warm_start_neighbours

TOTAL = 3.0
GRID = (0.5, 2.0, 3)  # l2/l1 and l3/l1 in {0.5, 1.25, 2}: a 3 x 3 atlas
# A tiny search per cell (about 12 evaluations, 0.1-0.2 s): these tests check the
# atlas's bookkeeping, not the optimum (test_equal_link_cell_... checks that).
QUICK = dict(maxiter=0, popsize=3, polish_evals=3)


class CountingExecutor(cf.ThreadPoolExecutor):
    """One worker thread: the cells run one after another in this process, counted."""

    def __init__(self) -> None:
        super().__init__(max_workers=1)
        self.submitted: list[tuple[int, int]] = []

    def submit(self, fn, /, *args, **kwargs):  # type: ignore[override]
        self.submitted.append(args[0].index)
        return super().submit(fn, *args, **kwargs)


def _sequential(**kwargs) -> tuple[Atlas, list[tuple[int, int]]]:
    """The 3 x 3 atlas, one cell at a time in this process, and the cells submitted."""
    with CountingExecutor() as pool:
        result = atlas(TOTAL, GRID, GRID, executor=pool, workers=1, **{**QUICK, **kwargs})
    return result, pool.submitted


def _cell_lines(a: Atlas, cells: list[AtlasCell] | None = None) -> list[bytes]:
    """The lines of an atlas file holding ``cells`` (default: all of ``a``'s)."""
    records = [a.params(), *(c.to_dict() for c in (a.cells if cells is None else cells))]
    return [json.dumps(r).encode() + b"\n" for r in records]


def _plain(cell: AtlasCell) -> dict:
    """A cell's data without its wall time (the only field that may differ between runs)."""
    data = cell.to_dict()
    del data["seconds"]
    return data


def _same_cells(a: Atlas, b: Atlas) -> bool:
    return [_plain(c) for c in a.cells] == [_plain(c) for c in b.cells]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture(scope="module")
def sequential() -> Atlas:
    """The 3 x 3 atlas computed one cell at a time in this process (1-3 s)."""
    return _sequential()[0]


# -- the cells ----------------------------------------------------------------------
def test_cells_are_the_engine_s_answers(sequential: Atlas) -> None:
    a = sequential
    assert a.complete and a.shape == (3, 3) and len(a.cells) == 9
    assert a.l2_values == a.l3_values == (0.5, 1.25, 2.0)
    assert [c.index for c in a.cells] == [(i, j) for i in range(3) for j in range(3)]
    for c in a.cells:
        i, j = c.index
        assert (c.l2_ratio, c.l3_ratio) == (a.l2_values[i], a.l3_values[j])
        l1, l2, l3 = c.links
        # The links are total * (1, r2, r3) / (1 + r2 + r3): 1e-12 covers the rounding
        # of the three products and their sum.
        assert l1 + l2 + l3 == pytest.approx(TOTAL, abs=1e-12)
        assert l2 / l1 == pytest.approx(c.l2_ratio, rel=1e-12)
        assert l3 / l1 == pytest.approx(c.l3_ratio, rel=1e-12)
        assert c.success and not c.failed and c.error is None and c.evaluations > 0
        # Symmetric search (the default): every limit is (-a, a).
        assert c.artificial is not None and all(lo == -hi for lo, hi in c.artificial)
        # The recorded area and pieces are exactly ftws.compute's for the recorded design.
        ws = a.workspace(c)
        assert (c.area, c.pieces) == (ws.area("WF"), ws.components("WF"))
        assert c.pieces == 1  # connected=True
    # Every cell has its own seed.
    assert len({c.seed for c in a.cells}) == 9


def test_each_cell_starts_from_its_neighbours_optima(sequential: Atlas) -> None:
    compared = 0
    for c in sequential.cells:
        assert c.started_from == warm_start_neighbours(c.index)
        # The neighbours' optima are evaluated first on this cell's links, so its best
        # area is at least theirs there (when acceptable: WF in one piece).
        for index in c.started_from:
            neighbour = sequential.cell(*index)
            assert neighbour is not None and neighbour.artificial is not None
            ws = ftws.compute(c.links, neighbour.artificial)
            if ws.components("WF") <= 1:
                assert c.area >= ws.area("WF")
                compared += 1
    assert compared >= 8  # of the 12 neighbour pairs (10 measured)
    assert warm_start_neighbours((0, 0)) == ()
    assert warm_start_neighbours((2, 1)) == ((1, 1), (2, 0))


def test_a_cell_is_one_optimize_call(sequential: Atlas) -> None:
    # The corner cell has no neighbour to start from: it is exactly optimize() with
    # the cell's links and seed; (0, 1) is the same with (0, 0)'s optimum as a start.
    corner, beside = sequential.cell(0, 0), sequential.cell(0, 1)
    assert corner is not None and beside is not None
    r = ftws.optimize(corner.links, seed=corner.seed, **QUICK)
    assert (r.area, r.artificial, r.evaluations) == (
        corner.area,
        corner.artificial,
        corner.evaluations,
    )
    r = ftws.optimize(beside.links, seed=beside.seed, initial=[corner.artificial], **QUICK)
    assert (r.area, r.artificial) == (beside.area, beside.artificial)


def test_best_grid_and_cell_at(sequential: Atlas) -> None:
    a = sequential
    best = a.best()
    assert best is not None and best.area == max(c.area for c in a.cells)
    grid = a.grid("area")
    assert grid.shape == (3, 3)
    for c in a.cells:
        assert grid[c.index] == c.area
    assert np.array_equal(a.grid("pieces"), np.ones((3, 3)))
    # For the WF objective the score is WF's area.
    assert a.objective == "WF" and a.failure_probability is None
    assert np.array_equal(a.grid("score"), grid) and all(c.score == c.area for c in a.cells)
    # A point picks the cell of the heat-map square it lies in: squares reach half
    # a step (0.375) beyond the outer values.
    assert a.cell_at(1.2, 0.6) is a.cell(1, 0)
    assert a.cell_at(0.5 - 0.374, 2.0 + 0.374) is a.cell(0, 2)
    assert a.cell_at(0.5 - 0.376, 1.0) is None
    assert a.cell_at(1.0, 2.4) is None
    with pytest.raises(ValueError, match=r"l2_ratio must be a finite number, got nan"):
        a.cell_at(math.nan, 1.0)
    with pytest.raises(ValueError, match=r"grid name must be one of area, score, pieces"):
        a.grid("volume")


# -- parallel runs give the same atlas ----------------------------------------------------
def test_local_process_pool_equals_the_sequential_atlas(sequential: Atlas) -> None:
    # Two worker processes against one thread: the same cells, to the last bit.
    pooled = atlas(TOTAL, GRID, GRID, workers=2, **QUICK)
    assert pooled.complete
    assert _same_cells(pooled, sequential)


def test_dask_local_cluster_equals_the_sequential_atlas(sequential: Atlas) -> None:
    from distributed import Client, LocalCluster

    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
        ) as cluster,
        Client(cluster, set_as_default=False) as client,
    ):
        on_dask = atlas(TOTAL, GRID, GRID, executor=client, **QUICK)
    assert _same_cells(on_dask, sequential)


def test_a_scheduler_that_does_not_answer_is_a_clear_error() -> None:
    address = f"tcp://127.0.0.1:{_free_port()}"  # nothing listens there
    start = time.perf_counter()
    with pytest.raises(ConnectionError, match=rf"no Dask scheduler answered at '{address}'"):
        atlas(TOTAL, GRID, GRID, executor=address, connect_timeout=2.0, **QUICK)
    # The issue asks for an error within 10 s, not a hang (a contract, not a benchmark).
    assert time.perf_counter() - start < 10.0
    with pytest.raises(ValueError, match=r"scheduler address 'nowhere': "):
        atlas(TOTAL, GRID, GRID, executor="nowhere", **QUICK)


# -- resume -----------------------------------------------------------------------------
def test_out_file_holds_a_header_and_one_line_per_cell(sequential: Atlas, tmp_path: Path) -> None:
    out = tmp_path / "atlas.jsonl"
    with CountingExecutor() as pool:
        result = atlas(TOTAL, GRID, GRID, executor=pool, out=out, **QUICK)
    lines = out.read_text().splitlines()
    header = json.loads(lines[0])
    assert header == sequential.params()
    assert header["ftws_atlas"] == 1 and header["l2_ratio"] == [0.5, 2.0, 3]
    assert len(lines) == 10
    assert _same_cells(result, sequential)
    assert _same_cells(Atlas.from_jsonl(out), sequential)
    # Running again skips every cell.
    with CountingExecutor() as pool:
        again = atlas(TOTAL, GRID, GRID, executor=pool, out=out, **QUICK)
    assert pool.submitted == [] and _same_cells(again, sequential)
    assert len(out.read_text().splitlines()) == 10


def test_resume_after_a_truncated_file(sequential: Atlas, tmp_path: Path) -> None:
    out = tmp_path / "atlas.jsonl"
    # The header and four cells (in the order a parallel run may finish them), then
    # half a line: a run killed while writing.
    order = [sequential.cell(*ij) for ij in ((1, 0), (0, 0), (0, 1), (2, 0), (1, 1))]
    lines = _cell_lines(sequential, order)  # type: ignore[arg-type]
    out.write_bytes(b"".join(lines[:5]) + lines[5][: len(lines[5]) // 2])
    kept = {(1, 0), (0, 0), (0, 1), (2, 0)}
    with CountingExecutor() as pool, pytest.warns(RuntimeWarning, match=r"truncated last line 6"):
        resumed = atlas(TOTAL, GRID, GRID, executor=pool, out=out, **QUICK)
    assert sorted(pool.submitted) == sorted(set(np.ndindex(3, 3)) - kept)
    assert _same_cells(resumed, sequential)
    # The half line was overwritten: the file is whole again.
    text = out.read_text()
    assert text.endswith("\n") and len(text.splitlines()) == 10
    assert all(json.loads(line) for line in text.splitlines())
    assert _same_cells(Atlas.from_jsonl(out), sequential)


def test_resume_refuses_a_file_of_another_atlas(tmp_path: Path) -> None:
    out = tmp_path / "atlas.jsonl"
    tiny = dict(maxiter=0, popsize=2, polish_evals=0)
    with CountingExecutor() as pool:
        atlas(TOTAL, (1, 1, 1), (1, 1, 1), executor=pool, out=out, **tiny)
    before = out.read_bytes()
    with pytest.raises(ValueError, match=r"seed=0 in the file, 1 now; maxiter=0 in the file, 2"):
        atlas(TOTAL, (1, 1, 1), (1, 1, 1), seed=1, out=out, maxiter=2, popsize=2, polish_evals=0)
    assert out.read_bytes() == before  # untouched
    other = tmp_path / "notes.jsonl"
    other.write_text('{"hello": 1}\n')
    with pytest.raises(ValueError, match=r"notes.jsonl'.*not an ftws atlas"):
        atlas(TOTAL, (1, 1, 1), (1, 1, 1), out=other, **tiny)
    broken = tmp_path / "broken.jsonl"
    broken.write_text(
        before.decode().splitlines()[0] + "\n{oops\n" + before.decode().splitlines()[1] + "\n"
    )
    with pytest.raises(ValueError, match=r"broken.jsonl' line 2 is not valid JSON"):
        Atlas.from_jsonl(broken)


def test_progress_reports_and_can_stop(sequential: Atlas, tmp_path: Path) -> None:
    # Stopping after three cells leaves an incomplete atlas that a second run finishes.
    # (workers=1: one cell at a time, so none is running when the third one ends.)
    out = tmp_path / "atlas.jsonl"
    seen: list[tuple[int, int, float | None]] = []

    def stop_after_three(done: int, total: int, best: float | None) -> bool:
        seen.append((done, total, best))
        return done < 3

    with CountingExecutor() as pool:
        part = atlas(
            TOTAL, GRID, GRID, executor=pool, workers=1, out=out, progress=stop_after_three, **QUICK
        )
    assert len(part.cells) == 3 and not part.complete and len(pool.submitted) == 3
    assert [d for d, _, _ in seen] == [0, 1, 2, 3] and seen[0] == (0, 9, None)
    assert seen[-1][2] == max(c.area for c in part.cells)
    seen.clear()
    with CountingExecutor() as pool:
        rest = atlas(
            TOTAL, GRID, GRID, executor=pool, out=out, progress=lambda *a: seen.append(a), **QUICK
        )
    assert len(pool.submitted) == 6 and _same_cells(rest, sequential)
    # The first call counts the cells read from the file; the last has the best area.
    best = sequential.best()
    assert best is not None
    assert [d for d, _, _ in seen] == list(range(3, 10)) and seen[-1] == (9, 9, best.area)


# -- faults ---------------------------------------------------------------------------------
def test_a_failing_cell_is_recorded_not_fatal(
    sequential: Atlas, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv(FAULT_ENV, "raise@1,1")
    out = tmp_path / "atlas.jsonl"
    result, submitted = _sequential(out=out)
    assert result.complete and submitted.count((1, 1)) == 2  # the first run and one retry
    (failed,) = result.failed
    assert failed.index == (1, 1) and not failed.success and failed.artificial is None
    assert math.isnan(failed.area) and failed.pieces == 0
    assert failed.error is not None
    assert failed.error.startswith("RuntimeError: fault injected by FTWS_ATLAS_FAULT at cell")
    assert "after a retry" in failed.error
    # Its dependants start from their other neighbour only; cells not downstream of
    # it are unchanged.
    assert result.cell(2, 1).started_from == ((2, 0),)  # type: ignore[union-attr]
    assert result.cell(1, 2).started_from == ((0, 2),)  # type: ignore[union-attr]
    for c in result.cells:
        if c.index[0] < 1 or c.index[1] < 1:
            assert _plain(c) == _plain(sequential.cell(*c.index))  # type: ignore[arg-type]
    # The failure is in the file, as null area, and read back.
    (line,) = [
        json.loads(text) for text in out.read_text().splitlines() if '"index": [1, 1]' in text
    ]
    assert line["area"] is None and line["error"] == failed.error
    assert Atlas.from_jsonl(out).failed[0].error == failed.error
    expected = np.zeros((3, 3), dtype=bool)
    expected[1, 1] = True
    np.testing.assert_array_equal(np.isnan(result.grid("area")), expected)


def test_a_cell_failing_once_is_retried(sequential: Atlas, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(FAULT_ENV, "raise-first@1,1; raise-first@0,2")
    result, submitted = _sequential()
    assert submitted.count((1, 1)) == 2 and submitted.count((0, 2)) == 2
    assert _same_cells(result, sequential)


def test_dying_workers_are_survived(sequential: Atlas, monkeypatch: pytest.MonkeyPatch) -> None:
    # Cell (1, 1)'s worker process exits on every attempt, (0, 2)'s on the first one
    # only: each time the pool is renewed and the cells that ran beside the dead one
    # are rerun; only (1, 1) is recorded as failed, and (0, 2) is as if nothing happened.
    monkeypatch.setenv(FAULT_ENV, "exit@1,1;exit-first@0,2")
    result = atlas(TOTAL, GRID, GRID, workers=2, **QUICK)
    assert result.complete
    (failed,) = result.failed
    assert failed.index == (1, 1)
    assert failed.error is not None and "worker process died" in failed.error
    for c in result.cells:
        if c.index[0] < 1 or c.index[1] < 1:  # not downstream of (1, 1)
            assert _plain(c) == _plain(sequential.cell(*c.index))  # type: ignore[arg-type]


def test_a_malformed_fault_spec_fails_the_cells_not_the_run(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setenv(FAULT_ENV, "melt@1")
    with CountingExecutor() as pool:
        result = atlas(TOTAL, (1, 1, 1), (1, 1, 1), executor=pool, **QUICK)
    assert result.cells[0].error is not None
    assert "FTWS_ATLAS_FAULT: expected KIND@I,J" in result.cells[0].error


# -- the known optimum --------------------------------------------------------------------
def test_equal_link_cell_reproduces_the_known_optimum() -> None:
    # The full default search on one cell (about 460 evaluations, 12-25 s): the
    # L = [1, 1, 1] optimum of tests/test_design.py, 3.56193-3.56213 over six seeds.
    with CountingExecutor() as pool:
        result = atlas(3.0, (1, 1, 1), (1, 1, 1), executor=pool)
    (cell,) = result.cells
    assert cell.links == (1.0, 1.0, 1.0)
    assert cell.success and cell.pieces == 1
    assert cell.area >= 3.5618


# -- plain data and the figure ------------------------------------------------------------
def test_json_and_csv(sequential: Atlas) -> None:
    again = Atlas.from_json(sequential.to_json())
    assert again.params() == sequential.params()
    assert [c.to_dict() for c in again.cells] == [c.to_dict() for c in sequential.cells]
    rows = list(csv.DictReader(io.StringIO(sequential.to_csv())))
    assert len(rows) == 9
    for row, c in zip(rows, sequential.cells):
        assert (int(row["i"]), int(row["j"])) == c.index
        assert float(row["area"]) == c.area  # repr() round-trips floats exactly
        assert c.artificial is not None and float(row["A3_hi"]) == c.artificial[2][1]
        assert [float(row[k]) for k in ("l1", "l2", "l3")] == list(c.links)
    with pytest.raises(ValueError, match=r"not an ftws atlas: invalid JSON"):
        Atlas.from_json("{")
    with pytest.raises(ValueError, match=r"atlas cell index \(5, 0\) is outside the 3 x 3 grid"):
        data = json.loads(sequential.to_json())
        data["cells"][0]["index"] = [5, 0]
        Atlas.from_json(json.dumps(data))
    with pytest.raises(ValueError, match=r"malformed atlas cell"):
        AtlasCell.from_dict({"index": [0, 0]})


def test_heat_map_shows_the_areas_and_marks_the_optimum(sequential: Atlas) -> None:
    fig = atlas_figure(sequential, title="t")
    ax = fig.axes[0]
    (mesh,) = ax.collections
    # pcolormesh holds the (n3, n2) array: rows are l3/l1, columns l2/l1.
    np.testing.assert_array_equal(np.asarray(mesh.get_array()).reshape(3, 3), sequential.grid().T)
    best = sequential.best()
    assert best is not None
    (star,) = ax.get_lines()
    assert (star.get_xdata()[0], star.get_ydata()[0]) == (best.l2_ratio, best.l3_ratio)
    labels = [t.get_text() for t in ax.texts]
    assert len(labels) == 8  # every cell but the best one, whose area the legend gives
    assert ax.get_title() == "t" and ax.get_xlabel() == "l2 / l1"
    assert f"best: {best.area:.4g}" in ax.get_legend().get_texts()[0].get_text()


def test_heat_map_hatches_split_cells_and_greys_failed_ones(sequential: Atlas) -> None:
    cells = list(sequential.cells)
    cells[0] = AtlasCell.from_dict({**cells[0].to_dict(), "pieces": 2, "success": False})
    cells[1] = AtlasCell.from_dict({**cells[1].to_dict(), "area": None, "error": "boom"})
    odd = Atlas.from_json(
        json.dumps({**sequential.params(), "cells": [c.to_dict() for c in cells]})
    )
    ax = odd.figure().axes[0]
    assert [p.get_hatch() for p in ax.patches] == ["//"]
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend[:2] == ["WF in several pieces", "failed or not computed"]
    mask = np.ma.getmaskarray(ax.collections[0].get_array()).reshape(3, 3)
    assert mask[1, 0] and mask.sum() == 1  # cell (0, 1) is at row j = 1, column i = 0


# -- bad input ----------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        (dict(total_length=0.0), ValueError, r"total_length must be positive, got 0.0"),
        (dict(total_length=-3), ValueError, r"total_length must be positive, got -3.0"),
        (dict(total_length=math.nan), ValueError, r"total_length must be a finite number"),
        (dict(l2_ratio=(0.5, 2, 0)), ValueError, r"l2_ratio: n must be an integer >= 1, got 0"),
        (dict(l3_ratio=(0.5, 2, -2)), ValueError, r"l3_ratio: n must be an integer >= 1, got -2"),
        (dict(l3_ratio=(0.5, 2, 2.5)), ValueError, r"l3_ratio: n must be an integer >= 1"),
        (dict(l2_ratio=(0, 2, 3)), ValueError, r"l2_ratio: ratios must be positive, got lo=0.0"),
        (dict(l3_ratio=(-1, 2, 3)), ValueError, r"l3_ratio: ratios must be positive, got lo=-1.0"),
        (dict(l2_ratio=(2, 1, 3)), ValueError, r"l2_ratio: lo must be <= hi, got lo=2.0, hi=1.0"),
        (dict(l2_ratio=(1, 2, 1)), ValueError, r"l2_ratio: n = 1 needs lo == hi \(one value\)"),
        (dict(l2_ratio=(1, 1, 4)), ValueError, r"l2_ratio: lo == hi needs n = 1 \(one value\)"),
        (dict(l2_ratio=(1, 2)), ValueError, r"l2_ratio must be \(lo, hi, n\), got \(1, 2\)"),
        (dict(l2_ratio="1 2 3"), ValueError, r"l2_ratio must be \(lo, hi, n\)"),
        (dict(l2_ratio=(1, math.inf, 3)), ValueError, r"l2_ratio hi must be a finite number"),
        (dict(objective="W0"), ValueError, r"objective must be one of WF, expected; got 'W0'"),
        (dict(seed=-1), ValueError, r"seed must be an integer >= 0, got -1"),
        (dict(workers=0), ValueError, r"workers must be None or an integer >= 1, got 0"),
        (dict(connect_timeout=0), ValueError, r"connect_timeout must be positive, got 0.0"),
        (dict(progress=5), ValueError, r"progress must be callable"),
        (dict(failures=(4,)), ValueError, r"failures: unknown joint 4; valid joints are 1, 2, 3"),
        (dict(physical=[(10, 90), None, None]), ValueError, r"symmetric=True needs physical\[0\]"),
        (dict(maxiter=-1), ValueError, r"maxiter must be an integer >= 0, got -1"),
        (dict(executor=5), TypeError, r"executor must be None \(a local process pool\)"),
    ],
)
def test_bad_input(kwargs: dict, error: type, match: str) -> None:
    args = dict(total_length=TOTAL, l2_ratio=GRID, l3_ratio=GRID, **QUICK)
    args.update(kwargs)
    with pytest.raises(error, match=match):
        atlas(**args)


def test_import_loads_neither_dask_nor_matplotlib() -> None:
    # distributed is an optional extra, imported only when a scheduler is given;
    # matplotlib only for the figure.
    code = (
        "import sys, ftws, ftws.atlas_cli; "
        "print('distributed' in sys.modules, 'dask' in sys.modules, 'matplotlib' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False", "False"]


def test_without_warm_starts_cells_are_independent(sequential: Atlas) -> None:
    with CountingExecutor() as pool:
        cold = atlas(TOTAL, GRID, GRID, executor=pool, warm_start=False, **QUICK)
    assert not cold.warm_start and cold.params()["warm_start"] is False
    # The cells are submitted in wavefront order but none waits for another ...
    assert all(c.started_from == () for c in cold.cells)
    # ... and each is exactly optimize() with its links and seed (checked on the
    # cell furthest from the corner, which warm starts would have changed most).
    for c in (cold.cell(2, 2), cold.cell(1, 2)):
        assert c is not None
        r = ftws.optimize(c.links, seed=c.seed, **QUICK)
        assert (r.area, r.artificial) == (c.area, c.artificial)
    # Seeds depend on (seed, i, j) only: the same as with warm starts.
    assert [c.seed for c in cold.cells] == [c.seed for c in sequential.cells]


def test_a_broken_executor_of_the_caller_s_is_an_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # ftws renews its own pool after a worker death, not one it was given: that
    # is an error saying how to go on (the finished cells are in the file).
    import multiprocessing

    monkeypatch.setenv(FAULT_ENV, "exit@0,0")
    out = tmp_path / "atlas.jsonl"
    ctx = multiprocessing.get_context("spawn")
    with (
        cf.ProcessPoolExecutor(1, mp_context=ctx) as pool,
        pytest.raises(RuntimeError, match=r"the executor broke \(a worker died\) and is not ours"),
    ):
        atlas(TOTAL, GRID, GRID, executor=pool, out=out, **QUICK)
    assert len(out.read_text().splitlines()) == 1  # the header, no cell


def test_a_scheduler_needs_distributed(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "distributed", None)  # as if not installed
    with pytest.raises(ImportError, match=r"needs the optional dependency distributed: pip"):
        atlas(TOTAL, GRID, GRID, executor="tcp://127.0.0.1:8786", **QUICK)


def test_reading_files_and_failed_cells(sequential: Atlas, tmp_path: Path) -> None:
    empty = tmp_path / "empty.jsonl"
    empty.write_text("")
    with pytest.raises(ValueError, match=r"empty.jsonl' is empty, not an ftws atlas file"):
        Atlas.from_jsonl(empty)
    # A file still being written: the cells so far, the half line left out.
    partial = tmp_path / "partial.jsonl"
    lines = _cell_lines(sequential)
    partial.write_bytes(b"".join(lines[:3]) + lines[3][:10])
    with pytest.warns(RuntimeWarning, match=r"truncated last line 4"):
        read = Atlas.from_jsonl(partial)
    assert [c.index for c in read.cells] == [(0, 0), (0, 1)] and not read.complete
    failed = AtlasCell.from_dict(
        {**sequential.cells[0].to_dict(), "artificial": None, "error": "x"}
    )
    with pytest.raises(ValueError, match=r"cell \(0, 0\) failed and has no design: x"):
        sequential.workspace(failed)


def test_a_cluster_without_workers_is_told(sequential: Atlas) -> None:
    from distributed import Client, LocalCluster

    with (
        LocalCluster(n_workers=0, processes=False, dashboard_address=None) as cluster,
        Client(cluster, set_as_default=False) as client,
    ):
        joined: list[bool] = []

        def join_at_start(done: int, total: int, best: float | None) -> None:
            if not joined:  # a worker joins once the atlas has started waiting
                joined.append(True)
                cluster.scale(1)

        with pytest.warns(RuntimeWarning, match=r"has no workers yet: the cells wait"):
            late = atlas(TOTAL, GRID, GRID, executor=client, progress=join_at_start, **QUICK)
    assert _same_cells(late, sequential)


# -- the expected-area objective ----------------------------------------------------------
P = (0.5, 0.3, 0.2)
# A 2 x 2 atlas maximising the expected surviving area, a few generations per cell.
EXPECTED = dict(objective="expected", failure_probability=P)
SMALL = (0.5, 2.0, 2)
FEW = dict(maxiter=1, popsize=3, polish_evals=3)


@pytest.fixture(scope="module")
def expected_sequential() -> Atlas:
    """The 2 x 2 expected-area atlas, one cell at a time in this process (1-2 s)."""
    with CountingExecutor() as pool:
        return atlas(TOTAL, SMALL, SMALL, executor=pool, workers=1, **EXPECTED, **FEW)


def test_expected_atlas_on_a_pool_equals_the_sequential_one(expected_sequential: Atlas) -> None:
    a = expected_sequential
    assert a.complete and a.objective == "expected" and a.failure_probability == P
    pooled = atlas(TOTAL, SMALL, SMALL, workers=2, **EXPECTED, **FEW)
    assert _same_cells(pooled, a)
    assert (pooled.objective, pooled.failure_probability) == ("expected", P)
    # Warm starts as for WF: each cell starts from its neighbours' optima, and its
    # score is at least theirs on its own links (when acceptable: WF in one piece).
    compared = 0
    for c in a.cells:
        assert c.started_from == warm_start_neighbours(c.index)
        for index in c.started_from:
            neighbour = a.cell(*index)
            assert neighbour is not None and neighbour.artificial is not None
            ws = ftws.compute(c.links, neighbour.artificial)
            if ws.components("WF") <= 1:
                assert c.score >= ws.expected_area(P)
                compared += 1
    assert compared >= 2  # of the 4 neighbour pairs


def test_expected_cells_score_the_expected_area(expected_sequential: Atlas) -> None:
    # Computed again here from each cell's design alone (the atlas does not hold
    # the engine's cache: the pooled run computed in other processes).
    pooled = atlas(TOTAL, SMALL, SMALL, workers=2, warm_start=False, **EXPECTED, **FEW)
    for a in (expected_sequential, pooled):
        for c in a.cells:
            assert c.success and not c.failed and c.artificial is not None
            ws = ftws.compute(c.links, c.artificial, a.physical, a.failures)
            assert c.score == ws.expected_area(P)
            assert (c.area, c.pieces) == (ws.area("WF"), ws.components("WF"))
            assert c.score >= c.area  # WF lies in every W0 & W_i
    # A cell is exactly optimize(objective="expected") with its links, seed and starts.
    corner = expected_sequential.cell(0, 0)
    assert corner is not None
    r = ftws.optimize(corner.links, seed=corner.seed, **EXPECTED, **FEW)
    assert (r.score, r.area, r.artificial) == (corner.score, corner.area, corner.artificial)
    # The best cell is the one of highest score, and the grid holds the scores.
    best = expected_sequential.best()
    assert best is not None and best.score == max(c.score for c in expected_sequential.cells)
    grid = expected_sequential.grid("score")
    assert all(grid[c.index] == c.score for c in expected_sequential.cells)


def test_expected_atlas_file_round_trip(expected_sequential: Atlas, tmp_path: Path) -> None:
    a = expected_sequential
    assert a.params()["objective"] == "expected" and a.params()["failure_probability"] == list(P)
    back = Atlas.from_json(a.to_json())
    assert (back.objective, back.failure_probability) == ("expected", P)
    assert back.params() == a.params() and _same_cells(back, a)
    assert [c.score for c in back.cells] == [c.score for c in a.cells]
    out = tmp_path / "expected.jsonl"
    with CountingExecutor() as pool:
        written = atlas(TOTAL, SMALL, SMALL, executor=pool, out=out, **EXPECTED, **FEW)
    header = json.loads(out.read_text().splitlines()[0])
    assert header["objective"] == "expected" and header["failure_probability"] == list(P)
    read = Atlas.from_jsonl(out)
    assert (read.objective, read.failure_probability) == ("expected", P)
    assert _same_cells(read, written) and _same_cells(read, a)
    rows = list(csv.DictReader(io.StringIO(a.to_csv())))
    assert [float(r["score"]) for r in rows] == [c.score for c in a.cells]
    assert [float(r["area"]) for r in rows] == [c.area for c in a.cells]
    # The same atlas resumes (nothing to do) ...
    with CountingExecutor() as pool:
        atlas(TOTAL, SMALL, SMALL, executor=pool, out=out, **EXPECTED, **FEW)
    assert pool.submitted == []
    before = out.read_bytes()
    # ... another objective or other probabilities are refused, naming the field.
    with pytest.raises(ValueError, match=r"objective='expected' in the file, 'WF' now"):
        atlas(TOTAL, SMALL, SMALL, out=out, **FEW)
    other = (0.2, 0.3, 0.5)
    with pytest.raises(
        ValueError, match=r"failure_probability=\[0.5, 0.3, 0.2\] in the file, \[0.2, 0.3, 0.5\]"
    ):
        atlas(TOTAL, SMALL, SMALL, out=out, objective="expected", failure_probability=other, **FEW)
    assert out.read_bytes() == before  # untouched


def test_a_wf_file_refuses_an_expected_resume(tmp_path: Path) -> None:
    out = tmp_path / "wf.jsonl"
    tiny = dict(maxiter=0, popsize=2, polish_evals=0)
    with CountingExecutor() as pool:
        atlas(TOTAL, (1, 1, 1), (1, 1, 1), executor=pool, out=out, **tiny)
    before = out.read_bytes()
    with pytest.raises(
        ValueError, match=r"objective='WF' in the file, 'expected' now; failure_probability=None"
    ):
        atlas(TOTAL, (1, 1, 1), (1, 1, 1), out=out, **EXPECTED, **tiny)
    assert out.read_bytes() == before


def test_files_without_objective_or_scores_are_wf_atlases(
    sequential: Atlas, tmp_path: Path
) -> None:
    # A file written before the objective and scores were recorded.
    header = {k: v for k, v in sequential.params().items() if k != "failure_probability"}
    del header["objective"]
    cells = []
    for c in sequential.cells:
        data = c.to_dict()
        del data["score"]
        cells.append(data)
    old = tmp_path / "old.jsonl"
    old.write_text("".join(json.dumps(r) + "\n" for r in (header, *cells)))
    read = Atlas.from_jsonl(old)
    assert read.objective == "WF" and read.failure_probability is None
    assert [c.score for c in read.cells] == [c.area for c in sequential.cells]
    assert _same_cells(read, sequential)
    assert Atlas.from_json(json.dumps({**header, "cells": cells})).objective == "WF"
    # It resumes as a WF atlas: nothing left to compute.
    with CountingExecutor() as pool:
        again = atlas(TOTAL, GRID, GRID, executor=pool, out=old, **QUICK)
    assert pool.submitted == [] and _same_cells(again, sequential)


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(objective="expected"),
        dict(failure_probability=P),
        dict(objective="expected", failure_probability=(0.5, -0.3, 0.2)),
        dict(objective="expected", failure_probability=(0.5, math.nan, 0.2)),
        dict(objective="expected", failure_probability=(2.0, 0.3, 0.2)),
        dict(objective="expected", failure_probability=(0.0, 0.0, 0.0)),
        dict(objective="expected", failure_probability=(0.5, 0.3)),
        dict(objective="expected", failure_probability=(0.0, 0.0, 0.5), failures=(1, 2)),
    ],
)
def test_bad_probabilities_get_optimize_s_messages(kwargs: dict) -> None:
    fails = kwargs.get("failures", (1, 2, 3))
    with pytest.raises(ValueError) as from_optimize:
        ftws.optimize((1, 1, 1), **kwargs, **QUICK)
    args = dict(total_length=TOTAL, l2_ratio=GRID, l3_ratio=GRID, **QUICK)
    with pytest.raises(ValueError) as from_atlas:
        atlas(**{**args, **kwargs, "failures": fails})
    assert str(from_atlas.value) == str(from_optimize.value)
    assert "failure_probability" in str(from_atlas.value)


def test_expected_heat_map_colours_the_scores(expected_sequential: Atlas) -> None:
    a = expected_sequential
    ax = atlas_figure(a).axes[0]
    (mesh,) = ax.collections
    scores = a.grid("score")
    np.testing.assert_array_equal(np.asarray(mesh.get_array()).reshape(2, 2), scores.T)
    assert not np.array_equal(scores, a.grid("area"))  # the scores, not WF's areas
    assert ax.get_title().startswith("Best expected area, l1 + l2 + l3 = 3, F = {1, 2, 3}")
    assert "failure probabilities p = (0.5, 0.3, 0.2)" in ax.get_title()
    colorbar = ax.figure.axes[1]
    assert colorbar.get_ylabel() == "best expected area"
    best = a.best()
    assert best is not None
    assert f"best: {best.score:.4g}" in ax.get_legend().get_texts()[0].get_text()
    labels = sorted(t.get_text() for t in ax.texts)
    assert labels == sorted(f"{c.score:.3g}" for c in a.cells if c is not best)
