"""Lengths that bound the chord error of the tolerance cells' polygons (tests of issue 12)."""

from __future__ import annotations

import numpy as np
import shapely

import ftws


def perimeter(geometry: shapely.Geometry) -> float:
    """Length of a polygon's boundary (0 for an empty one)."""
    return float(shapely.length(shapely.boundary(geometry))) if not geometry.is_empty else 0.0


def region_length(region: ftws.Region) -> float:
    """Length of a region's exact boundary (its true pieces, drawn as polylines)."""
    lines = [bp.polyline(region.max_error) for bp in region.boundary]
    return float(sum(np.hypot(*np.diff(ln, axis=0).T).sum() for ln in lines))


def cell_length(ws: ftws.Workspace, survives: frozenset[int]) -> float:
    """A bound on the length of a cell's exact boundary, even where its polygon is lost.

    cell(S) = I_S minus the union of I_{S+j}, j in F - S, so its boundary lies on
    theirs; a cell thinner than the chord error has no polygon to measure.
    """
    rest = [j for j in ws.robot.failures if j not in survives]
    parts = [survives] + [survives | {j} for j in rest]
    return sum(region_length(ftws.intersection_region(ws, t)) for t in parts)
