"""ftws.gui.parameters: the parameters a design study runs over."""

from __future__ import annotations

import pytest

from ftws import gui as gs

from ._helpers import FIG1


@pytest.mark.parametrize("vary", gs.PARAMETERS)
def test_with_parameter_round_trips(vary: str) -> None:
    lo, hi = gs.parameter_range(FIG1, vary)
    value = lo + 0.3 * (hi - lo)
    d = gs.with_parameter(FIG1, vary, value)
    assert gs.parameter_value(d, vary) == pytest.approx(value)
    # Only that parameter moved, so a drag to it is reported as that parameter
    # (a half-width drag of a symmetric range included).
    assert gs.changed_parameter(FIG1, d) == vary
    assert gs.changed_parameter(FIG1, FIG1) is None


def test_changed_parameter_none_for_several_or_other_changes() -> None:
    two = gs.with_parameter(gs.with_parameter(FIG1, "A3", 100), "L1", 1.5)
    assert gs.changed_parameter(FIG1, two) is None
    both_ends = gs.with_artificial(FIG1, 3, (-140.0, 120.0))
    assert gs.changed_parameter(FIG1, both_ends) is None
    assert gs.changed_parameter(FIG1, gs.with_physical(FIG1, 2, (-170, 170))) is None


def test_parameter_range_respects_physical_limits() -> None:
    d = gs.with_physical(FIG1, 2, (-120.0, 150.0))
    assert gs.parameter_range(d, "A2") == (0.0, 120.0)
    assert gs.parameter_range(d, "A2.lo") == (-120.0, 100.0)
    assert gs.parameter_range(d, "A2.hi") == (-100.0, 150.0)
    assert gs.parameter_range(d, "L3") == gs.LINK_RANGE
    grid = gs.sweep_grid(d, "A2", 13)
    assert grid[0] == 0.0 and grid[-1] == 120.0 and len(grid) == 13
