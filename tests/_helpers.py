"""Shared strategies and checks for the engine tests."""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np
import shapely
from hypothesis import strategies as st

import ftws
from ftws.angles import in_interval, wrap_angle
from ftws.arrangement import Arc, restrict_curve
from ftws.reference import reference_contains
from ftws.regions import (
    Membership,
    Region,
    boundary_is_closed,
    build_region,
    polygons_from_boundary,
)
from ftws.robot import JointLimits, Robot
from ftws.tolerances import AREA_ROUNDING, GREEN_CHORD_ERROR

PAPER = dict(links=(1.0, 2.0, 1.0), artificial=[(-11, 11), (-100, 100), (-150, 150)])

# Angles sampled per held joint by the brute-force reference in the cross-checks.
REF_SAMPLES = 513
# Grid of points per axis in the cross-checks (over [-1.05, 1.05] * reach).
REF_GRID = 32
# A point where the engine and the reference disagree is judged again by the
# reference with this many times finer lock angles (see crosscheck).
RECHECK_FACTOR = 64


def sampling_tolerance(robot: Robot, samples: int = REF_SAMPLES) -> float:
    """Distance from the true boundary within which the sampled reference may be wrong.

    A verdict of the reference can only be wrong when the set of held-joint
    angles that decides it is narrower than the sample spacing h. Moving one
    joint by h moves the tip by at most reach * h; along steep self-motions
    (near q3 = 0 or pi a small step of q1 needs a larger one of q2 or q3) the
    band is wider, and a factor 4 covers the largest ratio we measured (2.7 on
    60 random robots, the same at 513 and 2049 samples, so it scales with h).
    """
    span = max(min(a.upper - a.lower, 2 * math.pi) for a in robot.artificial)
    return 4.0 * robot.reach * span / (samples - 1)


def region_parts(robot: Robot, name: str) -> list[str]:
    if name == "WF":
        return ["W0"] + [f"W{i}" for i in robot.failures]
    return [name]


def boundary_lines(ws: ftws.Workspace, names: list[str]) -> shapely.Geometry:
    lines = [shapely.LineString(p) for n in names for p in ws.boundary_polylines(n) if len(p) > 1]
    return shapely.MultiLineString(lines) if lines else shapely.MultiLineString()


def candidate_lines(ws: ftws.Workspace, names: list[str]) -> shapely.Geometry:
    lines = [
        shapely.LineString(p)
        for n in names
        if n != "WF"
        for p in ws.candidate_polylines(n)
        if len(p) > 1
    ]
    return shapely.MultiLineString(lines) if lines else shapely.MultiLineString()


