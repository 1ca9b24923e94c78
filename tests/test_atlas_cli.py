"""Tests of ``ftws atlas`` (ftws.atlas_cli): the design atlas on the command line (issue 13)."""

from __future__ import annotations

import csv
import io
import json
import math
import socket
import sys
from pathlib import Path

import pytest

from ftws.atlas import Atlas
from ftws.atlas_cli import AtlasProgressBar, format_duration
from ftws.cli import main

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
# A 2 x 2 atlas with a tiny search per cell (about 12 evaluations each).
SMALL = ["--total-length", "3", "--l2", "0.5", "2", "--l3", "0.5", "2", "--n", "2"]
TINY = ["--maxiter", "0", "--popsize", "3", "--polish-evals", "3"]


class FakeTerminal(io.StringIO):
    """A stderr that says it is a terminal, so the progress bar is drawn."""

    def isatty(self) -> bool:
        return True


def _assert_one_line_error(err: str, *fragments: str) -> None:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("ftws: error: ")
    assert "Traceback" not in err
    for fragment in fragments:
        assert fragment in lines[0], lines[0]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture(scope="module")
def atlas_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str, str]:
    """One ``ftws atlas`` run on a local pool of one process, with every output."""
    folder = tmp_path_factory.mktemp("atlas")
    out, png, svg, table = (folder / name for name in ("a.jsonl", "a.png", "a.svg", "a.csv"))
    argv = ["atlas", *SMALL, *TINY, "--workers", "1", "--out", str(out)]
    argv += ["--png", str(png), "--svg", str(svg), "--csv", str(table)]
    stdout, stderr = io.StringIO(), FakeTerminal()
    old = sys.stdout, sys.stderr
    sys.stdout, sys.stderr = stdout, stderr
    try:
        status = main(argv)
    finally:
        sys.stdout, sys.stderr = old
    assert status == 0, stderr.getvalue()
    return folder, stdout.getvalue(), stderr.getvalue()


def test_atlas_writes_the_file_figures_and_table(atlas_run: tuple[Path, str, str]) -> None:
    folder, out, _ = atlas_run
    result = Atlas.from_jsonl(folder / "a.jsonl")
    assert result.complete and result.shape == (2, 2) and result.failed == ()
    assert result.total_length == 3.0 and result.maxiter == 0 and result.popsize == 3
    assert (folder / "a.png").read_bytes().startswith(PNG_SIGNATURE)
    assert b"<svg" in (folder / "a.svg").read_bytes()
    rows = list(csv.DictReader(io.StringIO((folder / "a.csv").read_text())))
    assert [float(r["area"]) for r in rows] == [c.area for c in result.cells]
    best = result.best()
    assert best is not None
    assert "atlas of 2 x 2 cells, l1 + l2 + l3 = 3: 4 done, 0 failed" in out
    assert f"best WF area {best.area:.6f} in 1 piece(s) at l2/l1 = {best.l2_ratio:g}" in out
    assert "4 cells computed in" in out and "wrote " in out


def test_progress_bar_on_a_terminal(atlas_run: tuple[Path, str, str]) -> None:
    _, _, err = atlas_run
    frames = err.split("\r")
    assert "0/4 cells  best WF --  left --" in frames[1]
    assert "4/4 cells" in frames[-1] and err.endswith("\n")


