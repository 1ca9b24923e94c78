"""The designs behind the GUI's preset buttons: the paper's examples (Section IV)."""

from __future__ import annotations

from .design import Design

__all__ = ["DEFAULT_PRESET", "PRESETS"]

_PAPER_LINKS = (1.0, 2.0, 1.0)
#: Half-width of A3 for Fig. 2(b), in degrees. WF splits into two pieces below
#: about 98.36 degrees; scanning A3 = +-95, +-90, ... gives two pieces from +-95
#: on, and +-90 shows a clear gap between them.
_FIG2B_A3_DEG = 90.0

PRESETS: dict[str, Design] = {
    "Fig. 1": Design.from_values(_PAPER_LINKS, [(-11, 11), (-100, 100), (-150, 150)]),
    "Fig. 2(a)": Design.from_values(_PAPER_LINKS, [(-11, 11), (-100, 100), (-100, 100)]),
    "Fig. 2(b)": Design.from_values(
        _PAPER_LINKS, [(-11, 11), (-100, 100), (-_FIG2B_A3_DEG, _FIG2B_A3_DEG)]
    ),
    "Equal links": Design.from_values((1.0, 1.0, 1.0), [(-11, 11), (-100, 100), (-150, 150)]),
}
"""The paper's examples (Section IV) and an equal-link variant, by button label."""

#: The robot shown when ``ftws-gui`` starts without ``--design``: the paper's Fig. 1.
DEFAULT_PRESET = "Fig. 1"
