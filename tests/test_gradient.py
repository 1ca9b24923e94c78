"""The area gradient (ftws.gradient) against central finite differences of ftws.compute.

The areas are exact (to about 1e-12), so a central difference with a step of
1e-4 degrees (1e-6 for the lengths) is good to about 1e-7: every derivative
must agree within 1e-5 + 1e-4 of its size. The robots have asymmetric limits
(a smooth area) except where a test is about the kinks of symmetric ones.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

import ftws
from ftws.gradient import AreaGradient, area_gradient

ABS, REL = 1e-5, 1e-4
STEP_DEG, STEP_LEN = 1e-4, 1e-6

ROBOTS = {
    "no physical limits": ([1, 1.7, 0.8], [(-13, 9), (-95, 104), (-140, 151)], None, [1, 2, 3]),
    # physical limits: corner traces, their cusps, a concentric corner trace in W2
    "physical limits": (
        [1, 1.7, 0.8],
        [(-13, 9), (-95, 104), (-140, 151)],
        [(-160, 165), (-150, 171), (-168, 162)],
        [1, 2, 3],
    ),
    "random with physical limits": (
        [0.83, 0.64, 1.2],
        [(-41, 23), (-88, 61), (-122, 97)],
        [(-150, 141), None, (-163, 158)],
        [1, 3],
    ),
}


def _areas(links, artificial, physical, failures) -> dict[str, float]:
    ws = ftws.compute(links, artificial, physical, failures)
    return {name: ws.area(name) for name in ftws.REGION_NAMES}


def _finite_differences(links, artificial, physical, failures) -> dict[str, dict[str, float]]:
    """Central differences of every region's area: ``{parameter: {region: d area}}``."""

    def moved(param: str, step: float) -> dict[str, float]:
        ls = list(links)
        art = [list(a) for a in artificial]
        phys = None if physical is None else [None if b is None else list(b) for b in physical]
        if param[0] == "L":
            ls[int(param[1]) - 1] += step
        else:
            rows = art if param[0] == "A" else phys
            assert rows is not None
            row = rows[int(param[1]) - 1]
            assert row is not None
            row[0 if param.endswith("lo") else 1] += step
        return _areas(ls, art, phys, failures)

    params = ["L1", "L2", "L3"] + [f"A{j}.{e}" for j in (1, 2, 3) for e in ("lo", "hi")]
    if physical is not None:
        params += [f"B{j}.{e}" for j in (1, 2, 3) if physical[j - 1] for e in ("lo", "hi")]
    out = {}
    for p in params:
        h = STEP_LEN if p[0] == "L" else STEP_DEG
        up, down = moved(p, h), moved(p, -h)
        out[p] = {name: (up[name] - down[name]) / (2 * h) for name in up}
    return out


def _value(g: AreaGradient, param: str) -> float:
    if param[0] == "L":
        return g.links[int(param[1]) - 1]
    pairs = g.artificial if param[0] == "A" else g.physical
    pair = pairs[int(param[1]) - 1]
    assert pair is not None
    return pair[0 if param.endswith("lo") else 1]


@pytest.mark.parametrize("case", sorted(ROBOTS))
def test_gradient_agrees_with_finite_differences(case: str) -> None:
    args = ROBOTS[case]
    ws = ftws.compute(*args)
    fd = _finite_differences(*args)
    for name in ftws.REGION_NAMES:
        g = ws.area_gradient(name)
        assert g.method == "boundary" and g.region == name
        assert g.kinks == (), (name, g.kinks)  # asymmetric limits: a smooth area
        for param, by_region in fd.items():
            want = by_region[name]
            got = _value(g, param)
            assert abs(got - want) <= ABS + REL * abs(want), (name, param, got, want)


