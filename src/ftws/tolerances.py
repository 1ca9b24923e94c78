"""Every tolerance of the engine, named once, with the one thing it guards.

Most engine fixes in the history of ftws were tolerance regressions, so they
live here and nowhere else: no engine module writes a bare tolerance literal.
The groups are by unit:

* **lengths** relative to the robot's reach ``l1 + l2 + l3`` (multiply by
  the reach, called ``scale`` in the arrangement, before use);
* **areas** relative to the reach squared;
* **angles** in radians (joint angles, arc angles);
* **curve parameters** (the parameter of an arc is its angle, so these are
  radians on arcs too) and pure numbers;
* **degrees**, only at the input edge (user-typed ranges);
* **counts**: samples and iterations, in a separate group at the end.

Changing a value here changes the mathematics: run the cross-check
(``tests/test_crosscheck.py``) after any change.

>>> from ftws import tolerances
>>> tolerances.TANGENT_TOL < tolerances.SNAP_TOL
True
"""

from __future__ import annotations

import math

__all__ = [
    # constants of the circle
    "TWO_PI",
    "GOLDEN",
    "GOLDEN_RATIO_INV",
    # lengths (relative to reach)
    "DEGENERATE_TOL",
    "TANGENT_TOL",
    "MEETING_TOL",
    "COPY_TOL",
    "COPY_RING_ROUNDING",
    "EPS_MAX",
    "EPS_MIN",
    "SNAP_TOL",
    "DUPLICATE_TOL",
    "CLOSED_TOL",
    "DEFAULT_RESOLUTION",
    "SIDE_POLYLINE_ERROR",
    "GREEN_CHORD_ERROR",
    "CURVE_COARSE_ERROR",
    "SELF_COARSE_ERROR",
    "ARC_COARSE_ERROR",
    "CHORD_BOX_SLACK",
    "TOUCH_SEED_TOL",
    "PIN_FK_TOL",
    "NEWTON_TOL",
    "REACHED_TOL",
    "DLS_DAMPING",
    "DLS_MIN_DAMPING",
    "REACH_SLACK",
    "GRADIENT_STEP_LENGTH",
    # areas
    "AREA_ROUNDING",
    "CELL_AREA_ROUNDING",
    # angles (radians)
    "ANGLE_TOL",
    "JUNCTION_TOL",
    "LIMITS_ROUNDING",
    "SAME_PIECE_ANGLE",
    "MIN_SAMPLE_STEP",
    "PIN_TOL",
    "MAX_TURN",
    "RUN_MAX_STEP",
    "AT_LIMIT",
    "MAX_JOINT_STEP",
    "MIN_JOINT_STEP",
    # curve parameters and pure numbers
    "MERGE_TOL",
    "MEETING_PARAM_TOL",
    "HIT_PARAM_TOL",
    "SELF_PARAM_GAP",
    "ROOT_PARAM_TOL",
    "MIN_PARAM_GAP",
    "TANGENT_STEP",
    "PARAM_ULPS",
    "REFINED_GAP2",
    "LM_DAMPING_START",
    "LM_DAMPING_STALL",
    "STALL_GAP2",
    "STALL_GAIN",
    "TINY",
    "EPS_FRACTION",
    "SAME_PIECE_FRACTION",
    "COS_SLACK",
    "NULL_SINGULAR_TOL",
    "MIN_STEP_FRACTION",
    "CLOSEST_FTOL",
    "CLOSEST_GTOL",
    "POLISH_MIN_FRACTION",
    "POLISH_FATOL",
    "STEP_SLACK",
    "ROOT_COS_SLACK",
    "ON_SEGMENT_SLACK",
    "FACE_CLEARANCE",
    "GRADIENT_PARTIAL_STEP",
    "KINK_TOL",
    "END_PROBE",
    # degrees
    "FULL_CIRCLE_SLACK_DEG",
    "GRADIENT_STEP_DEG",
    # counts
    "GRADIENT_NODES",
    "CHECK_SAMPLES",
    "REFINE_STEPS",
    "DENSE_PAIRS",
    "FEW_CUTS",
    "ONE_PASS_SAMPLES",
    "CHORD_BLOCK",
    "BISECT_STEPS",
    "COPY_SAMPLES",
    "COPY_BISECT_STEPS",
    "ZERO_END_SAMPLES",
    "ZERO_END_QUARTERINGS",
    "RUN_SAMPLES",
    "RUN_MAX_SPLIT",
    "RUN_REFINE_ROUNDS",
    "VALID_BISECT_STEPS",
    "SECTIONS",
    "REFINE_MEETING_ITERS",
    "STALL_STEPS",
    "ROOT_ITERS",
    "TOUCH_SEARCH_ITERS",
    "CURVE_START_SAMPLES",
    "CURVE_REFINE_ROUNDS",
    "CURVE_MAX_SAMPLES",
    "PREIMAGE_MAX_REFINE",
    "PREIMAGE_MAX_SPLIT",
    "PREIMAGE_MAX_BISECT",
    "PREIMAGE_MIN_SAMPLES",
    "TRACE_NEWTON_ITERS",
    "CLOSEST_GRID",
    "CLOSEST_STARTS",
    "CLOSEST_MAXITER",
    "DLS_ITERS",
    "FOLLOW_NEWTON_ITERS",
    "CACHE_SIZE",
]