def crosscheck(robot: Robot, n: int = REF_GRID, samples: int = REF_SAMPLES) -> dict[str, str]:
    """Compare the exact engine with the brute-force reference; return failures by region."""
    ws = ftws.compute_robot(robot)
    half = 1.05 * robot.reach
    xs = np.linspace(-half, half, n)
    gx, gy = np.meshgrid(xs, xs)
    pts = np.stack([gx.ravel(), gy.ravel()], axis=1)
    cell = xs[1] - xs[0]
    ref = reference_contains(robot, pts, samples)
    band = sampling_tolerance(robot, samples)
    problems: dict[str, str] = {}
    for name in ftws.REGION_NAMES:
        lines = boundary_lines(ws, region_parts(robot, name))
        if ws.area(name) == 0.0:
            # An empty region can still hold curves (W3 of L = [2, 1, 1] with 180
            # degrees in A3 is the circle of radius 2): the sampled lock angles
            # miss the one that thins it to a curve, so the reference sees a band
            # around it. Excuse the band around every candidate curve instead.
            lines = candidate_lines(ws, region_parts(robot, name))
        dist = (
            shapely.distance(shapely.points(pts), lines)
            if not lines.is_empty
            else np.full(len(pts), np.inf)
        )
        # Polygons approximate the arcs within max_error: they may differ from
        # the exact test only that close to a boundary.
        far = dist > band + 2 * ws.max_error
        exact = ws.contains(name, pts)
        geom = shapely.contains_xy(ws.geometry(name), pts[:, 0], pts[:, 1])
        suspect = np.flatnonzero((exact != ref[name]) & far)
        if len(suspect):
            # Sampling can also miss a set of failing lock angles narrower than h
            # far from every boundary: where a healthy 2R's unreachable lens is
            # thin in angle everywhere (both elbows of W1's 2R a hair inside a
            # 75-degree gap of B2: every point of a band 0.5 deep fails for only
            # 0.13-0.6 degrees of A1). Points the reference misjudges only for
            # want of samples change their verdict at finer ones; a real engine
            # error does not, so only the disagreements that remain count.
            finer = RECHECK_FACTOR * (samples - 1) + 1
            again = reference_contains(robot, pts[suspect], finer)[name]
            suspect = suspect[exact[suspect] != again]
        n_ref = len(suspect)
        n_geom = int(np.sum((geom != exact) & (dist > 2 * ws.max_error + 1e-9)))
        # Counting grid points estimates the area to within (perimeter x cell);
        # sampling misjudges at most a band of width `band` along the boundary.
        own = boundary_lines(ws, [name]) if ws.area(name) > 0.0 else lines
        perimeter = own.length
        area_ref = float(ref[name].sum()) * cell * cell
        area_tol = perimeter * (cell + band) + 4 * cell * cell
        # The polygon's chords deviate at most max_error from the arcs.
        geom_tol = perimeter * ws.max_error + 1e-12
        msgs = []
        if n_ref:
            msgs.append(f"{n_ref} points disagree with the reference beyond {band:.3g}")
        if n_geom:
            msgs.append(f"{n_geom} points of the polygon disagree with the exact test")
        if abs(ws.area(name) - area_ref) > area_tol:
            msgs.append(
                f"area {ws.area(name):.6g} vs reference {area_ref:.6g} (tol {area_tol:.3g})"
            )
        if abs(ws.area(name) - ws.geometry(name).area) > geom_tol:
            msgs.append(
                f"area {ws.area(name):.9g} vs polygon {ws.geometry(name).area:.9g} "
                f"(tol {geom_tol:.3g})"
            )
        region = ws.regions[name]
        if region.exact_area:
            # Green's theorem needs closed loops, and its area must match a polygon
            # 100 times finer to within that polygon's own chord error: this catches
            # a piece counted twice or missing, which the coarse check can let by.
            if not boundary_is_closed(region.boundary, 1e-6 * robot.reach):
                msgs.append("the oriented boundary pieces do not close")
            fine = region.max_error / 100.0
            poly, length = polygons_from_boundary(
                region.boundary, lambda xy, n=name: ws.contains(n, xy), robot.reach, fine
            )
            # (plus 1e-8 reach^2: a sliver thinner than the fine chords may vanish)
            if abs(poly.area - ws.area(name)) > length * fine + 1e-8 * robot.reach**2:
                msgs.append(
                    f"area {ws.area(name):.9g} vs a 100x finer polygon {poly.area:.9g} "
                    f"(tol {length * fine:.3g})"
                )
            # Rebuilt from its own true pieces (as WF is from its parts' pieces), a
            # region must keep its area: a piece lost or doubled in the re-split
            # shows here (WF of F = {} once lost a 6e-8 rad piece of W0's).
            again = _rebuilt_area(region, lambda xy, n=name: ws.contains(n, xy), robot.reach)
            curved = [bp for bp in region.boundary if not isinstance(bp.curve, Arc)]
            # (Green's chords along a curve that is not a circle are within
            # GREEN_CHORD_ERROR * reach * its length; arcs are exact to rounding.)
            slack = AREA_ROUNDING * robot.reach**2 + GREEN_CHORD_ERROR * robot.reach * sum(
                shapely.LineString(bp.polyline(region.max_error)).length for bp in curved
            )
            if abs(again - ws.area(name)) > slack:
                msgs.append(
                    f"area {ws.area(name):.12g} vs rebuilt from its pieces {again:.12g} "
                    f"(tol {slack:.3g})"
                )
        if msgs:
            problems[name] = "; ".join(msgs)
    # WF lies in each of its parts, and is W0 itself when no joint may fail.
    wf_msgs = []
    for part in region_parts(robot, "WF"):
        slack = AREA_ROUNDING * robot.reach**2
        if not (ws.regions["WF"].exact_area and ws.regions[part].exact_area):
            slack += boundary_lines(ws, [part]).length * ws.regions[part].max_error
        if ws.area("WF") > ws.area(part) + slack:
            wf_msgs.append(f"area {ws.area('WF'):.12g} exceeds {part}'s {ws.area(part):.12g}")
    if not robot.failures and ws.area("WF") != ws.area("W0"):
        wf_msgs.append(f"F is empty but WF's area {ws.area('WF'):.12g} is not W0's")
    if wf_msgs:
        problems["WF"] = "; ".join([problems["WF"], *wf_msgs] if "WF" in problems else wf_msgs)
    return problems


def _rebuilt_area(region: Region, membership: Membership, scale: float) -> float:
    curves = [restrict_curve(bp.curve, bp.piece.ta, bp.piece.tb) for bp in region.boundary]
    return build_region(region.name, curves, membership, scale, region.max_error).area