def test_rerun_resumes_and_json_summary(
    atlas_run: tuple[Path, str, str], capsys: pytest.CaptureFixture[str]
) -> None:
    folder, _, _ = atlas_run
    out = folder / "a.jsonl"
    before = out.read_bytes()
    assert main(["atlas", *SMALL, *TINY, "--workers", "1", "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["computed"] == 0 and summary["read"] == 4 and summary["failed"] == []
    assert summary["best"] == Atlas.from_jsonl(out).best().to_dict()  # type: ignore[union-attr]
    assert out.read_bytes() == before
    # Other parameters: refused, naming the difference, file untouched.
    assert main(["atlas", *SMALL, *TINY, "--seed", "4", "--out", str(out)]) == 2
    _assert_one_line_error(capsys.readouterr().err, "seed=0 in the file, 4 now")
    assert out.read_bytes() == before


@pytest.mark.parametrize(
    ("extra", "fragments"),
    [
        (["--n", "0"], ["--n must be an integer >= 1, got 0"]),
        (["--l2", "0", "3"], ["--l2: ratios must be positive, got lo=0.0, hi=3.0"]),
        (["--l3", "2", "1"], ["--l3: lo must be <= hi, got lo=2.0, hi=1.0"]),
        (["--total-length", "-1"], ["total_length must be positive, got -1.0"]),
        (["--failures", "4"], ["failures: unknown joint 4"]),
        (["--physical", "none", "5"], ["--physical: joint 2 needs two numbers"]),
        (["--workers", "0"], ["workers must be None or an integer >= 1, got 0"]),
    ],
)
def test_bad_input_is_one_line(
    extra: list[str], fragments: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "a.jsonl"
    assert main(["atlas", *SMALL, *TINY, "--out", str(out), *extra]) == 2
    _assert_one_line_error(capsys.readouterr().err, *fragments)


def test_one_value_per_axis_when_lo_equals_hi(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "a.jsonl"
    argv = ["atlas", "--total-length", "3", "--l2", "1", "1", "--l3", "1", "1", "--n", "5"]
    assert main([*argv, *TINY, "--workers", "1", "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["shape"] == [1, 1] and summary["best"]["links"] == [1.0, 1.0, 1.0]


def test_a_scheduler_that_does_not_answer(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    address = f"tcp://127.0.0.1:{_free_port()}"
    argv = ["atlas", *SMALL, *TINY, "--out", str(tmp_path / "a.jsonl")]
    assert main([*argv, "--scheduler", address, "--connect-timeout", "1"]) == 2
    _assert_one_line_error(capsys.readouterr().err, f"no Dask scheduler answered at '{address}'")


def test_workers_and_scheduler_exclude_each_other(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["atlas", *SMALL, "--out", "x.jsonl", "--workers", "2", "--scheduler", "tcp://h:1"]
    assert main(argv) == 2
    assert "not allowed with argument" in capsys.readouterr().err


def test_unwritable_out_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "missing" / "a.jsonl"
    assert main(["atlas", *SMALL, *TINY, "--out", str(out)]) == 1
    _assert_one_line_error(capsys.readouterr().err, "cannot write --out file")


def test_progress_bar_and_durations() -> None:
    buffer, times = FakeTerminal(), iter([100.0, 101.0, 103.0, 200.0])
    bar = AtlasProgressBar(buffer, width=4, clock=lambda: next(times))
    bar(2, 10, None)  # two cells read from a file: not counted in the rate
    bar(3, 10, 1.5)
    bar(4, 10, 2.25)
    frames = buffer.getvalue().split("\r")[1:]
    assert frames[0] == "[#   ]  2/10 cells  best WF --  left --"
    assert frames[1] == "[#   ]  3/10 cells  best WF 1.5  left 7s"  # 1 s per cell
    assert frames[2] == "[##  ]  4/10 cells  best WF 2.25  left 9s"  # 1.5 s per cell
    bar.close()
    assert buffer.getvalue().endswith("\n")
    assert [format_duration(s) for s in (0, 59.4, 60, 3599, 3600, -1)] == [
        "0s",
        "59s",
        "1m00s",
        "59m59s",
        "1h00m",
        "--",
    ]


# -- --objective expected ---------------------------------------------------------------
P = ["--failure-probability", "0.5", "0.3", "0.2"]


def test_expected_objective(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out, png = tmp_path / "e.jsonl", tmp_path / "e.png"
    argv = ["atlas", *SMALL, *TINY, "--workers", "1", "--out", str(out), "--png", str(png)]
    assert main([*argv, "--objective", "expected", *P]) == 0
    text = capsys.readouterr().out
    result = Atlas.from_jsonl(out)
    assert result.objective == "expected" and result.failure_probability == (0.5, 0.3, 0.2)
    best = result.best()
    assert best is not None
    assert "objective: expected area, failure probabilities p = (0.5, 0.3, 0.2)" in text
    assert f"best expected area {best.score:.6f} (WF area {best.area:.6f} in " in text
    assert png.read_bytes().startswith(PNG_SIGNATURE)
    # Resumed with --json: the summary names the objective; a WF run on the file is refused.
    assert main([*argv, "--objective", "expected", *P, "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["computed"] == 0 and summary["objective"] == "expected"
    assert summary["failure_probability"] == [0.5, 0.3, 0.2]
    assert summary["best"]["score"] == best.score
    assert main(argv) == 2
    _assert_one_line_error(capsys.readouterr().err, "objective='expected' in the file, 'WF' now")


def test_failure_rates_become_probabilities(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "r.jsonl"
    argv = ["atlas", "--total-length", "3", "--l2", "1", "1", "--l3", "1", "1", *TINY]
    argv += ["--workers", "1", "--out", str(out), "--objective", "expected", "--json"]
    assert main([*argv, "--failure-rates", "1e-3", "0", "2e-3", "--mission-time", "100"]) == 0
    summary = json.loads(capsys.readouterr().out)
    expected = [-math.expm1(-0.1), 0.0, -math.expm1(-0.2)]
    assert summary["failure_probability"] == expected
    assert Atlas.from_jsonl(out).failure_probability == tuple(expected)


@pytest.mark.parametrize(
    ("extra", "fragments"),
    [
        (["--objective", "expected"], ["--objective expected needs --failure-probability"]),
        (P, ["--failure-probability and --failure-rates go with --objective expected"]),
        (
            ["--objective", "expected", "--failure-probability", "2", "0", "0"],
            ["--failure-probability: failure_probability[0] (joint 1) must be <= 1, got 2.0"],
        ),
        (
            ["--objective", "expected", "--failure-probability", "0.1", "-0.2", "0.1"],
            ["failure_probability[1] (joint 2) must be >= 0, got -0.2"],
        ),
        (
            ["--objective", "expected", "--failure-probability", "0", "0", "0"],
            ["failure_probability must be positive for at least one joint"],
        ),
        (
            ["--objective", "expected", "--failure-probability", "0.1", "0.2"],
            ["failure_probability must have 3 entries (one per joint), got 2"],
        ),
        (
            ["--objective", "expected", "--failure-rates", "1", "1", "1"],
            ["--failure-rates need --mission-time"],
        ),
    ],
)
def test_bad_probabilities_are_one_line(
    extra: list[str], fragments: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "a.jsonl"
    assert main(["atlas", *SMALL, *TINY, "--out", str(out), *extra]) == 2
    _assert_one_line_error(capsys.readouterr().err, *fragments)
    assert not out.exists()  # refused before any file is written


def test_progress_bar_names_the_score() -> None:
    buffer, times = FakeTerminal(), iter([0.0, 1.0])
    bar = AtlasProgressBar(buffer, width=4, clock=lambda: next(times), label="expected area")
    bar(0, 2, None)
    bar(1, 2, 4.5)
    frames = buffer.getvalue().split("\r")[1:]
    assert frames == [
        "[    ] 0/2 cells  best expected area --  left --",
        "[##  ] 1/2 cells  best expected area 4.5  left 1s",
    ]
