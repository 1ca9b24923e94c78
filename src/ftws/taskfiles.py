"""Task files: CSV and GeoJSON, read into plain arrays and written back exactly.

The readers check the files (naming the line or the feature that is wrong)
and return coordinates; :class:`ftws.Task` checks the task itself. Kept
apart from :mod:`ftws.tasks` so that a new file format is one place to add.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

__all__ = [
    "FILE_TYPES",
    "MAX_TASK_POINTS",
    "TASK_KINDS",
    "check_file_type",
    "check_kind",
    "check_size",
    "csv_text",
    "geojson_from_rings",
    "read_csv",
    "read_geojson",
]

Array = npt.NDArray[np.float64]

#: The largest task: points, path vertices or area ring vertices in all.
MAX_TASK_POINTS = 100_000
#: The kinds of task.
TASK_KINDS = ("points", "path", "area")
#: File types read and written.
FILE_TYPES = (".csv", ".geojson", ".json")
#: The comment line that records a task's kind in the CSV files ftws writes.
_CSV_KIND = re.compile(r"#\s*ftws task\s*:\s*(\S+)\s*")
_CSV_SPLIT = re.compile(r"\s*[,;\t]\s*|\s+")
_GEOJSON_KIND = {"Point": "points", "MultiPoint": "points", "LineString": "path", "Polygon": "area"}


def check_kind(kind: object, field: str) -> None:
    """Refuse a task kind other than None, "points", "path", "area", naming ``field``.

    Examples
    --------
    >>> check_kind("line", "kind")
    Traceback (most recent call last):
    ...
    ValueError: kind must be one of points, path, area, got 'line'
    """
    if kind is not None and kind not in TASK_KINDS:
        raise ValueError(f"{field} must be one of {', '.join(TASK_KINDS)}, got {kind!r}")


def check_size(count: int, field: str) -> None:
    """Refuse more than :data:`MAX_TASK_POINTS` points, naming ``field`` and the limit.

    Examples
    --------
    >>> check_size(100_001, "Task.points")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: Task.points: a task has at most 100000 points (MAX_TASK_POINTS), got 100001; ...
    """
    if count > MAX_TASK_POINTS:
        raise ValueError(
            f"{field}: a task has at most {MAX_TASK_POINTS} points (MAX_TASK_POINTS), "
            f"got {count}; split it into several tasks"
        )


def check_file_type(path: str | Path) -> str:
    """The file's suffix, lower case, if it is one of :data:`FILE_TYPES`; else ValueError.

    Examples
    --------
    >>> check_file_type("route.GeoJSON")
    '.geojson'
    """
    suffix = Path(path).suffix.lower()
    if suffix not in FILE_TYPES:
        raise ValueError(
            f"Task file {str(path)!r}: unknown file type {suffix!r}; "
            f"valid types are {', '.join(FILE_TYPES)}"
        )
    return suffix


def read_csv(lines: Iterable[str], source: str) -> tuple[Array, str | None]:
    """Rows ``x,y`` of a CSV text, shape (N, 2), and the kind ftws recorded in it, if any.

    Two numbers a line, separated by a comma, semicolon, tab or spaces; an
    optional header line; ``#`` comments and blank lines are skipped.

    Examples
    --------
    >>> read_csv(["# ftws task: path", "x,y", "0,2", "1; 2"], "t.csv")
    (array([[0., 2.],
           [1., 2.]]), 'path')
    """
    rows: list[tuple[float, float]] = []
    recorded: str | None = None
    first = True
    for lineno, raw in enumerate(lines, 1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("#"):
            match = _CSV_KIND.fullmatch(line)
            if match and first and not rows:
                recorded = match.group(1)
                check_kind(recorded, f"{source} line {lineno}: the recorded task kind")
            continue
        fields = _CSV_SPLIT.split(line)
        try:
            values = [float(f) for f in fields]
        except ValueError:
            if first:  # a header line
                first = False
                continue
            raise ValueError(
                f"{source} line {lineno}: expected two numbers x,y, got {line!r}"
            ) from None
        first = False
        if len(values) != 2:
            raise ValueError(
                f"{source} line {lineno}: expected two numbers x,y, got {len(values)}: {line!r}"
            )
        if not (math.isfinite(values[0]) and math.isfinite(values[1])):
            raise ValueError(f"{source} line {lineno}: coordinates must be finite, got {line!r}")
        rows.append((values[0], values[1]))
        if len(rows) > MAX_TASK_POINTS:
            check_size(len(rows), source)
    if not rows:
        raise ValueError(f"{source}: no points found (expected one x,y line per point)")
    return np.array(rows, dtype=float), recorded


def read_geojson(
    data: str | bytes | Mapping[str, Any], kind: str | None, source: str
) -> tuple[str, list[Array]]:
    """The task in GeoJSON: its kind and its coordinate arrays.

    Accepts a Point, MultiPoint, LineString or Polygon, a Feature holding
    one, or a FeatureCollection of them, all of one kind (any number of
    points; one path; one area). Returns ``("points", [xy])``,
    ``("path", [xy])`` or ``("area", [outer ring, hole, ...])``.

    Examples
    --------
    >>> read_geojson('{"type": "Point", "coordinates": [1, 2]}', None, "t.geojson")
    ('points', [array([[1., 2.]])])
    """
    check_kind(kind, "kind")
    if isinstance(data, (str, bytes)):
        try:
            data = json.loads(data)
        except json.JSONDecodeError as exc:
            raise ValueError(f"{source}: not valid JSON ({exc})") from None
    geometries = list(_geometries(data, "", source))
    if not geometries:
        raise ValueError(f"{source}: no geometry found (an empty FeatureCollection?)")
    kinds = sorted({_GEOJSON_KIND[t] for t, _, _ in geometries})
    if len(kinds) > 1:
        raise ValueError(
            f"{source}: a task is of one kind, found {' and '.join(kinds)}; "
            "put each kind in its own file"
        )
    found = kinds[0]
    if kind is not None and kind != found:
        raise ValueError(f"{source}: kind={kind!r} was asked, but the file holds a {found} task")
    if found != "points" and len(geometries) > 1:
        what = "LineString" if found == "path" else "Polygon"
        raise ValueError(
            f"{source}: a {found} task is one {what}, found {len(geometries)}; "
            "check each as its own task"
        )
    counter = [0]
    if found == "points":
        rows: list[list[float]] = []
        for gtype, coords, where in geometries:
            items = [coords] if gtype == "Point" else _sequence(coords, where, source)
            rows += [_position(p, where, source, counter) for p in items]
        return found, [np.array(rows, dtype=float).reshape(-1, 2)]
    _, coords, where = geometries[0]
    if found == "path":
        line = [_position(p, where, source, counter) for p in _sequence(coords, where, source)]
        return found, [np.array(line, dtype=float).reshape(-1, 2)]
    rings = []
    for k, ring in enumerate(_sequence(coords, where, source)):
        at = f"{where}.coordinates[{k}]"
        pts = [_position(p, at, source, counter) for p in _sequence(ring, at, source)]
        rings.append(np.array(pts, dtype=float).reshape(-1, 2))
    if not rings:
        raise ValueError(f"{source}: {where}: a Polygon needs an outer ring")
    return found, rings


def csv_text(kind: str, xy: Array) -> str:
    """CSV text of a task's rows, its kind recorded in a comment, floats exact.

    Examples
    --------
    >>> print(csv_text("path", np.array([[0.1, 2.0], [1.0, 2.0]])), end="")
    # ftws task: path
    x,y
    0.1,2.0
    1.0,2.0
    """
    lines = [f"# ftws task: {kind}", "x,y"]
    lines += [f"{x!r},{y!r}" for x, y in np.asarray(xy, dtype=float).tolist()]
    return "\n".join(lines) + "\n"


def geojson_from_rings(kind: str, rings: Iterable[Array]) -> dict[str, Any]:
    """A GeoJSON FeatureCollection of one Feature: the points, the path, or the area's rings.

    Examples
    --------
    >>> geojson_from_rings("points", [np.array([[1.0, 2.0]])])["features"][0]["geometry"]
    {'type': 'MultiPoint', 'coordinates': [[1.0, 2.0]]}
    """
    arrays = [np.asarray(r, dtype=float) for r in rings]
    if kind == "points":
        geometry = {"type": "MultiPoint", "coordinates": arrays[0].tolist()}
    elif kind == "path":
        geometry = {"type": "LineString", "coordinates": arrays[0].tolist()}
    else:  # GeoJSON rings repeat their first position
        closed = [np.concatenate([r, r[:1]]).tolist() for r in arrays]
        geometry = {"type": "Polygon", "coordinates": closed}
    feature = {"type": "Feature", "properties": {"ftws_task": kind}, "geometry": geometry}
    return {"type": "FeatureCollection", "features": [feature]}


def _sequence(value: object, where: str, source: str) -> list[object]:
    if not isinstance(value, list):
        raise ValueError(f"{source}: {where}: expected a list of coordinates, got {value!r:.60}")
    return value


def _position(value: object, where: str, source: str, counter: list[int]) -> list[float]:
    counter[0] += 1
    if counter[0] > MAX_TASK_POINTS:
        check_size(counter[0], source)
    ok = (
        isinstance(value, list)
        and len(value) == 2
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
    )
    if not ok:
        raise ValueError(
            f"{source}: {where}: a position is [x, y] (two numbers), got {value!r:.60}"
        )
    return [float(value[0]), float(value[1])]  # type: ignore[index]


def _geometries(obj: object, where: str, source: str) -> Iterable[tuple[str, object, str]]:
    """Yield ``(type, coordinates, where)`` for every geometry in a GeoJSON object."""
    if not isinstance(obj, dict) or "type" not in obj:
        raise ValueError(
            f"{source}: {where or 'top level'}: expected a GeoJSON object with a 'type'"
        )
    gtype = obj["type"]
    if gtype == "FeatureCollection":
        features = obj.get("features")
        if not isinstance(features, list):
            raise ValueError(f"{source}: {where or 'FeatureCollection'}: 'features' must be a list")
        for k, feature in enumerate(features):
            yield from _geometries(feature, f"features[{k}]", source)
        return
    if gtype == "Feature":
        geometry = obj.get("geometry")
        at = f"{where}.geometry" if where else "geometry"
        if geometry is None:
            raise ValueError(f"{source}: {at}: a Feature needs a geometry, got null")
        yield from _geometries(geometry, at, source)
        return
    at = where or "geometry"
    if gtype not in _GEOJSON_KIND:
        raise ValueError(
            f"{source}: {at}: unsupported type {gtype!r}; valid types are "
            f"{', '.join(_GEOJSON_KIND)}"
        )
    if "coordinates" not in obj:
        raise ValueError(f"{source}: {at}: a {gtype} needs 'coordinates'")
    yield gtype, obj["coordinates"], at
