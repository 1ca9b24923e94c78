"""The GUI's named constants: control ranges, timings and tolerances.

Angles here are in degrees, as the user types them (the GUI is an edge of the
package); lengths are in link-length units. Drawing constants (colours, line
widths, heights, the camera's fit) live in :mod:`ftws.gui.style` and
:mod:`ftws.gui.layout`.
"""

from __future__ import annotations

from ..robot import DESIGN_FORMAT, DESIGN_VERSION

__all__ = [
    "ANGLE_RANGE_DEG",
    "ANGLE_STEP_DEG",
    "BUSY_DELAY_S",
    "DEFAULT_PHYSICAL_DEG",
    "DESIGN_FORMAT",
    "DESIGN_VERSION",
    "FAILURE_PROBABILITY",
    "FAILURE_PROBABILITY_STEP",
    "FRAME_PROCESS_MIN_SHARE",
    "FRAME_PROCESS_PROBE_S",
    "LINK_RANGE",
    "LINK_STEP",
    "LINK_TYPED_STEP",
    "MAX_GENERATIONS",
    "MAX_SEED",
    "RAY_PARALLEL_TOL",
    "REACH_TOL",
]

#: Range of the link-length controls (link-length units); a loaded design must fit it.
LINK_RANGE = (0.1, 5.0)
#: Step of the link-length sliders.
LINK_STEP = 0.01
#: Step of the link-length number boxes (typed values).
LINK_TYPED_STEP = 0.001
#: Range of every joint-limit control, in degrees.
ANGLE_RANGE_DEG = (-180.0, 180.0)
#: Step of every angle slider, in degrees.
ANGLE_STEP_DEG = 0.5
#: Half-width of the physical range first offered when a joint's checkbox is ticked (degrees).
DEFAULT_PHYSICAL_DEG = 170.0
#: A computation running longer than this shows the busy indicator (seconds).
BUSY_DELAY_S = 0.1
# DESIGN_FORMAT and DESIGN_VERSION, the tag and version of saved design files,
# are the core's (ftws.robot), re-exported here for the GUI.
#: A click ray whose direction has |z| below this runs along the plane and misses it.
RAY_PARALLEL_TOL = 1e-12
#: Reaches closer than this (length units) are equal; also the floor of a fitted reach.
REACH_TOL = 1e-9
#: Most generations the Optimise slider offers.
MAX_GENERATIONS = 60
#: Largest seed the Optimise box accepts (a 31-bit integer).
MAX_SEED = 2**31 - 1
#: Each joint's failure probability before the user types one (equal: every
#: joint of F is then equally likely to be the one that fails).
FAILURE_PROBABILITY = (0.01, 0.01, 0.01)
#: Step of the failure-probability boxes.
FAILURE_PROBABILITY_STEP = 0.001
#: A frame process whose computations get less than this share of a core (CPU
#: time / wall time, averaged) is passed over: the machine has no spare core,
#: and a second computation at once would only slow both.
FRAME_PROCESS_MIN_SHARE = 0.75
#: ... for this long (seconds); then one frame measures the share again.
FRAME_PROCESS_PROBE_S = 2.0
