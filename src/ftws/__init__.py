"""ftws: exact failure-tolerant workspaces of planar 3R robot arms.

>>> import ftws
>>> ws = ftws.compute(links=(1.0, 2.0, 1.0), artificial=[(-11, 11), (-100, 100), (-150, 150)])
>>> sorted(ws.regions)
['W0', 'W1', 'W2', 'W3', 'WF']
"""

from .atlas import Atlas, AtlasCell, atlas, atlas_figure
from .boundaries import Arc, ParamCurve, Piece, candidates, candidates_w0, candidates_wi
from .design import OptimizeResult, SweepRow, optimize, sweep, sweep_figure, sweep_values
from .inspector import WhatIf, what_if
from .kinematics import forward_kinematics, ik_2r, jacobian, joint_positions, null_vector
from .membership import in_w0, in_wi, region_contains
from .regions import BoundaryPiece, Region
from .robot import REGION_NAMES, JointLimits, Robot
from .selfmotion import NullTrace, SelfMotionManifold, preimage, trace_null_vector
from .workspace import Verdict, Workspace, compute, compute_robot

__all__ = [
    "Arc",
    "Atlas",
    "AtlasCell",
    "BoundaryPiece",
    "OptimizeResult",
    "SweepRow",
    "Verdict",
    "WhatIf",
    "JointLimits",
    "NullTrace",
    "ParamCurve",
    "Piece",
    "REGION_NAMES",
    "Region",
    "Robot",
    "SelfMotionManifold",
    "Workspace",
    "atlas",
    "atlas_figure",
    "candidates",
    "candidates_w0",
    "candidates_wi",
    "compute",
    "compute_robot",
    "forward_kinematics",
    "ik_2r",
    "in_w0",
    "in_wi",
    "jacobian",
    "joint_positions",
    "null_vector",
    "optimize",
    "preimage",
    "region_contains",
    "sweep",
    "sweep_figure",
    "sweep_values",
    "trace_null_vector",
    "what_if",
]

__version__ = "0.1.0"