# -- constants of the circle (not tolerances) ---------------------------------------------

#: A full turn, radians.
TWO_PI = 2.0 * math.pi
#: Fraction used to pick one interior sample of an interval: an irrational
#: fraction never lands on symmetric special angles (0, pi) by construction.
GOLDEN = 0.3819660112501051
#: ``1 - GOLDEN``: the step of a golden-section search.
GOLDEN_RATIO_INV = 0.6180339887498949

# -- lengths, relative to the reach --------------------------------------------------------

#: A length below this counts as zero (|s| of a folded 2R sub-chain, a radius of 0).
DEGENERATE_TOL = 1e-12
#: Circles whose centres and radii agree within this are one circle; two circles
#: whose intersection half-chord is below it touch once (a tangency).
TANGENT_TOL = 1e-9
#: A refined meeting point of two curves (or a zero of a signed distance) closer than this is real.
MEETING_TOL = 1e-9
#: A non-circular candidate within this of an arc retraces it (the copy is cut out).
COPY_TOL = 1e-11
#: Margin (times scale**2) on squared distances from one matrix product: above its rounding.
COPY_RING_ROUNDING = 1e-12
#: Largest offset of the two side points that classify a boundary piece.
EPS_MAX = 1e-6
#: Smallest such offset (and, divided by EPS_FRACTION, the distance at which two curves are one).
EPS_MIN = 1e-10
#: Piece end points closer than this are snapped together before polygonising.
SNAP_TOL = 1e-6
#: Boundary pieces whose ends and middles all lie this close trace one path (one is kept).
DUPLICATE_TOL = 1e-8
#: Largest gap between a boundary piece's end and the next piece's start of a closed loop.
CLOSED_TOL = 1e-6
#: Default largest deviation of a drawn polyline from its exact curve.
DEFAULT_RESOLUTION = 2e-4
#: Chord error of the polyline that measures distances to non-circular curves in the side test.
SIDE_POLYLINE_ERROR = 1e-4
#: Chord error of the polyline that integrates Green's theorem along a non-circular curve.
GREEN_CHORD_ERROR = 1e-7
#: Chord error of the coarse polylines seeding curve-curve meeting points.
CURVE_COARSE_ERROR = 2e-3
#: Chord error of the coarse polyline seeding a curve's self-crossings.
SELF_COARSE_ERROR = 1e-4
#: Chord error of the coarse samples seeding curve-arc meeting points.
ARC_COARSE_ERROR = 1e-3
#: Chord boxes grow by this when pairing chords for self-crossings (no rounding loses a pair).
CHORD_BOX_SLACK = 1e-9
#: A local minimum of a curve's distance to a circle below this seeds a tangency search.
TOUCH_SEED_TOL = 1e-2
#: A pinned self-motion crossing must still reach the point within this.
PIN_FK_TOL = 1e-13
#: Residual at which a Newton projection onto ``f(q) = x`` stops (trace and IK follow).
NEWTON_TOL = 1e-13
#: A what-if closest point within this of the target counts as reached.
REACHED_TOL = 1e-10
#: Initial damping of the damped least-squares IK of the end-effector drag.
DLS_DAMPING = 0.05
#: Smallest such damping (also the regularisation of the IK's Newton projection).
DLS_MIN_DAMPING = 1e-6
#: A task point beyond the reach (or inside the base's hole) by less than this is not refused.
REACH_SLACK = 1e-12

#: Step of the area gradient's finite-difference fallback for a link length.
GRADIENT_STEP_LENGTH = 1e-6

# -- areas, relative to the reach squared ----------------------------------------------------

