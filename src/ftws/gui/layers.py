"""Drawing data per region (fill mesh, boundary and candidate segments), cached across frames.

The engine caches its regions: while the inputs a region depends on do not
change, :func:`ftws.compute` hands back the same region (dragging A3 rebuilds
only W0, W3 and WF). :class:`LayerCache` keeps each region's drawing data
under :func:`region_key`, so an unchanged region costs nothing and gives back
the very same arrays; the scene writer then sees by identity that its node is
already up to date.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass
from typing import TypeVar, cast

import numpy as np
import numpy.typing as npt

from ..names import PRE_FAILURE, post_failure_region
from ..regions import Region
from ..workspace import Workspace
from . import meshes
from .tolerance_map import ToleranceLayer, tolerance_layer

__all__ = ["Layer", "LayerCache", "region_key"]

#: Regions whose drawing data a :class:`LayerCache` keeps by default.
_LAYER_CACHE_SIZE = 48

_T = TypeVar("_T")


@dataclass(frozen=True, eq=False)
class Layer:
    """One region ready to draw: its fill mesh and its boundary segments.

    Attributes
    ----------
    name : str
    vertices : ndarray, shape (V, 3)
    faces : ndarray, shape (F, 3)
    segments : ndarray, shape (N, 2, 3)
    """

    name: str
    vertices: npt.NDArray[np.float32]
    faces: npt.NDArray[np.uint32]
    segments: npt.NDArray[np.float32]


def region_key(region: Region) -> Hashable:
    """The key :class:`LayerCache` stores a region's drawing data under: ``region.key``.

    This is the one place the GUI states the contract it relies on: two
    regions with the same key have the same drawing data. The engine sets
    :attr:`ftws.regions.Region.key` to the inputs a region depends on (for
    the regions of :func:`ftws.compute`, the engine cache's key), so equal
    keys mean equal regions even when the engine built them again.

    Examples
    --------
    >>> from ftws import compute
    >>> from ftws.workspace import clear_cache
    >>> a = compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)]).regions["W1"]
    >>> clear_cache()
    >>> b = compute((1, 2, 1), [(-11, 11), (-100, 100), (-90, 90)]).regions["W1"]  # W1 ignores A3
    >>> a is b, region_key(a) == region_key(b)
    (False, True)
    """
    return region.key


class LayerCache:
    """Drawing data of each region, kept while the engine returns a region of the same key.

    The data are the :class:`Layer` (fill mesh and boundary segments) and the
    candidate-arc segments of a region, stored under :func:`region_key`, and
    the tolerance-map layer of the regions it is made of.
    Use one cache per worker (it is thread-safe, but two writers would only
    evict each other's data).

    Parameters
    ----------
    max_regions : int
        Regions remembered (least recently used first out).

    Attributes
    ----------
    builds : int
        Items computed (a mesh and segments of a region, or its candidate segments).
    hits : int
        Items served from the cache.

    Examples
    --------
    >>> from ftws import compute
    >>> cache = LayerCache()
    >>> ws = compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> cache.layer(ws, "W0") is cache.layer(ws, "W0"), cache.builds, cache.hits
    (True, 1, 1)
    """

    def __init__(self, max_regions: int = _LAYER_CACHE_SIZE) -> None:
        if max_regions < 1:
            raise ValueError(f"max_regions must be >= 1, got {max_regions!r}")
        self._max_regions = max_regions
        self._entries_lock = threading.Lock()
        # region_key(region) -> {what: value}
        self._entries: OrderedDict[Hashable, dict[str, object]] = OrderedDict()
        # The last candidate array, with the region keys and resolution it joins.
        self._joined: tuple[tuple[Hashable, ...], float, npt.NDArray[np.float32]] | None = None
        self.builds = 0
        self.hits = 0

    def __len__(self) -> int:
        return len(self._entries)

    def _get(self, region: Region, what: str, build: Callable[[], _T]) -> _T:
        return self._get_key(region_key(region), what, build)

    def _get_key(self, key: Hashable, what: str, build: Callable[[], _T]) -> _T:
        with self._entries_lock:
            entry = self._entries.get(key)
            if entry is not None:
                self._entries.move_to_end(key)
                if what in entry:
                    self.hits += 1
                    return cast(_T, entry[what])  # what build() stored below
        value = build()
        with self._entries_lock:
            self.builds += 1
            self._entries.setdefault(key, {})[what] = value
            self._entries.move_to_end(key)
            while len(self._entries) > self._max_regions:
                self._entries.popitem(last=False)
        return value

    def layer(self, ws: Workspace, name: str) -> Layer:
        """The fill mesh and boundary segments of region ``name`` of ``ws``."""
        region = ws.regions[name]

        def build() -> Layer:
            vertices, faces = meshes.mesh_from_geometry(region.geometry)
            segments = meshes.segments_from_polylines(ws.boundary_polylines(name))
            return Layer(name, vertices, faces, segments)

        return self._get(region, "layer", build)

    def tolerance(self, ws: Workspace) -> ToleranceLayer:
        """The tolerance-map layer of ``ws`` (:func:`ftws.gui.tolerance_map.tolerance_layer`).

        Kept under the keys of the regions the map is made of (W0 and ``W_i``
        for ``i`` in F) and the failure set: the same layer object comes back
        while none of them changed.
        """
        names = [PRE_FAILURE, *(post_failure_region(j) for j in ws.robot.failures)]
        key = ("tolerance", tuple(region_key(ws.regions[n]) for n in names), ws.robot.failures)
        return self._get_key(key, "tolerance", lambda: tolerance_layer(ws))

    def candidates(self, ws: Workspace, names: Sequence[str]) -> npt.NDArray[np.float32]:
        """Candidate arcs of the regions ``names`` of ``ws``, joined into one segment array.

        The same array object comes back while none of those regions changed.
        """
        regions = tuple(ws.regions[name] for name in names)
        keys = tuple(region_key(region) for region in regions)
        with self._entries_lock:
            joined = self._joined
        if joined is not None and joined[1] == ws.max_error and joined[0] == keys:
            return joined[2]
        # Candidate polylines are sampled at the workspace's resolution, which is
        # part of every region's engine cache key; keying on it too is only a guard.
        what = f"candidates:{ws.max_error!r}"

        def build(name: str) -> Callable[[], npt.NDArray[np.float32]]:
            return lambda: meshes.segments_from_polylines(ws.candidate_polylines(name))

        parts = [self._get(region, what, build(name)) for name, region in zip(names, regions)]
        out = np.concatenate([np.zeros((0, 2, 3), np.float32), *parts])
        with self._entries_lock:
            self._joined = (keys, ws.max_error, out)
        return out
