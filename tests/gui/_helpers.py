"""Designs and strategies shared by the tests of ftws.gui."""

from __future__ import annotations

from hypothesis import strategies as st

from ftws import gui as gs

FIG1 = gs.PRESETS["Fig. 1"]


def design(**changes: object) -> gs.Design:
    """Fig. 1 with some fields changed (plain sequences, as ``Design.from_values`` takes)."""
    values = {
        "links": FIG1.links,
        "artificial": FIG1.artificial,
        "physical": FIG1.physical,
        "failures": FIG1.failures,
    }
    values.update(changes)
    return gs.Design.from_values(**values)  # type: ignore[arg-type]


def a3(half: float) -> gs.Design:
    """Fig. 1 with A3 = +-half degrees."""
    return design(artificial=[(-11, 11), (-100, 100), (-half, half)])


#: An angle in the GUI's range, a range (lo <= hi) of such angles, a link length in range.
angle = st.floats(min_value=-180.0, max_value=180.0, allow_nan=False)
angle_range = st.tuples(angle, angle).map(lambda p: (min(p), max(p)))
link = st.floats(min_value=gs.LINK_RANGE[0], max_value=gs.LINK_RANGE[1], allow_nan=False)