#: Rounding allowed between a polygon's area and the exact one, and below zero for an empty region.
AREA_ROUNDING = 1e-12
#: A tolerance-map cell (a signed sum of up to 8 exact areas) within this of zero is empty.
CELL_AREA_ROUNDING = 1e-12

# -- angles, radians -----------------------------------------------------------------------------

#: Slack when testing whether an angle lies on an arc or inside a joint range.
ANGLE_TOL = 1e-10
#: A curve ending on an arc's end (a T-junction) meets it at angles this far past the end.
JUNCTION_TOL = 1e-7
#: Rounding of limits given in degrees when testing that one range holds another.
LIMITS_ROUNDING = 1e-12
#: Two pieces of one circle whose middles and spans agree within this are one piece.
SAME_PIECE_ANGLE = 1e-7
#: Smallest angular step between samples of a drawn arc.
MIN_SAMPLE_STEP = 1e-6
#: A self-motion sample this close to a physical limit of joint 2 or 3 is pinned onto it.
PIN_TOL = 1e-6
#: A null-vector trace step is halved when the unit null vector turns more than this in it.
MAX_TURN = 0.5
#: A joint this close to an end of its interval counts as on it (IK follow).
AT_LIMIT = 1e-12
#: Largest joint step between two samples locating where a non-circular family is
#: defined: a member turning a joint faster is sampled more finely there, so that
#: it cannot step over a joint's gap (a range's complement) unseen.
RUN_MAX_STEP = 0.1
#: Largest joint step of one IK iteration.
MAX_JOINT_STEP = 0.3
#: An IK step below this has converged.
MIN_JOINT_STEP = 1e-15

# -- curve parameters and pure numbers ----------------------------------------------------

#: Two split parameters of one curve closer than this are one cut.
MERGE_TOL = 1e-11
#: Two refined meeting points of a curve pair closer than this in both parameters are one.
MEETING_PARAM_TOL = 1e-9
#: Two meeting points of a curve with one arc closer than this in the curve's parameter are one.
HIT_PARAM_TOL = 1e-12
#: A curve's self-crossing needs its two parameters at least this far apart.
SELF_PARAM_GAP = 1e-7
#: Width at which a bracketed root search stops.
ROOT_PARAM_TOL = 1e-13
#: A parameter interval narrower than this is not refined further.
MIN_PARAM_GAP = 1e-15
#: Central-difference step of a curve's tangent, relative to its parameter span (at least 1).
TANGENT_STEP = 1e-6
#: Pre-image sample gaps narrower than this many ulps of the parameter are not split.
PARAM_ULPS = 8.0
#: Squared gap (relative to the squared extent) at which a meeting refinement has converged.
REFINED_GAP2 = 1e-24
#: Initial Levenberg-Marquardt damping of a meeting refinement.
LM_DAMPING_START = 1e-6
#: A meeting refinement whose damping grows past this has stalled (no meeting there).
LM_DAMPING_STALL = 1e4
#: A meeting refinement whose squared gap stays above this (relative to the squared extent) ...
STALL_GAP2 = 1e-14
#: ... and shrank by less than this fraction over STALL_STEPS steps has stalled (no meeting).
STALL_GAIN = 1e-4
#: Guard against division by zero in the meeting refinement.
TINY = 1e-300
#: The side-test offset never exceeds this fraction of the distance to the nearest other curve.
EPS_FRACTION = 0.25
#: Two pieces of one circle are one piece only if they agree within this fraction of the shorter.
SAME_PIECE_FRACTION = 0.25
#: A cosine this far beyond +-1 (rounding) still gives the double root.
COS_SLACK = 1e-12
#: Default ``singular_tol`` of the null-vector trace: ``|nJ| < tol * reach**2`` is singular.
NULL_SINGULAR_TOL = 1e-8
#: A trace step shorter than this fraction of the requested one signals a singularity.
MIN_STEP_FRACTION = 1e-6
#: L-BFGS-B tolerances of the what-if closest-point search.
CLOSEST_FTOL = 1e-16
CLOSEST_GTOL = 1e-14
#: The optimiser's polish stops when its simplex is below this fraction of the box ...
POLISH_MIN_FRACTION = 1e-6
#: ... or its values agree within this (relative).
POLISH_FATOL = 1e-10
#: Slack (in steps) for the last value of ``sweep_values`` landing on ``stop``.
STEP_SLACK = 1e-9
#: Slack on ``|c| <= 1`` when a path event solves ``cos(theta - phi) = c``: a double
#: root (a tangency) pushed just past 1 by rounding is kept (extra events are safe).
ROOT_COS_SLACK = 1e-9
#: A tangency counts as on a path's segment within this fraction of the segment.
ON_SEGMENT_SLACK = 1e-9
#: A polygon face is labelled at a point this many chord errors from its edges where it can be.
FACE_CLEARANCE = 4.0

