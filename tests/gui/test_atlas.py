"""ftws.gui.atlas: reading an uploaded atlas, its heat map, a cell's design (and their texts).

``tests/data/atlas-3x2.jsonl`` is a real atlas file, written by
``ftws.atlas(3.0, l2_ratio=(0.5, 1.5, 3), l3_ratio=(0.5, 1.5, 2), maxiter=1,
popsize=3, polish_evals=0, workers=1, out=...)`` (a short search: its cells
are designs with their exact WF areas, not optima).
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib as mpl
import numpy as np
import pytest

import ftws
from ftws import gui as gs

ATLAS_FILE = Path(__file__).resolve().parents[1] / "data" / "atlas-3x2.jsonl"


def _lines() -> list[str]:
    return ATLAS_FILE.read_text().splitlines()


def test_reads_the_jsonl_file_and_the_json_document_alike() -> None:
    loaded = gs.read_atlas("atlas-3x2.jsonl", ATLAS_FILE.read_bytes())
    atlas = loaded.atlas
    assert loaded.name == "atlas-3x2.jsonl" and loaded.note == ""
    assert atlas.shape == (3, 2) and atlas.complete and atlas.total_length == 3.0
    again = gs.read_atlas("atlas.json", atlas.to_json().encode()).atlas
    assert [c.to_dict() for c in again.cells] == [c.to_dict() for c in atlas.cells]


def test_a_cut_off_last_line_is_ignored_and_said() -> None:
    content = ("\n".join(_lines()[:-1]) + "\n" + _lines()[-1][:40]).encode()
    loaded = gs.read_atlas("run.jsonl", content)
    assert len(loaded.atlas.cells) == 5 and not loaded.atlas.complete
    assert "'run.jsonl'" not in loaded.note and "run.jsonl" in loaded.note
    assert "truncated last line 7" in loaded.note and "/tmp" not in loaded.note


@pytest.mark.parametrize(
    ("content", "match"),
    [
        (b"", "a.jsonl is empty, not an ftws atlas file"),
        (b"\xff\xfe\x00", "a.jsonl: not a text file"),
        (b'{"links": [1, 2, 1]}', 'a.jsonl: not an ftws atlas: expected a JSON object with "ftws'),
        (b'{"ftws_atlas": 7}', "a.jsonl: atlas format 7 is not supported"),
        (
            ("\n".join([_lines()[0], "{oops", _lines()[1]]) + "\n").encode(),
            r"a.jsonl line 2 is not valid JSON",
        ),
    ],
)
def test_bad_files_say_what_is_wrong_naming_the_file(content: bytes, match: str) -> None:
    with pytest.raises(ValueError, match=match) as info:
        gs.read_atlas("a.jsonl", content)
    assert "/tmp" not in str(info.value) and "upload" not in str(info.value)


def test_ratio_labels_are_short_and_distinct() -> None:
    assert gs.ratio_labels([0.5, 1.0, 1.5]) == ("0.5", "1", "1.5")
    labels = gs.ratio_labels(np.linspace(1.0, 1.0 + 1e-7, 4))
    assert len(set(labels)) == 4


def test_a_cells_design_gives_back_its_area() -> None:
    atlas = gs.read_atlas("a.jsonl", ATLAS_FILE.read_bytes()).atlas
    for cell in atlas.cells:
        design = gs.cell_design(atlas, cell)
        assert design.links == cell.links and design.artificial == cell.artificial
        assert design.failures == atlas.failures and design.physical == (None, None, None)
        # The atlas records exactly the area compute gives (same engine, same design).
        ws = ftws.compute(**design.compute_kwargs())
        assert ws.area("WF") == pytest.approx(cell.area, rel=1e-9)


def test_a_failed_cell_has_no_design() -> None:
    lines = _lines()
    failed = json.loads(lines[3])
    failed.update(artificial=None, area=None, pieces=0, success=False, error="RuntimeError: boom")
    lines[3] = json.dumps(failed)
    atlas = gs.read_atlas("a.jsonl", ("\n".join(lines) + "\n").encode()).atlas
    cell = atlas.cell(*failed["index"])
    with pytest.raises(ValueError, match=r"cell \(1, 0\) failed and has no design: RuntimeError"):
        gs.cell_design(atlas, cell)
    assert gs.atlas_cell(atlas, cell.index, cell) == (
        "⚠ Cell l2/l1 = 1, l3/l1 = 0.5 failed: RuntimeError: boom"
    )
    assert "1 failed" in gs.atlas_loaded(gs.LoadedAtlas(atlas, "a.jsonl"))


def test_heat_map_locates_every_square_and_outlines_the_chosen_one() -> None:
    lines = _lines()
    atlas = gs.read_atlas(
        "a.jsonl", ("\n".join(lines[:-1]) + "\n").encode()
    ).atlas  # (2, 1) missing
    hm = gs.heat_map(atlas)
    h, w, _ = hm.image.shape
    assert sorted(hm.boxes) == [(i, j) for i in range(3) for j in range(2)]
    grid = atlas.grid("area")
    lo, hi = np.nanmin(grid), np.nanmax(grid)
    viridis = mpl.colormaps["viridis"]
    for (i, j), (x0, y0, x1, y1) in hm.boxes.items():
        assert 0 <= x0 < x1 <= w and 0 <= y0 < y1 <= h
        # A quarter into the square (its middle holds the area's label): the
        # cell's colour, viridis of its area, or grey where it is not computed.
        pixel = hm.image[(3 * y0 + y1) // 4, (3 * x0 + x1) // 4].astype(int)
        if np.isnan(grid[i, j]):
            expect = np.array([208, 208, 208])
        else:
            expect = np.round(255 * np.array(viridis((grid[i, j] - lo) / (hi - lo))[:3]))
        assert np.abs(pixel - expect).max() <= 2, ((i, j), pixel, expect)
    # l2/l1 grows to the right, l3/l1 upwards.
    assert hm.boxes[(1, 0)][0] >= hm.boxes[(0, 0)][2] - 1
    assert hm.boxes[(0, 1)][3] <= hm.boxes[(0, 0)][1] + 1
    out = hm.outlined((1, 1))
    x0, y0, x1, y1 = hm.boxes[(1, 1)]
    assert (out[y0, x0:x1] == 0).all() and (out[y0:y1, x1 - 1] == 0).all()
    changed = np.any(out != hm.image, axis=-1)
    assert not changed[:y0].any() and not changed[y1:].any()
    assert np.array_equal(hm.outlined(None), hm.image)


def test_texts_of_the_atlas_folder() -> None:
    loaded = gs.read_atlas("atlas-3x2.jsonl", ATLAS_FILE.read_bytes())
    best = loaded.atlas.best()
    assert best.index == (1, 1)
    assert gs.atlas_loaded(loaded) == (
        "**atlas-3x2.jsonl**: 3 × 2 cells (6 finished, 0 failed), l1 + l2 + l3 = 3, "
        f"F = {{1, 2, 3}}; best WF {best.area:.4f} at l2/l1 = 1, l3/l1 = 1.5."
    )
    text = gs.atlas_cell(loaded.atlas, best.index, best)
    assert text.startswith("**Cell l2/l1 = 1, l3/l1 = 1.5**: L = (0.8571, 0.8571, 1.286)")
    assert f"WF {best.area:.4f} in 1 piece (search: success" in text
    assert gs.atlas_cell_loaded(best, "Link 1: clamped.").endswith(
        f"loaded (its WF area: {best.area:.4f}). Link 1: clamped."
    )


def test_texts_name_the_expected_objective() -> None:
    from concurrent.futures import ThreadPoolExecutor

    p = (0.5, 0.3, 0.2)
    with ThreadPoolExecutor(1) as pool:  # a real 2 x 1 atlas, a tiny search per cell
        atlas = ftws.atlas(
            3.0,
            (1.0, 1.5, 2),
            (1.0, 1.0, 1),
            objective="expected",
            failure_probability=p,
            executor=pool,
            maxiter=0,
            popsize=2,
            polish_evals=0,
        )
    loaded = gs.read_atlas("expected.jsonl", atlas.to_json().encode())
    best = loaded.atlas.best()
    assert best is not None and best.score == max(c.score for c in atlas.cells)
    assert gs.atlas_loaded(loaded) == (
        "**expected.jsonl**: 2 × 1 cells (2 finished, 0 failed), l1 + l2 + l3 = 3, "
        "F = {1, 2, 3}, objective: expected area with p = (0.5, 0.3, 0.2); "
        f"best expected area {best.score:.4f} (WF {best.area:.4f}) at {_ratio_text(best)}."
    )
    text = gs.atlas_cell(loaded.atlas, best.index, best)
    assert f"expected area {best.score:.4f} (WF {best.area:.4f}) in " in text
    # The heat map is the core's figure of the scores: it renders with a square per cell.
    assert sorted(gs.heat_map(loaded.atlas, dpi=40).boxes) == [(0, 0), (1, 0)]


def _ratio_text(cell: ftws.AtlasCell) -> str:
    return f"l2/l1 = {cell.l2_ratio:.4g}, l3/l1 = {cell.l3_ratio:.4g}"
