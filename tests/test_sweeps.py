"""SweepParameter: the one grammar of a swept design parameter (sweep itself: test_design.py)."""

from __future__ import annotations

import math

import pytest

from ftws.robot import Design
from ftws.sweeps import SWEEP_PARAMETERS, SweepParameter

FIG1 = Design.from_values((1, 2, 1), [(-11, 11), (-100, 100), (-150, 150)])


def test_every_parameter_parses_back_from_its_name() -> None:
    names = [p.name for p in SWEEP_PARAMETERS]
    assert names == [
        "A1", "A2", "A3", "A1.lo", "A1.hi", "A2.lo", "A2.hi", "A3.lo", "A3.hi", "L1", "L2", "L3"
    ]  # fmt: skip
    for p in SWEEP_PARAMETERS:
        assert SweepParameter.parse(p.name) == p
        assert SweepParameter.parse(p.name.lower()) == p
        assert SweepParameter.parse(p) is p


@pytest.mark.parametrize(
    ("name", "value", "changed", "label"),
    [
        ("A3", 150.0, ((-11, 11), (-100, 100), (-90, 90)), "A3 half-width a (limits ±a, degrees)"),
        ("A2.lo", -100.0, ((-11, 11), (90, 100), (-150, 150)), "A2 lower limit (degrees)"),
        ("A1.hi", 11.0, ((-11, 90), (-100, 100), (-150, 150)), "A1 upper limit (degrees)"),
    ],
)
def test_value_with_value_and_label_of_a_range(name, value, changed, label) -> None:
    p = SweepParameter.parse(name)
    assert p.value(FIG1) == value
    moved = p.with_value(FIG1, 90)
    assert moved.artificial == changed
    assert p.value(moved) == 90.0
    assert moved.links == FIG1.links and moved.failures == FIG1.failures
    assert p.label == label


def test_link_parameter() -> None:
    p = SweepParameter.parse("L2")
    assert p.value(FIG1) == 2.0
    assert p.with_value(FIG1, 1.5).links == (1.0, 1.5, 1.0)
    assert p.label == "l2 (link-length units)"
    assert p.range(FIG1, link_range=(0.1, 5.0)) == (0.1, 5.0)


def test_half_width_of_an_off_centre_range_is_half_its_span() -> None:
    d = Design.from_values((1, 2, 1), [(0, 40), (-100, 100), (-150, 150)])
    assert SweepParameter.parse("A1").value(d) == 20.0


def test_ranges_respect_the_physical_limits() -> None:
    d = Design.from_values(
        (1, 2, 1), [(-11, 11), (-100, 100), (-100, 100)], [None, None, (-120, 170)]
    )
    assert SweepParameter.parse("A3").range(d) == (0.0, 120.0)
    assert SweepParameter.parse("A3.lo").range(d) == (-120.0, 100.0)
    assert SweepParameter.parse("A3.hi").range(d) == (-100.0, 170.0)
    assert SweepParameter.parse("A2").range(d) == (0.0, 180.0)
    assert SweepParameter.parse("L1").range(d) == (0.0, math.inf)


@pytest.mark.parametrize("bad", ["B3", "A4", "A3.mid", "L", 3, None])
def test_unknown_parameters_list_the_valid_ones(bad) -> None:
    with pytest.raises(ValueError, match=r"vary must be one of A1, A2, A3 \(half-width\)"):
        SweepParameter.parse(bad)


def test_with_value_needs_a_finite_number() -> None:
    with pytest.raises(ValueError, match="value of A3 must be a finite number, got nan"):
        SweepParameter.parse("A3").with_value(FIG1, math.nan)
