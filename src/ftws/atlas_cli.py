"""The ``ftws atlas`` subcommand: map the best WF over link proportions, resumable.

``ftws atlas --total-length 3 --l2 0.3 3 --l3 0.3 3 --n 20 --out atlas.jsonl``
runs :func:`ftws.atlas` on a local process pool (``--workers N``, default the
CPU count) or on a Dask cluster (``--scheduler tcp://HOST:8786``), appending
every finished cell to ``--out``; running the same command again resumes it.
``--objective expected --failure-probability P1 P2 P3`` maximises the expected
surviving area instead of WF's (the options and checks of ``ftws optimize``;
``--failure-rates`` with ``--mission-time`` become ``p_i = 1 - exp(-rate_i T)``).
On a terminal a progress bar on stderr shows the cells done, the best score so
far and the time left. ``--png``/``--svg`` write the heat map, ``--csv`` the
cells, ``--json`` prints a summary as JSON.

:mod:`ftws.cli` registers :func:`add_atlas_arguments` and :func:`run_atlas`
as its ``atlas`` subcommand; errors follow its rules (one line
``ftws: error: ...``; exit status 2 for invalid input or a scheduler that
does not answer, 1 for a file that cannot be written, 130 when interrupted).
"""

from __future__ import annotations

import argparse
import io
import json
import math
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import TextIO

from .atlas import Atlas, AtlasCell, atlas, atlas_figure
from .atlas_run import DEFAULT_CONNECT_TIMEOUT
from .cli_common import (
    add_effort_arguments,
    add_limit_arguments,
    add_objective_arguments,
    limits_lines,
    objective_kwargs,
    physical_from_tokens,
)
from .probabilities import probability_from_rates

__all__ = ["AtlasProgressBar", "add_atlas_arguments", "format_duration", "run_atlas"]

_PROG = "ftws"
# Exit status after Ctrl-C (128 + SIGINT), as shells report it.
_INTERRUPTED = 130
_DEFAULT_N = 10
_DEFAULT_RATIO = (0.3, 3.0)


def format_duration(seconds: float) -> str:
    """A short duration: ``42s``, ``3m05s``, ``1h02m``; ``--`` when unknown.

    Examples
    --------
    >>> format_duration(3725), format_duration(185), format_duration(4.2)
    ('1h02m', '3m05s', '4s')
    >>> format_duration(float("nan"))
    '--'
    """
    if not math.isfinite(seconds) or seconds < 0:
        return "--"
    s = int(round(seconds))
    if s >= 3600:
        return f"{s // 3600}h{s % 3600 // 60:02d}m"
    if s >= 60:
        return f"{s // 60}m{s % 60:02d}s"
    return f"{s}s"


class AtlasProgressBar:
    r"""A one-line progress bar for :func:`ftws.atlas`: cells done, best score so far, time left.

    The time left extrapolates the cells finished since the first call (a
    resumed run's cells do not count as fast ones).

    Parameters
    ----------
    stream : text stream
        Where to draw (``sys.stderr`` in the command line).
    width : int
        Number of cells of the bar.
    clock : callable() -> float
        Seconds, for the time left (``time.monotonic``).
    label : str
        What the score is: ``"WF"`` (the default) or ``"expected area"``.

    Examples
    --------
    >>> buffer, now = io.StringIO(), iter([0.0, 10.0])
    >>> bar = AtlasProgressBar(buffer, width=10, clock=lambda: next(now))
    >>> bar(0, 4, None)
    >>> bar(1, 4, 2.5)
    >>> buffer.getvalue().split("\r")[-1]
    '[##        ] 1/4 cells  best WF 2.5  left 30s'
    >>> bar.close()
    """

    def __init__(
        self,
        stream: TextIO,
        width: int = 30,
        clock: Callable[[], float] = time.monotonic,
        label: str = "WF",
    ) -> None:
        self.stream = stream
        self.width = width
        self.clock = clock
        self.label = label
        self._start: tuple[int, float] | None = None
        self._drawn = False

    def __call__(self, done: int, total: int, best_score: float | None) -> None:
        """Redraw the bar with ``done`` of ``total`` cells finished."""
        now = self.clock()
        if self._start is None:
            self._start = (done, now)
        first, t0 = self._start
        fraction = done / total if total else 1.0
        filled = int(round(fraction * self.width))
        left = math.nan
        if done > first and now > t0:
            left = (total - done) * (now - t0) / (done - first)
        best = "--" if best_score is None else f"{best_score:.4g}"
        digits = len(str(total))
        line = (
            f"[{'#' * filled}{' ' * (self.width - filled)}] {done:>{digits}}/{total} cells  "
            f"best {self.label} {best}  left {format_duration(left)}"
        )
        self.stream.write("\r" + line)
        self.stream.flush()
        self._drawn = True

    def close(self) -> None:
        """End the bar's line (only if something was drawn)."""
        if self._drawn:
            self.stream.write("\n")
            self.stream.flush()
            self._drawn = False