def test_symmetric_limits_make_kinks_that_get_the_mean_of_both_sides() -> None:
    # Fig. 1: A2 = +-100 deg. Both ends of A2 give W2 the same outer circle, so
    # W2's area has a kink in each: widening A2 on one side moves that circle,
    # narrowing it does not (the other end still binds).
    args = ([1, 2, 1], [(-11, 11), (-100, 100), (-150, 150)], None, [1, 2, 3])
    ws = ftws.compute(*args)
    g = ws.area_gradient("W2")
    assert {"A2.lo", "A2.hi"} <= set(g.kinks)
    h = 1e-3
    base = ws.area("W2")
    lo_up = ftws.compute(args[0], [(-11, 11), (-100 + h, 100), (-150, 150)]).area("W2")
    lo_down = ftws.compute(args[0], [(-11, 11), (-100 - h, 100), (-150, 150)]).area("W2")
    right, left = (lo_up - base) / h, (base - lo_down) / h
    assert abs(right - left) > 0.1 * abs(left)  # two one-sided derivatives
    assert g.artificial[1][0] == pytest.approx(0.5 * (right + left), rel=1e-3)
    # The parameters it does not kink in come from the boundary integral.
    fd = _finite_differences(*args)
    for param in ("L1", "L2", "L3", "A1.lo", "A3.hi"):
        assert _value(g, param) == pytest.approx(fd[param]["W2"], rel=REL, abs=ABS)


def test_a_fallback_region_is_differentiated_by_finite_differences() -> None:
    # A region whose area came from the whole-arrangement fallback has no trusted
    # boundary pieces: its gradient is the central difference throughout. (Marked
    # here on an exact region, to test the path on every robot.)
    args = ([1, 1.7, 0.8], [(-13, 9), (-95, 104), (-140, 151)], None, [1, 2, 3])
    ws = ftws.compute(*args)
    regions = dict(ws.regions, W3=replace(ws.regions["W3"], exact_area=False))
    g = area_gradient(ws.robot, "W3", regions)
    assert g.method == "finite differences"
    exact = ws.area_gradient("W3")
    assert g.links == pytest.approx(exact.links, rel=1e-5, abs=1e-6)
    for got, want in zip(g.artificial, exact.artificial):
        assert got == pytest.approx(want, rel=1e-4, abs=1e-5)


def test_gradient_shapes_units_and_names() -> None:
    ws = ftws.compute([1, 2, 1], [(-11, 11), (-100, 100), (0, 360)], [(-170, 170), None, None])
    g = ws.area_gradient("W0")
    assert g.physical[1] is None and g.physical[2] is None and g.physical[0] is not None
    assert g.artificial[2] == (0.0, 0.0)  # a free joint has no ends to move
    # Per degree: rotating A1 (both ends together) turns W0 about the base.
    assert math.isclose(g.artificial[0][0], -g.artificial[0][1], rel_tol=1e-9, abs_tol=1e-12)
    with pytest.raises(ValueError, match="W4"):
        ws.area_gradient("W4")


def test_gradient_of_an_empty_region_is_zero() -> None:
    # Joint 3 may lock anywhere: no radius is reachable for every lock angle.
    ws = ftws.compute((1, 2, 1.5), [(-11, 11), (-100, 100), (-180, 180)])
    assert ws.area("W3") == 0.0
    g = ws.area_gradient("W3")
    assert np.allclose(g.links, 0.0) and all(p == (0.0, 0.0) for p in g.artificial)


def test_finite_differences_at_a_shared_end_are_one_sided() -> None:
    # A3's lower end is B3's: a step of B3.lo up, or of A3.lo down, is not a valid
    # design. Those get the one-sided difference from the valid side.
    args = ([1, 1.7, 0.8], [(-13, 9), (-95, 104), (-140, 151)], [None, None, (-140, 165)], [1, 2])
    ws = ftws.compute(*args)
    regions = dict(ws.regions, W2=replace(ws.regions["W2"], exact_area=False))
    g = area_gradient(ws.robot, "W2", regions)
    assert g.method == "finite differences"
    h = STEP_DEG
    base = ws.area("W2")
    down = ftws.compute(args[0], args[1], [None, None, (-140 - h, 165)], args[3]).area("W2")
    phys3 = g.physical[2]
    assert phys3 is not None
    assert phys3[0] == pytest.approx((base - down) / h, rel=1e-6, abs=1e-9)
    exact = ws.area_gradient("W2")
    assert g.links == pytest.approx(exact.links, rel=1e-5, abs=1e-6)
