"""Tests of the ``ftws`` command line (ftws.cli), in-process and as the installed script."""

from __future__ import annotations

import io
import json
import math
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

import ftws
from ftws.cli import ProgressBar, main, physical_from_tokens

PAPER = ["--links", "1", "2", "1", "--artificial", "-11", "11", "-100", "100", "-150", "150"]
PAPER_ARTIFICIAL = [(-11, 11), (-100, 100), (-150, 150)]
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def paper_ws() -> ftws.Workspace:
    return ftws.compute((1, 2, 1), PAPER_ARTIFICIAL)


def _assert_one_line_error(err: str, *fragments: str) -> None:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("ftws: error: ")
    assert "Traceback" not in err
    for fragment in fragments:
        assert fragment in lines[0]


def test_table_output(capsys: pytest.CaptureFixture[str], paper_ws: ftws.Workspace) -> None:
    assert main(["compute", *PAPER]) == 0
    out, err = capsys.readouterr()
    assert err == ""
    assert "L = [1, 2, 1], A = [±11°, ±100°, ±150°], F = {1, 2, 3}" in out
    rows = {
        line.split()[0]: line.split()[1:]
        for line in out.splitlines()
        if len(line.split()) == 3 and line.split()[0] in ftws.REGION_NAMES
    }
    assert list(rows) == list(ftws.REGION_NAMES)
    for name in ftws.REGION_NAMES:
        area, pieces = rows[name]
        # The table prints six decimals.
        assert float(area) == pytest.approx(paper_ws.area(name), abs=5e-7)
        assert int(pieces) == paper_ws.components(name)
    percent = 100 * paper_ws.area("WF") / paper_ws.area("W0")
    assert f"WF is {percent:.2f} % of W0" in out