def add_atlas_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``ftws atlas`` to ``parser``."""
    parser.add_argument(
        "--total-length",
        type=float,
        required=True,
        metavar="T",
        help="sum of the three link lengths, positive",
    )
    for name in ("l2", "l3"):
        parser.add_argument(
            f"--{name}",
            nargs=2,
            type=float,
            default=list(_DEFAULT_RATIO),
            metavar=("LO", "HI"),
            help=f"range of {name}/l1 (default: {_DEFAULT_RATIO[0]:g} {_DEFAULT_RATIO[1]:g}); "
            "LO = HI gives one value",
        )
    parser.add_argument(
        "--n",
        type=int,
        default=_DEFAULT_N,
        help=f"values per ratio range (default: {_DEFAULT_N}): an n x n atlas",
    )
    where = parser.add_mutually_exclusive_group()
    where.add_argument(
        "--workers",
        type=int,
        metavar="N",
        help="local worker processes (default: the number of CPUs)",
    )
    where.add_argument(
        "--scheduler",
        metavar="ADDR",
        help="run the cells on a Dask cluster, e.g. tcp://HOST:8786 (needs ftws[distributed])",
    )
    parser.add_argument(
        "--connect-timeout",
        type=float,
        default=DEFAULT_CONNECT_TIMEOUT,
        metavar="S",
        help=f"seconds to wait for the scheduler (default: {DEFAULT_CONNECT_TIMEOUT:g})",
    )
    parser.add_argument(
        "--out",
        required=True,
        metavar="FILE",
        help="JSON-lines file the cells are appended to as they finish; an existing "
        "file of the same atlas is resumed",
    )
    parser.add_argument("--png", metavar="FILE", help="write the heat map as PNG")
    parser.add_argument("--svg", metavar="FILE", help="write the heat map as SVG")
    parser.add_argument("--csv", metavar="FILE", help="write the cells as CSV")
    add_limit_arguments(parser)
    parser.add_argument(
        "--asymmetric",
        action="store_true",
        help="search any (lo, hi) per joint instead of symmetric limits (-a, a)",
    )
    parser.add_argument(
        "--allow-split",
        action="store_true",
        help="accept a WF in several pieces (default: WF must be one piece)",
    )
    parser.add_argument(
        "--no-warm-start",
        action="store_true",
        help="independent cells (default: each cell starts from its neighbours' optima, so "
        "about n/2 cells run at once; use this on a cluster with more workers)",
    )
    add_objective_arguments(parser)
    add_effort_arguments(parser, " per cell")
    parser.add_argument("--json", action="store_true", help="print a summary as JSON")


def _ratio(pair: list[float], n: int) -> tuple[float, float, int]:
    """``--l2 LO HI`` with ``--n``: one value when ``LO == HI``."""
    lo, hi = pair
    return (lo, hi, 1 if lo == hi else n)


def _limits_text(cell: AtlasCell) -> list[str]:
    assert cell.artificial is not None
    return limits_lines(cell.artificial)


def _summary(result: Atlas, computed: int, seconds: float) -> dict[str, object]:
    best = result.best()
    n2, n3 = result.shape
    return {
        "shape": [n2, n3],
        "objective": result.objective,
        "failure_probability": None
        if result.failure_probability is None
        else list(result.failure_probability),
        "cells": len(result.cells),
        "computed": computed,
        "read": len(result.cells) - computed,
        "failed": [c.to_dict() for c in result.failed],
        "unsuccessful": sum(1 for c in result.cells if not c.failed and not c.success),
        "seconds": seconds,
        "best": None if best is None else best.to_dict(),
    }


def _figure_bytes(result: Atlas, fmt: str) -> bytes:
    fig = atlas_figure(result)
    buffer = io.BytesIO()
    metadata = {"Date": None} if fmt == "svg" else {"Software": None}
    fig.savefig(buffer, format=fmt, dpi=150, metadata=metadata)
    return buffer.getvalue()


def run_atlas(args: argparse.Namespace) -> int:
    """Run ``ftws atlas`` with parsed arguments; return the exit status."""
    if args.n < 1:
        raise ValueError(f"--n must be an integer >= 1, got {args.n}")
    physical = physical_from_tokens(args.physical)
    goal = objective_kwargs(args, args.failures)
    rates, mission_time = goal.pop("failure_rates", None), goal.pop("mission_time", None)
    if rates is not None:  # an atlas keeps probabilities: p_i = 1 - exp(-rate_i T)
        goal["failure_probability"] = probability_from_rates(rates, mission_time)
    label = "WF" if args.objective == "WF" else "expected area"
    bar = AtlasProgressBar(sys.stderr, label=label) if sys.stderr.isatty() else None
    counts: list[int] = []  # cells done at each progress call

    def progress(done: int, total: int, best: float | None) -> None:
        counts.append(done)
        if bar is not None:
            bar(done, total, best)

    start = time.perf_counter()
    try:
        result = atlas(
            args.total_length,
            _ratio(args.l2, args.n),
            _ratio(args.l3, args.n),
            args.failures,
            physical,
            symmetric=not args.asymmetric,
            connected=not args.allow_split,
            **goal,
            seed=args.seed,
            executor=args.scheduler,
            workers=args.workers,
            out=args.out,
            progress=progress,
            maxiter=args.maxiter,
            popsize=args.popsize,
            polish_evals=args.polish_evals,
            warm_start=not args.no_warm_start,
            connect_timeout=args.connect_timeout,
        )
    except KeyboardInterrupt:
        if bar is not None:
            bar.close()
        saved = counts[-1] if counts else 0
        print(
            f"{_PROG}: interrupted; {saved} cells are saved in {args.out!r}: run the same "
            "command again to resume",
            file=sys.stderr,
        )
        return _INTERRUPTED
    except ValueError as exc:
        message = str(exc)
        for field, option in (("l2_ratio", "--l2"), ("l3_ratio", "--l3")):
            if message.startswith(field):
                message = option + message[len(field) :]
        raise ValueError(message) from None
    except (ConnectionError, ImportError) as exc:
        print(f"{_PROG}: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"{_PROG}: error: cannot write --out file {args.out!r}: {exc}", file=sys.stderr)
        return 1
    finally:
        if bar is not None:
            bar.close()
    seconds = time.perf_counter() - start
    computed = len(result.cells) - (counts[0] if counts else 0)

    written = [args.out]
    outputs: list[tuple[str, str | None, Callable[[], bytes]]] = [
        ("--csv", args.csv, lambda: result.to_csv().encode()),
        ("--png", args.png, lambda: _figure_bytes(result, "png")),
        ("--svg", args.svg, lambda: _figure_bytes(result, "svg")),
    ]
    for option, target, render in outputs:
        if target is None:
            continue
        try:
            Path(target).write_bytes(render())
        except OSError as exc:
            print(f"{_PROG}: error: cannot write {option} file {target!r}: {exc}", file=sys.stderr)
            return 1
        written.append(target)

    if args.json:
        print(json.dumps(_summary(result, computed, seconds), indent=2))
        return 0
    print("\n".join(_report(result, computed, seconds, written)))
    return 0


def _report(result: Atlas, computed: int, seconds: float, written: list[str]) -> list[str]:
    n2, n3 = result.shape
    failed = result.failed
    unsuccessful = sum(1 for c in result.cells if not c.failed and not c.success)
    lines = [
        f"atlas of {n2} x {n3} cells, l1 + l2 + l3 = {result.total_length:g}: "
        f"{len(result.cells)} done, {len(failed)} failed"
        + (f", {unsuccessful} without a single-piece WF" if unsuccessful else "")
    ]
    if result.failure_probability is not None:
        p = ", ".join(f"{v:g}" for v in result.failure_probability)
        lines.append(f"objective: {result.score_label}, failure probabilities p = ({p})")
    best = result.best()
    if best is None:
        lines.append("no cell found an acceptable design")
    else:
        found = f"WF area {best.area:.6f} in {best.pieces} piece(s)"
        if result.objective != "WF":
            found = f"{result.score_label} {best.score:.6f} ({found})"
        lines += [
            f"best {found} at l2/l1 = {best.l2_ratio:g}, l3/l1 = {best.l3_ratio:g}",
            f"  links = [{', '.join(f'{v:.6g}' for v in best.links)}]",
            *_limits_text(best),
        ]
    rate = f" ({computed / seconds:.3g} cells/s)" if computed and seconds > 0 else ""
    read = len(result.cells) - computed
    lines.append(
        f"{computed} cells computed in {seconds:.1f} s{rate}"
        + (f"; {read} read from {written[0]!r}" if read else "")
    )
    for c in failed:
        lines.append(
            f"failed: cell {c.index} (l2/l1 = {c.l2_ratio:g}, l3/l1 = {c.l3_ratio:g}): {c.error}"
        )
    lines.append(f"wrote {', '.join(written)}")
    return lines
