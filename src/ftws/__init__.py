"""ftws: exact failure-tolerant workspaces of planar 3R robot arms.

>>> import ftws
>>> ws = ftws.compute(links=(1.0, 2.0, 1.0), artificial=[(-11, 11), (-100, 100), (-150, 150)])
>>> sorted(ws.regions)
['W0', 'W1', 'W2', 'W3', 'WF']
"""

from .arrangement import Arc, ParamCurve, Piece
from .atlas import Atlas, AtlasCell, atlas, atlas_figure
from .boundaries import candidates, candidates_w0, candidates_wi
from .geojson import save_geojson, workspace_geojson
from .gradient import AreaGradient
from .kinematics import forward_kinematics, ik_2r, jacobian, joint_positions, null_vector
from .membership import in_w0, in_wi, region_contains
from .optimizer import OptimizeResult, optimize
from .regions import BoundaryPiece, Region
from .robot import REGION_NAMES, Design, JointLimits, Robot
from .selfmotion import NullTrace, SelfMotionManifold, preimage, trace_null_vector
from .sweeps import SweepParameter, SweepRow, sweep, sweep_figure, sweep_values
from .taskdesign import TaskDesignResult, design_for_task
from .taskpaths import PathVerdict, path_after_failure
from .tasks import Task, TaskReport, check_task
from .tolerance import (
    ToleranceCell,
    ToleranceMap,
    check_failure_probability,
    expected_area,
    failure_weights,
    intersection_region,
    probability_from_rates,
    survival,
    tolerance_map,
    tolerated,
    tolerated_sets,
)
from .whatif import WhatIf, what_if
from .workspace import Verdict, Workspace, compute, compute_robot

__all__ = [
    "Arc",
    "AreaGradient",
    "Atlas",
    "AtlasCell",
    "BoundaryPiece",
    "Design",
    "OptimizeResult",
    "SweepRow",
    "Verdict",
    "WhatIf",
    "JointLimits",
    "NullTrace",
    "ParamCurve",
    "PathVerdict",
    "Piece",
    "REGION_NAMES",
    "Region",
    "Robot",
    "SelfMotionManifold",
    "SweepParameter",
    "Task",
    "TaskDesignResult",
    "TaskReport",
    "ToleranceCell",
    "ToleranceMap",
    "Workspace",
    "atlas",
    "atlas_figure",
    "candidates",
    "candidates_w0",
    "candidates_wi",
    "check_task",
    "check_failure_probability",
    "compute",
    "compute_robot",
    "design_for_task",
    "expected_area",
    "failure_weights",
    "forward_kinematics",
    "ik_2r",
    "in_w0",
    "in_wi",
    "intersection_region",
    "jacobian",
    "joint_positions",
    "null_vector",
    "optimize",
    "path_after_failure",
    "preimage",
    "probability_from_rates",
    "region_contains",
    "save_geojson",
    "survival",
    "sweep",
    "sweep_figure",
    "sweep_values",
    "tolerance_map",
    "tolerated",
    "tolerated_sets",
    "trace_null_vector",
    "what_if",
    "workspace_geojson",
]

__version__ = "0.1.0"
