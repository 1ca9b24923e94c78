"""Tests of ``ftws task check`` and ``ftws task design`` (ftws.task_cli)."""

from __future__ import annotations

import io
import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

import ftws
from ftws.cli import main

PAPER = ["--links", "1", "2", "1", "--artificial", "-11", "11", "-100", "100", "-150", "150"]
PAPER_ARTIFICIAL = [(-11, 11), (-100, 100), (-150, 150)]
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
QUICK = ["--maxiter", "2", "--popsize", "3", "--polish-evals", "10"]

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "docs"))
import tasks_figure  # noqa: E402  (docs/tasks.md's path that breaks after joint 3 locks)


def _one_line_error(err: str, *fragments: str) -> None:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("ftws: error: ") and "Traceback" not in err
    for fragment in fragments:
        assert fragment in lines[0], lines[0]


@pytest.fixture
def points_file(tmp_path: Path) -> Path:
    path = tmp_path / "pts.csv"
    path.write_text("x,y\n0.0,2.1\n3.7,1.3\n0.2,2.0\n")
    return path


@pytest.fixture
def arc_file(tmp_path: Path) -> Path:
    path = tmp_path / "arc.geojson"
    ftws.Task(path=tasks_figure.PATH).to_file(path)
    return path


ARC_ROBOT = ["--links", "1", "1", "1", "--physical", "-60", "60", "none", "none", "--failures", "3"]


# -- check -----------------------------------------------------------------------------
def test_check_prints_the_regions_and_the_verdict(
    capsys: pytest.CaptureFixture[str], points_file: Path
) -> None:
    assert main(["task", "check", *PAPER, "--task", str(points_file)]) == 0
    out, err = capsys.readouterr()
    assert err == ""
    ws = ftws.compute((1, 2, 1), PAPER_ARTIFICIAL)
    report = ws.check_task(ftws.Task.from_file(points_file))
    rows = {line.split()[0]: line for line in out.splitlines() if line[:2] in ("W0", "W1", "WF")}
    assert rows["WF"].endswith("1 of 3 points") and rows["W0"].endswith("0 of 3 points")
    assert f"{ws.area('WF'):.6f}" in rows["WF"]
    assert f"Task: points, 3 points ({points_file})" in out
    assert f"margin {report.margin:+.4g}" in out
    assert "(3.7, 1.3) #1: not in W1, W2, W3" in out
    assert out.rstrip().endswith("Failure tolerant: no")


