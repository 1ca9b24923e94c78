"""Smoke tests of the paper examples in examples/: they run headless and tell the paper's story."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
CASES = {
    "01_paper_fig1": "paper_fig1",
    "02_paper_fig2a": "paper_fig2a",
    "03_paper_fig2b": "paper_fig2b",
}


def _load(stem: str) -> ModuleType:
    # Example file names start with digits, so import them by path.
    spec = importlib.util.spec_from_file_location(f"example_{stem}", EXAMPLES / f"{stem}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def summaries(tmp_path_factory: pytest.TempPathFactory) -> dict[str, dict[str, Any]]:
    out = {}
    for stem in CASES:
        folder = tmp_path_factory.mktemp(stem)
        out[stem] = {"summary": _load(stem).main(folder), "dir": folder}
    return out


@pytest.mark.parametrize("stem", list(CASES))
def test_example_has_title_and_main(stem: str) -> None:
    module = _load(stem)
    assert module.__doc__ and module.__doc__.splitlines()[0].startswith("Paper Fig.")
    assert callable(module.main)
    assert "out_dir" in module.main.__annotations__


@pytest.mark.parametrize("stem", list(CASES))
def test_example_writes_png_and_svg(summaries: dict[str, dict[str, Any]], stem: str) -> None:
    folder = summaries[stem]["dir"]
    png = folder / f"{CASES[stem]}.png"
    svg = folder / f"{CASES[stem]}.svg"
    assert png.read_bytes().startswith(PNG_SIGNATURE)
    assert ET.parse(svg).getroot().findall(".//{http://www.w3.org/2000/svg}path")


def test_example_summaries_are_the_paper_cases(summaries: dict[str, dict[str, Any]]) -> None:
    robots = {stem: summaries[stem]["summary"]["robot"] for stem in CASES}
    for robot in robots.values():
        assert robot["links"] == [1.0, 2.0, 1.0]
        assert robot["physical"] == [None, None, None]
        assert robot["failures"] == [1, 2, 3]
        assert robot["artificial"][:2] == [[-11.0, 11.0], [-100.0, 100.0]]
    assert robots["01_paper_fig1"]["artificial"][2] == [-150.0, 150.0]
    assert robots["02_paper_fig2a"]["artificial"][2] == [-100.0, 100.0]
    a3 = robots["03_paper_fig2b"]["artificial"][2]
    assert a3[0] == -a3[1] and 0.0 < a3[1] < 100.0


def test_fig1_wf_is_narrow(summaries: dict[str, dict[str, Any]]) -> None:
    areas = summaries["01_paper_fig1"]["summary"]["areas"]
    components = summaries["01_paper_fig1"]["summary"]["components"]
    # Paper: "the failure-tolerant workspace is very narrow ... due to ... W3 is very narrow".
    assert components["WF"] == 1
    assert areas["W3"] < 0.2 * areas["W0"]
    assert areas["WF"] < 0.6 * areas["W3"]
    assert areas["WF"] < 0.1 * areas["W0"]


def test_fig2a_tighter_a3_enlarges_wf(summaries: dict[str, dict[str, Any]]) -> None:
    fig1 = summaries["01_paper_fig1"]["summary"]
    fig2a = summaries["02_paper_fig2a"]["summary"]
    # Paper: decreasing A3 to +-100 deg "significantly increases" WF, though W0 shrinks.
    assert fig2a["areas"]["W0"] < fig1["areas"]["W0"]
    assert fig2a["areas"]["W3"] > 3 * fig1["areas"]["W3"]
    assert fig2a["areas"]["WF"] > 2 * fig1["areas"]["WF"]
    assert fig2a["components"]["WF"] == 1


def test_fig2b_wf_splits_in_two(summaries: dict[str, dict[str, Any]]) -> None:
    fig2b = summaries["03_paper_fig2b"]["summary"]
    assert fig2b["components"]["WF"] == 2
    assert fig2b["areas"]["WF"] > 0.0
    assert fig2b["components"]["W0"] == 1


def test_example_runs_as_script(tmp_path: Path) -> None:
    script = EXAMPLES / "01_paper_fig1.py"
    result = subprocess.run(
        [sys.executable, str(script), str(tmp_path)], capture_output=True, text=True, timeout=300
    )
    assert result.returncode == 0, result.stderr
    assert "WF: area" in result.stdout
    assert (tmp_path / "paper_fig1.png").exists()


def test_why_not_example_explains_both_points(capsys: pytest.CaptureFixture[str]) -> None:
    out = _load("05_why_not_failure_tolerant").main()
    inside, outside = out["inside WF"], out["in W0, outside WF"]
    assert all(inside["members"].values()) and not inside["defeats"]
    assert outside["members"]["W0"] and not outside["members"]["WF"]
    assert outside["defeats"]  # at least one W_i is defeated by a lock angle ...
    for case in outside["defeats"].values():  # ... after which the point is out of reach
        assert not case["reached"] and case["gap"] > 0
    assert "what if: Joint" in capsys.readouterr().out


def test_tolerance_map_example(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = _load("07_tolerance_map").main(tmp_path)
    assert (tmp_path / "tolerance_map.png").read_bytes().startswith(PNG_SIGNATURE)
    rows, areas = out["rows"], out["areas"]
    assert out["robot"]["artificial"] == [[-11.0, 11.0], [-100.0, 100.0], [-150.0, 150.0]]
    # the cells partition W0 (Fig. 1): their areas add up to it, WF's cell comes first
    assert sum(r["area"] for r in rows) == pytest.approx(areas["W0"], rel=1e-12)
    assert rows[0]["survives"] == [1, 2, 3] and rows[0]["area"] == areas["WF"]
    # some of W0 outside WF still survives two failures: what WF alone hides
    assert any(len(r["survives"]) == 2 and r["area"] > 0 for r in rows)
    assert areas["WF"] < out["expected_area"] < areas["W0"]
    assert out["weights"][0] > out["weights"][1] > out["weights"][2]  # base joint fails most
    assert "expected surviving area" in capsys.readouterr().out


def test_design_for_a_task_example(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    module = _load("06_design_for_a_task")
    assert module.__doc__.splitlines()[0].startswith("Design for a task")
    out = module.main(tmp_path, maxiter=3, popsize=4, polish_evals=20)  # a small search
    assert (tmp_path / "design_for_a_task.png").read_bytes().startswith(PNG_SIGNATURE)
    # The largest WF misses the path; both designs hold it, the second with a larger WF.
    assert not out["before"]["ok"] and out["before"]["margin"] < 0
    margin, area = out["margin"], out["area"]
    assert margin["success"] and margin["task_report"]["ok"] and margin["score"] > 0
    assert area["success"] and area["task_report"]["ok"]
    assert area["area"] >= margin["area"]  # warm-started from the margin design
    assert "design_for_task(objective='area'): the path lies in WF" in capsys.readouterr().out
