"""The colours and labels of the regions, shared by the figures, the GUI and its plots.

Plain data only (hex strings), so that any layer can read it without
importing matplotlib or viser. The palette is Okabe & Ito's colour-blind-safe
set; WF gets the strongest colour so that it stands out over W0-W3.
"""

from __future__ import annotations

from .names import REGION_NAMES

__all__ = ["CANDIDATE_COLOR", "REGION_COLORS", "REGION_LABELS", "TASK_COLORS", "WF_COLOR"]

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