def test_json_matches_compute(capsys: pytest.CaptureFixture[str], paper_ws: ftws.Workspace) -> None:
    assert main(["compute", *PAPER, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data) == {"robot", "areas", "components", "wf_percent_of_w0"}
    assert data["robot"] == paper_ws.robot.to_degrees()
    for name in ftws.REGION_NAMES:
        # Same computation, same floats; JSON round-trips doubles exactly.
        assert data["areas"][name] == paper_ws.area(name)
        assert data["components"][name] == paper_ws.components(name)
    expected = 100 * paper_ws.area("WF") / paper_ws.area("W0")
    assert data["wf_percent_of_w0"] == pytest.approx(expected, rel=1e-12)


def test_json_with_physical_limits_and_failures(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["compute", *PAPER, "--physical", "none", "-170", "170", "NONE", "--failures", "3"]
    assert main([*argv, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["robot"]["physical"] == [None, [-170.0, 170.0], None]
    assert data["robot"]["failures"] == [3]
    ws = ftws.compute((1, 2, 1), PAPER_ARTIFICIAL, [None, (-170, 170), None], (3,))
    assert data["areas"] == {name: ws.area(name) for name in ftws.REGION_NAMES}


def test_json_empty_w0_gives_null_percent(capsys: pytest.CaptureFixture[str]) -> None:
    zero = ["--links", "1", "2", "1", "--artificial", "0", "0", "0", "0", "0", "0"]
    assert main(["compute", *zero, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["areas"]["W0"] == 0.0
    assert data["wf_percent_of_w0"] is None
    assert main(["compute", *zero]) == 0
    assert "WF is n/a of W0" in capsys.readouterr().out


def test_png_and_svg_files(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    png, svg = tmp_path / "ws.png", tmp_path / "ws.svg"
    assert main(["compute", *PAPER, "--png", str(png), "--svg", str(svg), "--candidates"]) == 0
    out = capsys.readouterr().out
    assert f"wrote {png}" in out and f"wrote {svg}" in out
    assert png.read_bytes().startswith(PNG_SIGNATURE)
    root = ET.parse(svg).getroot()
    assert root.findall(".//{http://www.w3.org/2000/svg}path")


def test_json_output_stays_pure_json_with_files(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    png = tmp_path / "ws.png"
    assert main(["compute", *PAPER, "--png", str(png), "--json"]) == 0
    json.loads(capsys.readouterr().out)
    assert png.exists()


def test_unwritable_file_exits_1(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    target = tmp_path / "missing-dir" / "ws.png"
    assert main(["compute", *PAPER, "--png", str(target)]) == 1
    _assert_one_line_error(capsys.readouterr().err, "--png", "missing-dir")


@pytest.mark.parametrize(
    ("argv", "fragments"),
    [
        (
            ["--links", "1", "-2", "1", *PAPER[4:]],
            ["links[1] (l2) must be positive", "-2.0"],
        ),
        (
            ["--links", "nan", "2", "1", *PAPER[4:]],
            ["links[0] (l1) must be a finite number", "nan"],
        ),
        (
            [*PAPER[:4], "--artificial", "10", "-10", "-100", "100", "-150", "150"],
            ["artificial[0] (joint 1)", "lo must be <= hi", "lo=10.0, hi=-10.0"],
        ),
        ([*PAPER, "--failures", "4"], ["failures", "unknown joint 4", "1, 2, 3"]),
        ([*PAPER, "--physical", "none", "5"], ["--physical", "joint 2", "'5'"]),
        ([*PAPER, "--physical", "none", "-5", "5", "x", "y"], ["--physical", "joint 3", "'x'"]),
        ([*PAPER, "--physical", "none", "none", "none", "none"], ["--physical", "3 joints"]),
        (
            [*PAPER, "--physical", "-5", "5", "none", "none"],
            ["artificial[0] (joint 1)", "must lie inside physical[0]"],
        ),
    ],
)
def test_bad_input_exits_2_with_one_line(
    capsys: pytest.CaptureFixture[str], argv: list[str], fragments: list[str]
) -> None:
    assert main(["compute", *argv]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    _assert_one_line_error(err, *fragments)


@pytest.mark.parametrize(
    "argv",
    [
        [],
        ["sweep"],
        ["compute"],
        ["compute", "--links", "1", "2", *PAPER[4:]],
        ["compute", "--links", "1", "x", "1", *PAPER[4:]],
        ["compute", *PAPER, "--failures", "one"],
    ],
)
def test_usage_errors_exit_2(capsys: pytest.CaptureFixture[str], argv: list[str]) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "usage: ftws" in err
    assert "Traceback" not in err


def test_help_exits_0(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["compute", "--help"]) == 0
    assert "--artificial" in capsys.readouterr().out


def test_physical_from_tokens() -> None:
    assert physical_from_tokens(None) is None
    assert physical_from_tokens(["-170", "170", "none", "0", "90"]) == [
        (-170.0, 170.0),
        None,
        (0.0, 90.0),
    ]
    # Range rules are the engine's business: the parser only pairs the numbers.
    assert physical_from_tokens(["10", "-10", "none", "none"]) == [(10.0, -10.0), None, None]
    with pytest.raises(ValueError, match=r"--physical must describe 3 joints .* got 0 in ''"):
        physical_from_tokens([])
    with pytest.raises(ValueError, match=r"--physical: expected a number or 'none' for joint 1"):
        physical_from_tokens(["free", "none", "none"])
    with pytest.raises(ValueError, match=r"--physical: joint 3 needs two numbers"):
        physical_from_tokens(["none", "none", "1"])


def test_installed_console_script(paper_ws: ftws.Workspace) -> None:
    script = Path(sys.executable).parent / "ftws"
    assert script.exists(), f"console script not installed at {script}"
    result = subprocess.run(
        [str(script), "compute", *PAPER, "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    for name in ftws.REGION_NAMES:
        # Another process, same deterministic computation.
        assert math.isclose(data["areas"][name], paper_ws.area(name), rel_tol=1e-12)


def test_installed_console_script_error_exit() -> None:
    script = Path(sys.executable).parent / "ftws"
    result = subprocess.run(
        [str(script), "compute", "--links", "1", "-2", "1", *PAPER[4:]],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 2
    assert result.stdout == ""
    _assert_one_line_error(result.stderr, "links[1] (l2) must be positive")


# -- ftws optimize -------------------------------------------------------------
# A search over A3 only, kept short: the options are under test, not the optimum.
QUICK_OPTIMIZE = [
    "optimize",
    "--links",
    "1",
    "2",
    "1",
    "--fix",
    "1",
    "-11",
    "11",
    "--fix",
    "2",
    "-100",
    "100",
    "--maxiter",
    "1",
    "--popsize",
    "3",
    "--polish-evals",
    "4",
]


def test_optimize_json_matches_compute(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([*QUICK_OPTIMIZE, "--json"]) == 0
    out, err = capsys.readouterr()
    assert err == ""  # no progress bar when stderr is not a terminal
    data = json.loads(out)
    assert data["artificial"][:2] == [[-11.0, 11.0], [-100.0, 100.0]]
    lo, hi = data["artificial"][2]
    assert lo == -hi and 0.0 <= hi <= 180.0
    ws = ftws.compute(data["links"], data["artificial"], data["physical"], data["failures"])
    # Same design, same deterministic computation: the areas are equal floats.
    assert data["area"] == ws.area("WF") == data["areas"]["WF"]
    assert data["components"] == ws.components("WF") == 1
    assert data["success"] is True and data["evaluations"] >= 1


def test_optimize_table(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(QUICK_OPTIMIZE) == 0
    out = capsys.readouterr().out
    assert out.startswith("best WF area ")
    assert "A1 = ±11.0000°" in out and "A2 = ±100.0000°" in out
    assert "evaluations in" in out and "(seed 0)" in out
    assert "region" in out and "WF is" in out


def test_optimize_same_seed_same_output(capsys: pytest.CaptureFixture[str]) -> None:
    results = []
    for _ in range(2):
        assert main([*QUICK_OPTIMIZE, "--seed", "3", "--json"]) == 0
        data = json.loads(capsys.readouterr().out)
        results.append((data["artificial"], data["area"]))
    assert results[0] == results[1]


def test_optimize_asymmetric_split_links_and_bounds(capsys: pytest.CaptureFixture[str]) -> None:
    argv = [
        "optimize",
        "--links",
        "1",
        "1",
        "1",
        "--asymmetric",
        "--allow-split",
        "--bound",
        "3",
        "-120",
        "30",
        "--optimize-links",
        "--total-length",
        "3",
        "--maxiter",
        "0",
        "--popsize",
        "2",
        "--polish-evals",
        "2",
        "--json",
    ]
    assert main(argv) == 0
    data = json.loads(capsys.readouterr().out)
    assert sum(data["links"]) == pytest.approx(3.0, abs=1e-12)  # lengths rounded to 1e-9
    assert -120.0 <= data["artificial"][2][0] <= data["artificial"][2][1] <= 30.0
    ws = ftws.compute(data["links"], data["artificial"])
    assert data["area"] == ws.area("WF")


@pytest.mark.parametrize(
    ("argv", "fragments"),
    [
        (["--fix", "4", "0", "1"], ["--fix", "joint must be 1, 2 or 3", "4"]),
        (["--fix", "1", "0", "1", "--fix", "1", "0", "2"], ["--fix", "joint 1 is given twice"]),
        (["--fix", "1", "5", "-5"], ["fixed[1]", "lo must be <= hi"]),
        (["--bound", "2", "0", "200"], ["bounds[2]", "symmetric=True", "<= 180"]),
        (["--total-length", "3"], ["total_length=3.0 needs optimize_links=True"]),
        (["--optimize-links", "--total-length", "0"], ["total_length must be positive"]),
        (["--physical", "10", "90", "none", "none"], ["symmetric=True", "physical[0]"]),
        (["--fix", "1", "-100", "100", "--physical", "-90", "90", "none", "none"], ["fixed[1]"]),
        (["--maxiter", "-1"], ["maxiter must be an integer >= 0"]),
        (["--failures", "5"], ["failures", "unknown joint 5"]),
    ],
)
def test_optimize_bad_input_exits_2(
    capsys: pytest.CaptureFixture[str], argv: list[str], fragments: list[str]
) -> None:
    assert main(["optimize", "--links", "1", "1", "1", *argv]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    _assert_one_line_error(err, *fragments)


def test_progress_bar_redraws_one_line() -> None:
    buffer = io.StringIO()
    bar = ProgressBar(buffer, width=10)
    bar(0.0, 0.0)
    bar(0.0, 0.0)  # unchanged: not redrawn
    bar(0.5, 1.234)
    bar(2.0, 3.5)  # clamped to 100 %
    bar.close()
    text = buffer.getvalue()
    assert text == (
        "\r[          ]   0%  best WF 0"
        "\r[#####     ]  50%  best WF 1.234"
        "\r[##########] 100%  best WF 3.5\n"
    )
    bar.close()  # nothing more drawn: no second newline
    assert buffer.getvalue() == text


def test_optimize_draws_progress_on_a_terminal(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    fake = Terminal()
    monkeypatch.setattr(sys, "stderr", fake)
    assert main([*QUICK_OPTIMIZE, "--json"]) == 0
    json.loads(capsys.readouterr().out)  # stdout stays pure JSON
    drawn = fake.getvalue()
    assert drawn.startswith("\r[") and drawn.endswith("\n")
    assert "100%  best WF " in drawn


# -- ftws sweep ------------------------------------------------------------------
SWEEP = [*PAPER[:4], "--artificial", "-11", "11", "-100", "100", "-150", "150"]


def test_sweep_table_tells_the_paper_story(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["sweep", *SWEEP, "--vary", "A3", "--from", "150", "--to", "90", "--step", "10"]
    assert main(argv) == 0
    out, err = capsys.readouterr()
    assert err == ""
    lines = out.strip().splitlines()
    assert lines[0].split() == ["A3", *ftws.REGION_NAMES, "WF", "pieces"]
    rows = {float(line.split()[0]): line.split()[1:] for line in lines[1:]}
    assert list(rows) == [150.0, 140.0, 130.0, 120.0, 110.0, 100.0, 90.0]
    wf = {v: float(cells[4]) for v, cells in rows.items()}
    pieces = {v: int(cells[5]) for v, cells in rows.items()}
    assert pieces[150.0] == pieces[100.0] == 1 and pieces[90.0] == 2
    assert wf[100.0] > 2 * wf[150.0]
    ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-120, 120)])
    for k, name in enumerate(ftws.REGION_NAMES):
        # The table prints six decimals.
        assert float(rows[120.0][k]) == pytest.approx(ws.area(name), abs=5e-7)


def test_sweep_json_csv_png_svg(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    csv_path, png, svg = tmp_path / "s.csv", tmp_path / "s.png", tmp_path / "s.svg"
    argv = [
        "sweep",
        *SWEEP,
        "--vary",
        "L2",
        "--from",
        "1.5",
        "--to",
        "2",
        "--step",
        "0.25",
        "--csv",
        str(csv_path),
        "--png",
        str(png),
        "--svg",
        str(svg),
        "--json",
    ]
    assert main(argv) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["vary"] == "L2"
    assert [row["value"] for row in data["rows"]] == [1.5, 1.75, 2.0]
    ws = ftws.compute((1, 1.75, 1), PAPER_ARTIFICIAL)
    assert data["rows"][1]["WF"] == ws.area("WF")
    assert data["rows"][1]["WF_pieces"] == ws.components("WF")
    lines = csv_path.read_text().splitlines()
    assert lines[0] == "value,W0,W1,W2,W3,WF,W0_pieces,W1_pieces,W2_pieces,W3_pieces,WF_pieces"
    assert len(lines) == 4
    # CSV keeps full precision: the WF cell of the middle row is the exact float.
    assert float(lines[2].split(",")[5]) == ws.area("WF")
    assert png.read_bytes().startswith(PNG_SIGNATURE)
    assert ET.parse(svg).getroot().findall(".//{http://www.w3.org/2000/svg}path")


@pytest.mark.parametrize(
    ("argv", "fragments"),
    [
        (
            ["--vary", "B3", "--from", "1", "--to", "2", "--step", "1"],
            ["vary must be one of", "B3"],
        ),
        (["--vary", "A3", "--from", "1", "--to", "2", "--step", "0"], ["--step", "positive"]),
        (["--vary", "A3", "--from", "0", "--to", "1", "--step", "1e-6"], ["at most 10000"]),
        (["--vary", "A3", "--from", "5", "--to", "-5", "--step", "5"], ["sweep A3=-5", "lo"]),
        (["--vary", "L1", "--from", "0", "--to", "1", "--step", "1"], ["sweep L1=0", "positive"]),
    ],
)
def test_sweep_bad_input_exits_2(
    capsys: pytest.CaptureFixture[str], argv: list[str], fragments: list[str]
) -> None:
    assert main(["sweep", *SWEEP, *argv]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    _assert_one_line_error(err, *fragments)


def test_sweep_unwritable_file_exits_1(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    target = tmp_path / "missing-dir" / "s.csv"
    argv = ["sweep", *SWEEP, "--vary", "A3", "--from", "100", "--to", "100", "--step", "1"]
    assert main([*argv, "--csv", str(target)]) == 1
    _assert_one_line_error(capsys.readouterr().err, "--csv", "missing-dir")


def test_new_subcommands_help(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["optimize", "--help"]) == 0
    assert "--allow-split" in capsys.readouterr().out
    assert main(["sweep", "--help"]) == 0
    assert "--vary" in capsys.readouterr().out


# -- ftws compute --map / --geojson / --failure-probability -------------------------
P = ["--failure-probability", "0.05", "0.03", "0.02"]


def test_compute_map_prints_the_cell_table(
    capsys: pytest.CaptureFixture[str], paper_ws: ftws.Workspace
) -> None:
    assert main(["compute", *PAPER, "--map"]) == 0
    out = capsys.readouterr().out
    tm = paper_ws.tolerance_map()
    assert "Tolerance map: the cells of W0 by the failures their points survive" in out
    for row in tm.rows():
        label = "{" + ", ".join(map(str, row["survives"])) + "}"  # type: ignore[call-overload]
        line = next(line for line in out.splitlines() if line.startswith(label + " "))
        area, share, _, pieces = line[len(label) :].split()
        assert float(area) == pytest.approx(row["area"], abs=5e-7)  # six decimals
        assert int(pieces) == row["pieces"]
    assert "Expected area" not in out  # no probabilities, no expected area


def test_compute_expected_area_json_and_geojson(
    capsys: pytest.CaptureFixture[str], paper_ws: ftws.Workspace, tmp_path: Path
) -> None:
    target = tmp_path / "ws.geojson"
    assert main(["compute", *PAPER, "--map", *P, "--geojson", str(target), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    p = (0.05, 0.03, 0.02)
    assert data["expected_area"] == paper_ws.expected_area(p)
    assert data["weights"] == list(ftws.failure_weights((1, 2, 3), p))
    rows = paper_ws.tolerance_map().rows()
    assert [r["name"] for r in data["tolerance_map"]] == [r["name"] for r in rows]
    w = data["weights"]
    for row in data["tolerance_map"]:
        assert row["survival"] == pytest.approx(sum(w[j - 1] for j in row["survives"]), abs=1e-15)
    geo = json.loads(target.read_text())
    assert geo == json.loads(json.dumps(paper_ws.to_geojson(p)))
    assert main(["compute", *PAPER, *P]) == 0  # the table says it too, without --map
    out = capsys.readouterr().out
    assert f"Expected area still reachable after one failure: {data['expected_area']:.6f}" in out
    assert "Tolerance map" not in out and f"wrote {target}" not in out


def test_compute_failure_rates_with_mission_time(
    capsys: pytest.CaptureFixture[str], paper_ws: ftws.Workspace
) -> None:
    argv = ["compute", *PAPER, "--failure-rates", "1e-3", "2e-3", "5e-4", "--mission-time", "50"]
    assert main([*argv, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    expected = paper_ws.expected_area(failure_rates=(1e-3, 2e-3, 5e-4), mission_time=50.0)
    assert data["expected_area"] == expected


@pytest.mark.parametrize(
    ("extra", "fragments"),
    [
        (
            ["--failure-probability", "0.1", "-0.2", "0.1"],
            ["--failure-probability", "[1]", "must be >= 0", "-0.2"],
        ),
        (["--failure-probability", "0.1", "nan", "0.1"], ["joint 2", "finite", "nan"]),
        (["--failure-probability", "0.1", "0.1"], ["must have 3 entries (one per joint), got 2"]),
        (
            ["--failure-probability", "0", "0", "0.3", "--failures", "1", "2"],
            ["positive for at least one joint of the failure set (1, 2)"],
        ),
        (["--failure-rates", "1e-3", "1e-3", "1e-3"], ["--failure-rates need --mission-time"]),
        (
            ["--failure-rates", "1e-3", "1e-3", "1e-3", "--mission-time", "0"],
            ["mission_time must be a positive finite number"],
        ),
        (
            ["--failure-probability", "0.1", "0.1", "0.1", "--mission-time", "3"],
            ["--mission-time goes with --failure-rates"],
        ),
    ],
)
def test_compute_bad_probabilities_exit_2(
    capsys: pytest.CaptureFixture[str], extra: list[str], fragments: list[str]
) -> None:
    assert main(["compute", *PAPER, "--map", *extra]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    _assert_one_line_error(err, *fragments)


def test_compute_unwritable_geojson_exits_1(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    assert main(["compute", *PAPER, "--geojson", str(tmp_path / "no" / "ws.geojson")]) == 1
    _assert_one_line_error(capsys.readouterr().err, "--geojson")


# -- ftws optimize --objective expected ----------------------------------------------
def test_optimize_expected_objective(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([*QUICK_OPTIMIZE, "--objective", "expected", *P, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    ws = ftws.compute(data["links"], data["artificial"], data["physical"], data["failures"])
    assert data["objective"] == "expected"
    assert data["score"] == ws.expected_area((0.05, 0.03, 0.02))
    assert data["area"] == ws.area("WF")
    assert main([*QUICK_OPTIMIZE, "--objective", "expected", *P]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"best expected area {data['score']:.6f} (WF area ")


@pytest.mark.parametrize(
    ("extra", "fragments"),
    [
        (["--objective", "expected"], ["--objective expected needs --failure-probability"]),
        (P, ["go with --objective expected"]),
        (
            ["--objective", "expected", "--failure-probability", "2", "0", "0"],
            ["failure_probability[0] (joint 1) must be <= 1, got 2.0"],
        ),
    ],
)
def test_optimize_bad_objective_exits_2(
    capsys: pytest.CaptureFixture[str], extra: list[str], fragments: list[str]
) -> None:
    assert main([*QUICK_OPTIMIZE, *extra]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    _assert_one_line_error(err, *fragments)


def test_optimize_expected_progress_label(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    fake = Terminal()
    monkeypatch.setattr(sys, "stderr", fake)
    assert main([*QUICK_OPTIMIZE, "--objective", "expected", *P, "--json"]) == 0
    capsys.readouterr()
    assert "100%  best expected area " in fake.getvalue()


def test_gradient_table_and_json(
    capsys: pytest.CaptureFixture[str], paper_ws: ftws.Workspace
) -> None:
    want = dict(paper_ws.area_gradient("W1").items())
    assert main(["compute", *PAPER, "--gradient", "W1"]) == 0
    out = capsys.readouterr().out
    assert "d area(W1) / d parameter" in out
    printed = {
        line.split()[0]: float(line.split()[1])
        for line in out.splitlines()
        if len(line.split()) in (2, 3) and line.split()[0] in want
    }
    assert set(printed) == set(want)
    for name, value in want.items():
        assert printed[name] == pytest.approx(value, rel=1e-5, abs=1e-9)
    sizes = [abs(v) for v in printed.values()]
    assert sizes == sorted(sizes, reverse=True)  # the largest first
    assert main(["compute", *PAPER, "--gradient", "--json"]) == 0  # WF by default
    data = json.loads(capsys.readouterr().out)["gradient"]
    assert data["region"] == "WF" and set(data["kinks"]) <= set(data["per_degree_and_length"])
    wf = paper_ws.area_gradient("WF")
    assert data["per_degree_and_length"] == pytest.approx(dict(wf.items()))


def test_gradient_of_an_unknown_region_is_an_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["compute", *PAPER, "--gradient", "W7"]) == 2
    _assert_one_line_error(capsys.readouterr().err, "region name", "W7")
