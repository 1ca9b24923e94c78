"""The Design studies' atlas folder (ftws.app_atlas), on a real viser server without a browser.

The reading, heat map and designs are tested in tests/gui/test_atlas.py; here the
session's panel is driven through the methods its upload button, dropdowns and
"Best cell" button call.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from ftws import gui as gs

ATLAS_FILE = Path(__file__).resolve().parent / "data" / "atlas-3x2.jsonl"


def test_loading_an_atlas_shows_its_heat_map_and_ratios(session) -> None:
    panel = session.studies.atlas
    assert not panel.gui_image.visible and not panel.gui_l2.visible
    assert panel.load("atlas-3x2.jsonl", ATLAS_FILE.read_bytes())
    assert panel.gui_image.visible and panel.gui_image.image.shape[2] == 3
    assert np.array_equal(panel.gui_image.image, panel.heat.image)
    assert tuple(panel.gui_l2.options) == ("0.5", "1", "1.5")
    assert tuple(panel.gui_l3.options) == ("0.5", "1.5")
    assert "3 × 2 cells (6 finished, 0 failed)" in panel.gui_text.content
    assert session.design == gs.PRESETS["Fig. 1"]  # loading moves no slider


def test_choosing_a_cell_loads_its_design_into_the_sliders(session) -> None:
    panel = session.studies.atlas
    panel.load("atlas-3x2.jsonl", ATLAS_FILE.read_bytes())
    cell = panel.atlas.cell(2, 0)
    assert panel.choose(2, 0)
    assert session.worker.wait_idle(30.0)
    design = session.design
    assert design.links == cell.links and design.artificial == cell.artificial
    assert [s.value for s in session.gui_links] == pytest.approx(list(cell.links))
    assert session.gui_artificial[2].value == pytest.approx(cell.artificial[2])
    assert session.frame.workspace.area("WF") == pytest.approx(cell.area, rel=1e-9)
    assert "Atlas cell l2/l1 = 1.5, l3/l1 = 0.5 loaded" in session.gui_status.content
    assert (panel.gui_l2.value, panel.gui_l3.value) == ("1.5", "0.5")
    assert not np.array_equal(panel.gui_image.image, panel.heat.image)  # outlined
    assert panel.choose_best()
    assert session.worker.wait_idle(30.0)
    assert session.design.links == panel.atlas.best().links and panel.index == (1, 1)
    with pytest.raises(ValueError, match=r"cell index must lie in \[0, 3\) x \[0, 2\)"):
        panel.choose(3, 0)


def test_cells_without_a_design_leave_the_sliders_alone(session) -> None:
    lines = ATLAS_FILE.read_text().splitlines()
    failed = json.loads(lines[1])
    failed.update(artificial=None, area=None, pieces=0, success=False, error="RuntimeError: boom")
    content = "\n".join([lines[0], json.dumps(failed), *lines[2:-1]]) + "\n"  # (2, 1) not done
    panel = session.studies.atlas
    assert panel.load("partial.jsonl", content.encode())
    before = session.design
    assert not panel.choose(0, 0)
    assert "failed: RuntimeError: boom" in panel.gui_cell.content
    assert not panel.choose(2, 1)
    assert "is not computed yet" in panel.gui_cell.content
    assert session.worker.wait_idle(30.0) and session.design == before


def test_a_bad_file_says_why_and_keeps_the_atlas_shown(session) -> None:
    panel = session.studies.atlas
    panel.load("atlas-3x2.jsonl", ATLAS_FILE.read_bytes())
    assert not panel.load("notes.json", b'{"links": [1, 2, 1]}')
    assert panel.gui_text.content.startswith("⚠ **Could not load the atlas:** notes.json: ")
    assert panel.atlas is not None and panel.gui_image.visible  # the last good one stays


def test_an_expected_atlas_names_its_objective(session) -> None:
    from concurrent.futures import ThreadPoolExecutor

    import ftws

    with ThreadPoolExecutor(1) as pool:  # a real 1 x 1 atlas, a tiny search
        atlas = ftws.atlas(
            3.0,
            (1, 1, 1),
            (1, 1, 1),
            objective="expected",
            failure_probability=(0.5, 0.3, 0.2),
            executor=pool,
            maxiter=0,
            popsize=2,
            polish_evals=0,
        )
    panel = session.studies.atlas
    assert panel.load("expected.json", atlas.to_json().encode())
    (cell,) = atlas.cells
    assert "objective: expected area with p = (0.5, 0.3, 0.2)" in panel.gui_text.content
    assert f"best expected area {cell.score:.4f} (WF {cell.area:.4f})" in panel.gui_text.content
    assert panel.choose_best()
    assert session.worker.wait_idle(30.0)
    assert session.design.artificial == cell.artificial
