"""The colours and labels of the regions, shared by the figures, the GUI and its plots.

Plain data only (hex strings), so that any layer can read it without
importing matplotlib or viser. The palette is Okabe & Ito's colour-blind-safe
set; WF gets the strongest colour so that it stands out over W0-W3. The cells
of the tolerance map are coloured by how many failures they survive, on a
sequential colour-blind-safe ramp (viridis: dark for none, yellow for all).
"""

from __future__ import annotations

from .names import N_JOINTS, REGION_NAMES

__all__ = [
    "CANDIDATE_COLOR",
    "REGION_COLORS",
    "REGION_LABELS",
    "TASK_COLORS",
    "TOLERANCE_EDGE_COLOR",
    "WF_COLOR",
    "tolerance_colors",
]

#: Fill and line colour of each region.
REGION_COLORS: dict[str, str] = {
    "W0": "#0072B2",
    "W1": "#E69F00",
    "W2": "#009E73",
    "W3": "#CC79A7",
    "WF": "#D55E00",
}
#: The failure-tolerant workspace's colour (also its curve in the design-studies plots).
WF_COLOR = REGION_COLORS["WF"]
#: Colour of the candidate boundary curves.
CANDIDATE_COLOR = "#555555"
#: Legend labels of the regions.
REGION_LABELS: dict[str, str] = {
    "W0": "W0 (pre-failure)",
    "W1": "W1 (joint 1 fails)",
    "W2": "W2 (joint 2 fails)",
    "W3": "W3 (joint 3 fails)",
    "WF": "WF (failure-tolerant)",
}
#: A task drawn over the regions: what lies in WF, what lies outside WF, where a path
#: breaks, and (in the GUI) a task not checked yet, such as a path of one vertex.
TASK_COLORS: dict[str, str] = {
    "inside": "#000000",
    "outside": "#C00000",
    "break": "#C00000",
    "draft": "#777777",
}

assert tuple(REGION_COLORS) == REGION_NAMES == tuple(REGION_LABELS)

#: Viridis at ``k / n`` for ``k = 0 .. n`` (matplotlib's values, rounded to 8 bits),
#: per size ``n`` of the failure set; a set of one value (``n = 0``) is its top.
_VIRIDIS_STEPS: dict[int, tuple[str, ...]] = {
    0: ("#fde725",),
    1: ("#440154", "#fde725"),
    2: ("#440154", "#21918c", "#fde725"),
    3: ("#440154", "#31688e", "#35b779", "#fde725"),
}
#: Boundaries between the cells of the tolerance map.
TOLERANCE_EDGE_COLOR = "#1a1a1a"

assert set(_VIRIDIS_STEPS) == set(range(N_JOINTS + 1))


def tolerance_colors(n_failures: int) -> tuple[str, ...]:
    """Colours of the tolerance map's cells by the number of failures survived, 0 to ``n_failures``.

    A sequential, colour-blind-safe ramp (viridis): entry ``k`` colours the
    cells whose points survive ``k`` of the ``n_failures`` failures, from dark
    purple (none) to yellow (all of them: WF).

    Raises
    ------
    ValueError
        For a size that is not 0 to 3.

    Examples
    --------
    >>> tolerance_colors(2)
    ('#440154', '#21918c', '#fde725')
    >>> tolerance_colors(4)
    Traceback (most recent call last):
    ...
    ValueError: n_failures must be 0, 1, 2 or 3 (the size of a failure set), got 4
    """
    if isinstance(n_failures, bool) or n_failures not in _VIRIDIS_STEPS:
        raise ValueError(
            f"n_failures must be 0, 1, 2 or 3 (the size of a failure set), got {n_failures!r}"
        )
    return _VIRIDIS_STEPS[n_failures]