def _interval(
    draw: st.DrawFn, min_width: float = 0.0, max_width: float = 360.0
) -> tuple[float, float]:
    kind = draw(st.sampled_from(["any", "any", "any", "full", "tiny", "cross180", "sym"]))
    if kind == "full" and max_width >= 360.0:
        lo = draw(st.floats(-180, 180, allow_nan=False))
        return (lo, lo + 360.0)
    if kind == "sym":  # symmetric about 0, as physical limits usually are
        width = draw(st.floats(max(min_width, 1.0), max_width, allow_nan=False))
        return (-width / 2, width / 2)
    if kind == "tiny":
        width = draw(st.floats(max(min_width, 0.2), max(min_width, 0.2) + 3.0, allow_nan=False))
    else:
        width = draw(st.floats(max(min_width, 1.0), max_width, allow_nan=False))
    width = min(width, max_width)
    center = 180.0 if kind == "cross180" else draw(st.floats(-180, 180, allow_nan=False))
    return (center - width / 2, center + width / 2)


@st.composite
def random_robots(draw: st.DrawFn, physical: bool) -> Robot:
    """Random and degenerate robots: link relations, full circles, tiny and +-180 ranges."""
    length = st.floats(0.25, 2.0, allow_nan=False)
    l1, l2, l3 = draw(length), draw(length), draw(length)
    special = draw(
        st.sampled_from(["none", "none", "equal", "l2=l3", "l1=l2+l3", "l1=l3", "l1=l2"])
    )
    if special == "equal":
        l2 = l3 = l1
    elif special == "l2=l3":
        l3 = l2
    elif special == "l1=l2+l3":
        l1 = l2 + l3
    elif special == "l1=l3":
        l3 = l1
    elif special == "l1=l2":
        l2 = l1
    art: list[tuple[float, float]] = []
    phys: list[tuple[float, float] | None] = []
    for _ in range(3):
        if physical and draw(st.booleans()):
            b = _interval(draw, min_width=20.0, max_width=350.0)
            width = b[1] - b[0]
            frac = draw(st.floats(0.05, 1.0, allow_nan=False))
            a_width = width * frac
            start = b[0] + draw(st.floats(0.0, 1.0, allow_nan=False)) * (width - a_width)
            art.append((start, start + a_width))
            phys.append(b)
        else:
            art.append(_interval(draw))
            phys.append(None)
    failures = draw(st.sets(st.sampled_from([1, 2, 3])))
    return Robot.from_degrees((l1, l2, l3), art, phys if physical else None, sorted(failures))


# -- circular intervals for the joint-space tests (what-if, the GUI's cube) ---------------

TWO_PI = 2 * math.pi
ANGLE = st.floats(-math.pi, math.pi, allow_nan=False)
LENGTH = st.floats(0.25, 2.0, allow_nan=False)


@st.composite
def intervals(draw: st.DrawFn) -> JointLimits:
    """Circular intervals: any, crossing +-pi, tiny, and the full circle."""
    kind = draw(st.sampled_from(["any", "any", "cross", "tiny", "full"]))
    if kind == "full":
        lo = draw(ANGLE)
        return JointLimits(lo, lo + TWO_PI)
    center = math.pi if kind == "cross" else draw(ANGLE)
    width = draw(st.floats(0.01, 0.1) if kind == "tiny" else st.floats(0.1, 6.0))
    return JointLimits(center - width / 2, center + width / 2)


def inside_with_slack(q: np.ndarray, lim: JointLimits, slack: float) -> np.ndarray:
    return in_interval(q, lim.lower - slack, lim.span + 2 * slack)


def distance_to_walls(q: np.ndarray, lim: JointLimits) -> np.ndarray:
    """Circular distance of angles to the ends of an interval (inf for a full circle)."""
    if lim.is_full:
        return np.full(np.shape(q), np.inf)
    return np.minimum(
        np.abs(wrap_angle(q - lim.lower)), np.abs(wrap_angle(q - (lim.lower + lim.span)))
    )


# -- waiting on the GUI's background jobs (tests of the viser side) ------------------------


def wait_until(predicate, timeout: float = 60.0) -> None:
    """Poll ``predicate`` every 50 ms until it holds; fail after ``timeout`` seconds."""
    deadline = time.monotonic() + timeout
    while not predicate():
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.05)


def wait_for_progress(job: Any, timeout: float = 120.0) -> None:
    """Wait until a started search job (Optimise, Design for task) has reported progress."""
    progressed: list[float] = []
    original = job._on_progress

    def spy(fraction: float, best: float) -> None:
        progressed.append(fraction)
        original(fraction, best)

    job._on_progress = spy
    wait_until(lambda: len(progressed) > 0, timeout=timeout)
