"""ftws.gui.layers: the drawing data cached per region."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

import ftws
from ftws import gui as gs
from ftws.gui import meshes

from ._helpers import FIG1, a3


def _count_meshes(monkeypatch) -> list[int]:
    """Make meshes.mesh_from_geometry record the number of vertices of every polygon it meshes."""
    calls: list[int] = []
    real = meshes.mesh_from_geometry

    def counting(geometry, z=0.0, **kwargs):
        calls.append(int(shapely.get_num_coordinates(geometry)))
        return real(geometry, z, **kwargs)

    monkeypatch.setattr(meshes, "mesh_from_geometry", counting)
    return calls


def test_layer_cache_meshes_only_the_regions_the_engine_recomputed(monkeypatch) -> None:
    cache = gs.LayerCache()
    first = gs.build_frame(gs.UpdateRequest(a3(149.5)), cache)
    calls = _count_meshes(monkeypatch)
    second = gs.build_frame(gs.UpdateRequest(a3(148.5)), cache)
    # A3 enters W0, W3 and WF only (workspace._region_key); W1 and W2 are the
    # engine's cached Region objects, so their layers are reused untouched.
    for name in ("W1", "W2"):
        assert second.workspace.regions[name] is first.workspace.regions[name]
        assert second.layers[name] is first.layers[name]
    for name in ("W0", "W3", "WF"):
        assert second.workspace.regions[name] is not first.workspace.regions[name]
        assert second.layers[name] is not first.layers[name]
    assert len(calls) == 3
    # The same design again: every region is a cache hit, nothing is meshed.
    third = gs.build_frame(gs.UpdateRequest(a3(148.5)), cache)
    assert len(calls) == 3
    assert all(third.layers[n] is second.layers[n] for n in ftws.REGION_NAMES)
    # Reused layers hold what a fresh conversion gives.
    fresh = gs.build_frame(gs.UpdateRequest(a3(148.5)))
    for name in ftws.REGION_NAMES:
        for attr in ("vertices", "faces", "segments"):
            np.testing.assert_array_equal(
                getattr(third.layers[name], attr), getattr(fresh.layers[name], attr)
            )


def test_layer_cache_keys_on_the_region_key(monkeypatch) -> None:
    from ftws.workspace import clear_cache

    cache = gs.LayerCache(max_regions=5)
    first = gs.build_frame(gs.UpdateRequest(FIG1), cache)
    clear_cache()  # the engine rebuilds equal regions as new objects
    calls = _count_meshes(monkeypatch)
    second = gs.build_frame(gs.UpdateRequest(FIG1), cache)
    # Drawing data are shared between regions of one region_key, the engine's
    # stable Region.key: new Region objects of equal inputs mesh nothing again.
    for name in ftws.REGION_NAMES:
        assert second.workspace.regions[name] is not first.workspace.regions[name]
        assert gs.region_key(second.workspace.regions[name]) == first.workspace.regions[name].key
        assert second.layers[name] is first.layers[name]
    assert calls == []
    third = gs.build_frame(gs.UpdateRequest(a3(120.0)), cache)  # new W0, W3 and WF
    assert len(calls) == 3 and third.layers["W1"] is first.layers["W1"]
    assert len(cache) == 5  # max_regions: older entries were evicted
    with pytest.raises(ValueError, match="max_regions must be >= 1, got 0"):
        gs.LayerCache(max_regions=0)


def test_region_key_is_the_regions_key() -> None:
    ws = ftws.compute(**FIG1.compute_kwargs())
    for name in ftws.REGION_NAMES:
        assert gs.region_key(ws.regions[name]) is ws.regions[name].key
    # Keys of different inputs differ (W3 depends on A3, W1 does not).
    other = ftws.compute(**a3(120.0).compute_kwargs())
    assert gs.region_key(other.regions["W3"]) != gs.region_key(ws.regions["W3"])
    assert gs.region_key(other.regions["W1"]) == gs.region_key(ws.regions["W1"])


def test_candidate_segments_are_reused_while_w0_to_w3_are_unchanged() -> None:
    cache = gs.LayerCache()
    a = gs.build_frame(gs.UpdateRequest(FIG1, candidates=True), cache)
    b = gs.build_frame(gs.UpdateRequest(FIG1, candidates=True), cache)
    c = gs.build_frame(gs.UpdateRequest(a3(120.0), candidates=True), cache)
    assert b.candidates is a.candidates
    assert c.candidates is not a.candidates
    fresh = gs.build_frame(gs.UpdateRequest(a3(120.0), candidates=True))
    np.testing.assert_array_equal(c.candidates, fresh.candidates)
    hidden = gs.build_frame(gs.UpdateRequest(FIG1, candidates=False), cache)
    assert hidden.candidates.shape == (0, 2, 3)