#: Step of the central differences of a closed-form radius in the area gradient (radians, lengths).
GRADIENT_PARTIAL_STEP = 1e-6
#: Two coincident arcs' area rates that differ by more than this (relative) make a kink.
KINK_TOL = 1e-6
#: Where, as a fraction of its first or last coarse interval, a curve is probed for |g| falling.
END_PROBE = 1e-6

# -- degrees, at the input edge ---------------------------------------------------------------

#: A user range may exceed 360 degrees by this much (rounding) and count as the full circle.
FULL_CIRCLE_SLACK_DEG = 1e-9
#: Step of the area gradient's finite-difference fallback for a limit.
GRADIENT_STEP_DEG = 1e-4

# -- counts: samples and iterations ----------------------------------------------------------

#: Points per piece at which the two-sided test is repeated to find a missed meeting point.
CHECK_SAMPLES = 9
#: Gauss-Legendre nodes per boundary piece in the area gradient's boundary integral.
GRADIENT_NODES = 24
#: Polygon refinements (each 10 times finer) before the arrangement-wide fallback.
REFINE_STEPS = 5
#: Up to this many pieces, close pairs are found from the full distance matrix.
DENSE_PAIRS = 200
#: Up to this many cuts in all, the split orders them in plain Python (same floats as arrays).
FEW_CUTS = 400
#: Up to this many held-angle samples, a membership test takes them in one pass (not two).
ONE_PASS_SAMPLES = 1000
#: Chords per block when pairing chords whose boxes overlap (self-crossing search).
CHORD_BLOCK = 32
#: Bisection steps locating a change of the two-sided test along a piece.
BISECT_STEPS = 40
#: Points of a non-circular candidate checked against the arcs for retraced stretches.
COPY_SAMPLES = 257
#: Precision (in bisection steps, bits) locating the end of a retraced stretch.
COPY_BISECT_STEPS = 48
#: Extra samples in a coarse interval that ends on a circle (a hidden crossing next to it).
ZERO_END_SAMPLES = 16
#: Samples of such an interval 4, 16, ... times closer to its end on the circle (a crossing by it).
ZERO_END_QUARTERINGS = 14
#: Samples locating the runs where a non-circular candidate family is defined.
RUN_SAMPLES = 181
#: Most samples added in one gap between two of them, per round (see RUN_MAX_STEP).
RUN_MAX_SPLIT = 64
#: Rounds of that refinement.
RUN_REFINE_ROUNDS = 3
#: Precision (in bisection steps, bits) locating the end of such a run.
VALID_BISECT_STEPS = 60
#: Points per bracket and step of a multi-section search (each step narrows it 16 times).
SECTIONS = 15
#: Levenberg-Marquardt iterations of a meeting refinement.
REFINE_MEETING_ITERS = 60
#: Steps over which a meeting refinement's progress is judged (see STALL_GAIN).
STALL_STEPS = 4
#: Iterations of the bracketed (Illinois) root search.
ROOT_ITERS = 40
#: Multi-section steps of a tangency search (each keeps 2 of 16 sub-intervals: 8**-12 in all).
TOUCH_SEARCH_ITERS = 12
#: Initial samples of a non-circular curve, refinement rounds, and the most samples kept.
CURVE_START_SAMPLES = 33
CURVE_REFINE_ROUNDS = 64
CURVE_MAX_SAMPLES = 200_000
#: Pre-image sampling: refinement rounds, most parts a gap is split into per round,
#: bisection steps of a cut end, and the smallest sample count per curve.
PREIMAGE_MAX_REFINE = 64
PREIMAGE_MAX_SPLIT = 16
PREIMAGE_MAX_BISECT = 64
PREIMAGE_MIN_SAMPLES = 16
#: Newton iterations correcting each null-vector trace step.
TRACE_NEWTON_ITERS = 12
#: Grid per healthy joint, polished starts and L-BFGS-B iterations of the what-if closest point.
CLOSEST_GRID = 121
CLOSEST_STARTS = 6
CLOSEST_MAXITER = 200
#: Damped least-squares iterations of the end-effector drag.
DLS_ITERS = 100
#: Newton iterations of its local projection onto the pre-image.
FOLLOW_NEWTON_ITERS = 30
#: Regions the engine's cache keeps.
CACHE_SIZE = 96
