"""GeoJSON export (ftws.geojson, issue 12): a JSON round trip keeps every region and cell."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import shapely
from shapely.geometry import shape

import ftws
from ftws.robot import Robot

from ._helpers import PAPER
from ._tolerance_helpers import cell_length, region_length


@pytest.fixture(scope="module")
def paper() -> ftws.Workspace:
    return ftws.compute(**PAPER)


def _round_trip(data: dict) -> dict:
    return json.loads(json.dumps(data, allow_nan=False))


@pytest.mark.parametrize(
    ("artificial", "failures"),
    [
        (PAPER["artificial"], (1, 2, 3)),
        ([(-11, 11), (-100, 100), (-90, 90)], (1, 2, 3)),  # Fig. 2(b): WF in two pieces
        (PAPER["artificial"], (2, 3)),
    ],
)
def test_round_trip_keeps_areas_and_pieces(artificial: list, failures: tuple[int, ...]) -> None:
    ws = ftws.compute(PAPER["links"], artificial, failures=failures)
    tm = ws.tolerance_map()
    fc = _round_trip(ws.to_geojson())
    assert fc["type"] == "FeatureCollection"
    features = fc["features"]
    regions = [f for f in features if f["properties"]["kind"] == "region"]
    cells = [f for f in features if f["properties"]["kind"] == "cell"]
    assert [f["properties"]["name"] for f in regions] == list(ftws.REGION_NAMES)
    assert len(cells) == 2 ** len(failures)
    for f in features:
        props = f["properties"]
        assert f["type"] == "Feature"
        if props["kind"] == "region":
            name = props["name"]
            assert props["area"] == ws.area(name) and props["pieces"] == ws.components(name)
            source = ws.geometry(name)
            # the polygon's chords lie within max_error of the exact boundary
            tol = region_length(ws.regions[name]) * ws.max_error + 1e-12
        else:
            cell = tm.cell(props["survives"])
            assert props["name"] == cell.name and props["area"] == cell.area
            assert props["pieces"] == cell.pieces
            source = cell.geometry
            tol = cell_length(ws, cell.survives) * ws.max_error + 1e-12
        if f["geometry"] is None:
            assert source.is_empty and props["pieces"] == 0
            continue
        geometry = shape(f["geometry"])
        assert geometry.is_valid
        assert abs(geometry.area - props["area"]) <= tol, props["name"]
        # the coordinates survive JSON exactly (repr of floats round-trips)
        assert shapely.equals_exact(geometry, source, tolerance=0.0)
        assert len(shapely.get_parts(geometry)) == props["pieces"]
    survives = {f["properties"]["name"]: f["properties"]["survives"] for f in regions}
    assert survives == {"W0": [], "W1": [1], "W2": [2], "W3": [3], "WF": list(failures)}


def test_collection_holds_the_design(paper: ftws.Workspace) -> None:
    props = _round_trip(paper.to_geojson())["properties"]
    assert props["design"] == paper.robot.to_degrees()
    again = Robot.from_degrees(**props["design"])
    assert again == paper.robot
    assert props["max_error"] == paper.max_error
    assert props["units"]["length"] == "link-length units"
    assert "expected_area" not in props


def test_probabilities_add_survival_and_expected_area(paper: ftws.Workspace) -> None:
    p = (0.05, 0.03, 0.02)
    fc = _round_trip(paper.to_geojson(p))
    w = ftws.failure_weights((1, 2, 3), p)
    assert fc["properties"]["failure_weights"] == list(w)
    assert fc["properties"]["expected_area"] == pytest.approx(paper.expected_area(p), rel=1e-12)
    for f in fc["features"]:
        props = f["properties"]
        if props["kind"] == "cell":
            assert props["survival"] == pytest.approx(sum(w[j - 1] for j in props["survives"]))
        else:
            assert "survival" not in props
    rates = paper.to_geojson(failure_rates=(1e-3, 1e-3, 1e-3), mission_time=10.0)
    assert rates["properties"]["failure_weights"] == pytest.approx([1 / 3] * 3)
    with pytest.raises(ValueError, match=r"failure_probability\[2\] \(joint 3\) must be <= 1"):
        paper.to_geojson((0.1, 0.1, 1.1))
    with pytest.raises(ValueError, match="failure_rates need a mission_time"):
        paper.to_geojson(failure_rates=(1e-3, 1e-3, 1e-3))


def test_empty_region_has_null_geometry() -> None:
    # Fig. 1 with F = {1, 2, 3}: no point survives joint 3's failure alone
    ws = ftws.compute(**PAPER)
    fc = _round_trip(ws.to_geojson())
    by_name = {f["properties"]["name"]: f for f in fc["features"]}
    assert by_name["S{3}"]["geometry"] is None and by_name["S{3}"]["properties"]["area"] == 0.0


def test_save_geojson_writes_the_collection(paper: ftws.Workspace, tmp_path: Path) -> None:
    path = ftws.save_geojson(paper, tmp_path / "map.geojson", (0.1, 0.2, 0.3))
    assert json.loads(path.read_text(encoding="utf-8")) == _round_trip(
        paper.to_geojson((0.1, 0.2, 0.3))
    )
