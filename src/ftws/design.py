"""Design studies: the optimiser (:mod:`ftws.optimizer`) and sweeps (:mod:`ftws.sweeps`).

This module gathers their public names under the name they have always had
(``from ftws.design import optimize, sweep``); the code lives in the two
modules, one job each. The record of a design in degrees is
:class:`ftws.robot.Design`, also importable from here.

>>> from ftws.design import SweepParameter
>>> SweepParameter.parse("A3").label
'A3 half-width a (limits ±a, degrees)'
"""

from __future__ import annotations

from .optimizer import (
    DEFAULT_MAXITER,
    DEFAULT_POLISH_EVALS,
    DEFAULT_POPSIZE,
    MIN_LINK_FRACTION,
    OptimizeResult,
    optimize,
)
from .robot import Design
from .sweeps import (
    SWEEP_PARAMETERS,
    SweepParameter,
    SweepRow,
    sweep,
    sweep_figure,
    sweep_values,
)

__all__ = [
    "DEFAULT_MAXITER",
    "DEFAULT_POLISH_EVALS",
    "DEFAULT_POPSIZE",
    "Design",
    "MIN_LINK_FRACTION",
    "OptimizeResult",
    "SWEEP_PARAMETERS",
    "SweepParameter",
    "SweepRow",
    "optimize",
    "sweep",
    "sweep_figure",
    "sweep_values",
]