def test_check_json_is_the_reports_summary(
    capsys: pytest.CaptureFixture[str], points_file: Path
) -> None:
    assert main(["task", "check", *PAPER, "--task", str(points_file), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    ws = ftws.compute((1, 2, 1), PAPER_ARTIFICIAL)
    summary = ws.check_task(ftws.Task.from_file(points_file)).summary()
    assert data["report"] == json.loads(json.dumps(summary))  # same floats through JSON
    assert data["areas"]["WF"] == ws.area("WF") and data["task_file"] == str(points_file)


def test_check_a_path_that_breaks_and_draw_it(
    capsys: pytest.CaptureFixture[str], arc_file: Path, tmp_path: Path
) -> None:
    png, svg = tmp_path / "arc.png", tmp_path / "arc.svg"
    argv = ["task", "check", *ARC_ROBOT, "--artificial", "-60", "60", "-150", "150", "20", "55"]
    assert main([*argv, "--task", str(arc_file), "--png", str(png), "--svg", str(svg)]) == 0
    out = capsys.readouterr().out
    assert "Inside WF: yes" in out
    assert "After joint 3 locks in (20.00, 40.00) deg: the path breaks" in out
    assert out.count("wrote ") == 2 and png.read_bytes().startswith(PNG_SIGNATURE)
    assert ET.parse(svg).getroot().findall(".//{http://www.w3.org/2000/svg}path")


def test_check_an_area_by_kind(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    ring = tmp_path / "ring.csv"
    ring.write_text("-0.2,1.9\n0.2,1.9\n0.2,3.4\n-0.2,3.4\n")
    assert main(["task", "check", *PAPER, "--task", str(ring), "--kind", "area", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["report"]["kind"] == "area" and 0.0 < data["report"]["coverage"] < 1.0


@pytest.mark.parametrize(
    ("content", "name", "fragments"),
    [
        ("", "empty.csv", ["empty.csv", "empty"]),
        ("0,1\nnan,2\n", "nan.csv", ["nan.csv", "finite"]),
        ("0,0\n1,1\n1,0\n0,1\n", "bowtie.csv", ["self-crossing"]),
        ("0,1\n", "task.txt", ["unknown file type '.txt'"]),
        ('{"type": "Polygon", "coordinates": [[[0, 0], [1, 0]', "bad.geojson", ["bad.geojson"]),
        ("0,1\n2\n", "short.csv", ["short.csv", "line 2"]),
        ("\n".join(["0.5,0.5"] * 100_001) + "\n", "big.csv", ["at most 100000 points"]),
    ],
)
def test_bad_task_files_exit_2_with_one_line(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, content: str, name: str, fragments: list
) -> None:
    path = tmp_path / name
    path.write_text(content)
    kind = ["--kind", "area"] if name == "bowtie.csv" else []
    assert main(["task", "check", *PAPER, "--task", str(path), *kind]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    _one_line_error(err, *fragments)


def test_missing_task_file_and_unwritable_figure(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, points_file: Path
) -> None:
    assert main(["task", "check", *PAPER, "--task", str(tmp_path / "none.csv")]) == 2
    _one_line_error(capsys.readouterr().err, "does not exist")
    target = tmp_path / "no-dir" / "t.png"
    assert main(["task", "check", *PAPER, "--task", str(points_file), "--png", str(target)]) == 1
    _one_line_error(capsys.readouterr().err, "--png", "no-dir")


# -- design ----------------------------------------------------------------------------
def test_design_finds_limits_for_a_path_that_breaks(
    capsys: pytest.CaptureFixture[str], arc_file: Path
) -> None:
    argv = ["task", "design", *ARC_ROBOT, "--task", str(arc_file), "--asymmetric"]
    argv += ["--fix", "1", "-60", "60", "--fix", "2", "-150", "150", "--bound", "3", "0", "60"]
    assert main([*argv, *QUICK, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["success"] and data["task_report"]["ok"] and data["objective"] == "margin"
    ws = ftws.compute(data["links"], data["artificial"], data["physical"], data["failures"])
    report = ws.check_task(ftws.Task.from_file(arc_file))
    assert report.ok and data["score"] == report.margin == data["task_report"]["margin"]
    assert data["area"] == ws.area("WF") == data["areas"]["WF"]
    assert data["artificial"][2][0] >= 40.0 - 1e-6  # below 40 deg the path breaks
    assert main([*argv, *QUICK]) == 0
    out = capsys.readouterr().out
    assert out.startswith("design for the task found: the path lies in WF with margin")
    assert "A1 = ±60.0000°" in out and "Failure tolerant: yes" in out


def test_design_of_an_infeasible_task_says_so(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = tmp_path / "far.csv"
    path.write_text("2.9,0\n-2.9,0\n1.5,0.5\n")
    argv = ["task", "design", "--links", "1", "1", "1", "--task", str(path), *QUICK]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert out.startswith("design for the task not found: no limits found put all 3 points")
    assert "Failure tolerant: no" in out


def test_design_draws_progress_on_a_terminal(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, points_file: Path
) -> None:
    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    near = points_file.with_name("near.csv")
    near.write_text("0.0,2.1\n0.2,2.0\n")
    fake = Terminal()
    monkeypatch.setattr(sys, "stderr", fake)
    argv = ["task", "design", "--links", "1", "2", "1", "--task", str(near), "--json", *QUICK]
    assert main(argv) == 0
    json.loads(capsys.readouterr().out)  # stdout stays pure JSON
    drawn = fake.getvalue()
    assert drawn.startswith("\r[") and drawn.endswith("\n") and "100%  best margin " in drawn


@pytest.mark.parametrize(
    ("argv", "fragments"),
    [
        (["--task", "{near}", "--links", "1", "1", "1"], None),
        (["--task", "{far}", "--links", "1", "1", "1"], ["task point #0 (3.5, 0)", "reach 3"]),
        (["--task", "{near}", "--links", "1", "1", "3"], ["inside the hole of radius 1"]),
        (
            ["--task", "{near}", "--links", "1", "1", "1", "--fix", "4", "0", "1"],
            ["--fix: joint must be 1, 2 or 3"],
        ),
        (
            ["--task", "{near}", "--links", "1", "1", "1", "--failures", "5"],
            ["failures: unknown joint 5"],
        ),
    ],
)
def test_design_bad_input_exits_2(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, argv: list[str], fragments: list | None
) -> None:
    near, far = tmp_path / "near.csv", tmp_path / "far.csv"
    near.write_text("0.3,0.2\n")  # 0.36 from the base
    far.write_text("3.5,0\n")
    argv = [a.format(near=near, far=far) for a in argv]
    if fragments is None:  # the near point itself is fine for L = [1, 1, 1]
        assert (
            main(
                [
                    "task",
                    "design",
                    *argv,
                    "--maxiter",
                    "0",
                    "--popsize",
                    "2",
                    "--polish-evals",
                    "0",
                    "--json",
                ]
            )
            == 0
        )
        capsys.readouterr()
        return
    assert main(["task", "design", *argv]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    _one_line_error(err, *fragments)


def test_task_help(capsys: pytest.CaptureFixture[str]) -> None:
    for argv in (["task", "--help"], ["task", "check", "--help"], ["task", "design", "--help"]):
        assert main(argv) == 0
        assert "usage: ftws task" in capsys.readouterr().out
