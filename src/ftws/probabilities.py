"""Failure probabilities: which joint failed, given that exactly one joint of F fails.

Joint ``i`` fails with probability ``p_i`` (independently; a failure rate
``r_i`` over a mission time ``t`` gives ``p_i = 1 - exp(-r_i t)``); joints
outside the failure set ``F`` never do. Given that exactly one joint of ``F``
fails, the failed joint is ``i`` with probability

    w_i = p_i prod_{j in F, j != i} (1 - p_j) / sum_{k in F} p_k prod_{j in F, j != k} (1 - p_j).

:func:`failure_weights` is the one check of probabilities (and of rates with
a mission time) that the survival map (:mod:`ftws.tolerance`), the optimiser's
``"expected"`` objective and the CLI share: bad values raise ``ValueError``
naming the field.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np

from . import validation
from .names import JOINTS

__all__ = ["check_failure_probability", "failure_weights", "probability_from_rates"]


def _per_joint(values: object, field: str) -> list[float]:
    """Three finite numbers >= 0, one per joint; ``TypeError`` / ``ValueError`` naming ``field``."""
    out = []
    for k, value in enumerate(validation.entries(values, field)):
        name = f"{field}[{k}] (joint {k + 1})"
        number = validation.number(value, name)
        if number < 0.0:
            raise ValueError(f"{name} must be >= 0, got {number!r}")
        out.append(number)
    return out


def _check_failures(failures: Iterable[int]) -> tuple[int, ...]:
    joints = validation.failure_set(failures, "failures")
    if not joints:
        raise ValueError(
            "failures is empty: with no joint that may fail, the probability of "
            "surviving a failure is undefined"
        )
    return joints


def check_failure_probability(
    failure_probability: Sequence[float],
    failures: Iterable[int] = JOINTS,
    *,
    field: str = "failure_probability",
) -> tuple[float, float, float]:
    """Check per-joint failure probabilities and return them as three floats.

    Parameters
    ----------
    failure_probability : sequence of 3 floats
        ``p_i``, the probability that joint ``i`` fails (one value per joint of
        the arm, also for joints outside ``failures``, whose value is unused).
    failures : iterable of int
        The failure set ``F``.
    field : str
        The name used in error messages.

    Returns
    -------
    tuple of 3 floats

    Raises
    ------
    ValueError
        Not three values, NaN or infinite, negative, above 1, all zero over
        ``F``, two or more joints of ``F`` failing with probability 1 (then
        "exactly one fails" is impossible), or an empty ``F``.
    TypeError
        A value that is not a number.

    Examples
    --------
    >>> check_failure_probability([0.2, 0.1, 0])
    (0.2, 0.1, 0.0)
    >>> check_failure_probability([0.2, float("nan"), 0])
    Traceback (most recent call last):
    ...
    ValueError: failure_probability[1] (joint 2) must be a finite number, got nan
    """
    joints = _check_failures(failures)
    p = _per_joint(failure_probability, field)
    for k, value in enumerate(p):
        if value > 1.0:
            raise ValueError(f"{field}[{k}] (joint {k + 1}) must be <= 1, got {value!r}")
    _check_one_can_fail(p, [1.0 - v for v in p], joints, field)
    return (p[0], p[1], p[2])


def _check_one_can_fail(
    p: Sequence[float], q: Sequence[float], joints: tuple[int, ...], field: str
) -> None:
    if all(p[j - 1] == 0.0 for j in joints):
        raise ValueError(
            f"{field} must be positive for at least one joint of the failure set "
            f"{joints}, got {tuple(p)}"
        )
    certain = [j for j in joints if q[j - 1] == 0.0]
    if len(certain) > 1:
        names = " and ".join(map(str, certain))
        raise ValueError(
            f"{field}: joints {names} both fail with probability 1, so exactly one "
            f"joint failing is impossible; got {tuple(p)}"
        )


def probability_from_rates(
    failure_rates: Sequence[float], mission_time: float
) -> tuple[float, float, float]:
    """Failure probabilities ``p_i = 1 - exp(-rate_i * mission_time)`` (constant rates).

    Parameters
    ----------
    failure_rates : sequence of 3 floats
        Failure rate of each joint, ``>= 0``, per unit of ``mission_time``.
    mission_time : float
        Mission length, positive, in the time unit of the rates.

    Returns
    -------
    tuple of 3 floats

    Examples
    --------
    >>> [round(p, 6) for p in probability_from_rates([1e-3, 0, 2e-3], mission_time=100)]
    [0.095163, 0.0, 0.181269]
    >>> probability_from_rates([1e-3, 0, 2e-3], mission_time=0)
    Traceback (most recent call last):
    ...
    ValueError: mission_time must be a positive finite number, got 0.0
    """
    rates = _per_joint(failure_rates, "failure_rates")
    t = _mission_time(mission_time)
    p = [float(-math.expm1(-r * t)) for r in rates]
    return (p[0], p[1], p[2])


def _mission_time(mission_time: object) -> float:
    if isinstance(mission_time, bool) or not isinstance(
        mission_time, (int, float, np.integer, np.floating)
    ):
        raise TypeError(f"mission_time must be a number, got {mission_time!r}")
    t = float(mission_time)
    if not (math.isfinite(t) and t > 0.0):
        raise ValueError(f"mission_time must be a positive finite number, got {t!r}")
    return t


def failure_weights(
    failures: Iterable[int],
    failure_probability: Sequence[float] | None = None,
    *,
    failure_rates: Sequence[float] | None = None,
    mission_time: float | None = None,
) -> tuple[float, float, float]:
    """Probability ``w_i`` that the failed joint is ``i``, given that exactly one joint of F fails.

    Give either ``failure_probability`` (``p_i`` per joint) or
    ``failure_rates`` with ``mission_time`` (then ``p_i = 1 - exp(-rate_i t)``).
    Joints fail independently; joints outside ``failures`` never do. Then

        w_i = p_i prod_{j in F, j != i} (1 - p_j) / sum_{k in F} p_k prod_{j in F, j != k} (1 - p_j)

    for ``i`` in ``F`` and ``w_i = 0`` otherwise. This is the one check of
    failure probabilities that the survival map, the CLI and the optimiser share.

    Parameters
    ----------
    failures : iterable of int
        The failure set ``F`` (non-empty).
    failure_probability : sequence of 3 floats, optional
        ``p_i`` in ``[0, 1]``, one per joint.
    failure_rates : sequence of 3 floats, optional
        Failure rates ``>= 0``, one per joint.
    mission_time : float, optional
        Positive; required with ``failure_rates``.

    Returns
    -------
    tuple of 3 floats
        ``(w_1, w_2, w_3)``, summing to 1.

    Raises
    ------
    ValueError
        Bad values (see :func:`check_failure_probability`), or not exactly one
        of ``failure_probability`` and ``failure_rates``.

    Examples
    --------
    >>> failure_weights((1, 2, 3), [0.5, 0.5, 0.0])
    (0.5, 0.5, 0.0)
    >>> failure_weights((2, 3), [0.9, 0.0, 0.0])  # joint 1 is not in F
    Traceback (most recent call last):
    ...
    ValueError: failure_probability must be positive for at least one joint of the failure set (2, 3), got (0.9, 0.0, 0.0)
    """  # noqa: E501
    joints = _check_failures(failures)
    if (failure_probability is None) == (failure_rates is None):
        raise ValueError(
            "give exactly one of failure_probability (p_i per joint) or failure_rates "
            f"(with mission_time), got failure_probability={failure_probability!r}, "
            f"failure_rates={failure_rates!r}"
        )
    if failure_probability is not None:
        if mission_time is not None:
            raise ValueError(
                f"mission_time goes with failure_rates, not with failure_probability; "
                f"got mission_time={mission_time!r}"
            )
        p = check_failure_probability(failure_probability, joints)
        q = [1.0 - v for v in p]
    else:
        if mission_time is None:
            raise ValueError("failure_rates need a mission_time (p_i = 1 - exp(-rate_i t))")
        rates = _per_joint(failure_rates, "failure_rates")
        t = _mission_time(mission_time)
        p = probability_from_rates(rates, t)
        q = [math.exp(-r * t) for r in rates]  # 1 - p_i without cancellation
        _check_one_can_fail(p, q, joints, "failure_rates")
    certain = [j for j in joints if q[j - 1] == 0.0]
    w = [0.0, 0.0, 0.0]
    if certain:
        w[certain[0] - 1] = 1.0
        return (w[0], w[1], w[2])
    # Dividing numerator and denominator by prod_{j in F} (1 - p_j) leaves the odds.
    odds = {j: p[j - 1] / q[j - 1] for j in joints}
    total = sum(odds.values())
    for j, value in odds.items():
        w[j - 1] = value / total
    return (w[0], w[1], w[2])
