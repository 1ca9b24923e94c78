"""The regions and the failure-tolerance cells of a workspace as GeoJSON.

One FeatureCollection: a feature per region (W0, W1, W2, W3, WF) and one per
cell of the tolerance map (:mod:`ftws.tolerance`), each with the properties

* ``kind``: ``"region"`` or ``"cell"``;
* ``name``: ``"W0"`` ... ``"WF"``, or ``"S{1,3}"`` for the cell whose points
  survive exactly the failures of joints 1 and 3;
* ``area``: the exact area (link-length units squared), not the polygon's;
* ``pieces``: the number of connected parts;
* ``survives``: the joints whose failure every point of the feature survives
  (``[]`` for W0, ``[i]`` for ``Wi``, the failure set for WF);
* ``exact_area``: False where an area came from the polygon (near-degenerate
  arrangements; then it is within the chord error);
* with failure probabilities, cells also carry ``survival``, the
  probability that their points stay reachable after one failure.

Coordinates are in link-length units with the base at the origin (not
longitude and latitude: GeoJSON readers show them as a flat plane). An empty
region or cell has ``"geometry": null``. The collection's ``properties`` hold
the design (``links``, ``artificial`` and ``physical`` limits in degrees,
``failures``), the units, the chord error and, with probabilities, the
weights and the expected surviving area.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import shapely

from .names import FAILURE_TOLERANT, PRE_FAILURE, REGION_NAMES, locked_joint
from .probabilities import failure_weights
from .tolerance import tolerance_map

if TYPE_CHECKING:
    from .workspace import Workspace

__all__ = ["save_geojson", "workspace_geojson"]


def _geometry(geometry: shapely.Geometry) -> dict[str, object] | None:
    if geometry.is_empty:
        return None
    return json.loads(shapely.to_geojson(geometry))


def _feature(geometry: shapely.Geometry, properties: dict[str, object]) -> dict[str, object]:
    return {"type": "Feature", "geometry": _geometry(geometry), "properties": properties}


def _region_survives(ws: Workspace, name: str) -> list[int]:
    if name == PRE_FAILURE:
        return []
    if name == FAILURE_TOLERANT:
        return list(ws.robot.failures)
    return [locked_joint(name)]


def workspace_geojson(
    ws: Workspace,
    failure_probability: Sequence[float] | None = None,
    *,
    failure_rates: Sequence[float] | None = None,
    mission_time: float | None = None,
) -> dict[str, object]:
    """The regions and the tolerance cells of ``ws`` as a GeoJSON FeatureCollection.

    Parameters
    ----------
    ws : Workspace
    failure_probability : sequence of 3 floats, optional
        Per-joint failure probabilities; adds each cell's ``survival`` and the
        collection's ``expected_area`` (see :func:`ftws.tolerance.failure_weights`).
    failure_rates : sequence of 3 floats, optional
        Instead of ``failure_probability``: rates per joint, with ``mission_time``.
    mission_time : float, optional

    Returns
    -------
    dict
        Plain data (lists, floats, strings), ready for :func:`json.dumps`.

    Examples
    --------
    >>> import ftws
    >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)], failures=(3,))
    >>> fc = workspace_geojson(ws, (0, 0, 0.01))
    >>> [(f["properties"]["name"], f["properties"]["survives"]) for f in fc["features"]][4:]
    [('WF', [3]), ('S{3}', [3]), ('S{}', [])]
    >>> round(fc["properties"]["expected_area"] - ws.area("WF"), 12)
    0.0
    """
    weights = None
    if failure_probability is not None or failure_rates is not None or mission_time is not None:
        weights = failure_weights(
            ws.robot.failures,
            failure_probability,
            failure_rates=failure_rates,
            mission_time=mission_time,
        )
    features = [
        _feature(
            ws.geometry(name),
            {
                "kind": "region",
                "name": name,
                "area": float(ws.area(name)),
                "pieces": int(ws.components(name)),
                "survives": _region_survives(ws, name),
                "exact_area": bool(ws.regions[name].exact_area),
            },
        )
        for name in REGION_NAMES
    ]
    tm = tolerance_map(ws)
    for cell in tm.ordered_cells():
        props: dict[str, object] = {
            "kind": "cell",
            "name": cell.name,
            "area": float(cell.area),
            "pieces": int(cell.pieces),
            "survives": sorted(cell.survives),
            "exact_area": bool(cell.exact_area),
        }
        if weights is not None:
            props["survival"] = float(sum(weights[j - 1] for j in cell.survives))
        features.append(_feature(cell.geometry, props))
    properties: dict[str, object] = {
        "design": ws.robot.to_degrees(),
        "units": {
            "length": "link-length units",
            "area": "link-length units squared",
            "angles": "degrees",
        },
        "max_error": float(ws.max_error),
    }
    if weights is not None:
        properties["failure_weights"] = list(weights)
        properties["expected_area"] = tm.expected_area(
            failure_probability, failure_rates=failure_rates, mission_time=mission_time
        )
    return {"type": "FeatureCollection", "properties": properties, "features": features}


def save_geojson(
    ws: Workspace,
    path: str | Path,
    failure_probability: Sequence[float] | None = None,
    *,
    failure_rates: Sequence[float] | None = None,
    mission_time: float | None = None,
) -> Path:
    """Write :func:`workspace_geojson` to ``path`` (UTF-8 JSON) and return the path.

    Examples
    --------
    >>> import ftws, tempfile
    >>> ws = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = save_geojson(ws, Path(folder) / "fig1.geojson")
    ...     json.loads(path.read_text())["type"]
    'FeatureCollection'
    """
    out = Path(path)
    data = workspace_geojson(
        ws, failure_probability, failure_rates=failure_rates, mission_time=mission_time
    )
    out.write_text(json.dumps(data), encoding="utf-8")
    return out
