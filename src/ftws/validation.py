"""The checks every public entry point runs on its input, in one place (STYLE.md section 6).

Each check takes the value and the name of its field, returns the cleaned
value (floats, tuples, read-only-free numpy arrays) and raises an error whose
message names the field, the rule and the value received:

* ``ValueError`` for a bad value (NaN, a negative length, ``lo > hi``, a
  wrong number of entries, an unknown joint);
* ``TypeError`` for the wrong kind of argument (a string where a number
  goes). Readers of files, where a wrong kind is a bad value too, pass
  ``error=ValueError``.

Angles are in degrees only where a name says so (:func:`range_deg`, used
at the user-facing edges); everything else is unit-free or radians.

>>> number("a", "links[0] (l1)")
Traceback (most recent call last):
...
TypeError: links[0] (l1) must be a number, got 'a'
>>> number("a", "links[0]", error=ValueError)
Traceback (most recent call last):
...
ValueError: links[0] must be a number, got 'a'
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Collection, Iterable, Sequence
from typing import cast

import numpy as np
import numpy.typing as npt

from .angles import JointLimits
from .names import JOINTS, N_JOINTS, check_region_name
from .tolerances import ANGLE_TOL, FULL_CIRCLE_SLACK_DEG, TWO_PI

__all__ = [
    "check_region_name",
    "configuration",
    "configuration_rows",
    "entries",
    "failure_set",
    "integer",
    "joint",
    "joint_limits",
    "link_lengths",
    "number",
    "pair",
    "physical_limits",
    "points",
    "positive",
    "range_deg",
    "vector",
]

Array = npt.NDArray[np.float64]
Pair = tuple[float, float]

_JOINT_LIST = ", ".join(map(str, JOINTS[:-1])) + f" or {JOINTS[-1]}"


def _is_number(value: object) -> bool:
    if isinstance(value, bool | np.bool_):
        return False
    if isinstance(value, numbers.Real):
        return True
    return isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf"


def number(value: object, field: str, *, error: type[Exception] = TypeError) -> float:
    """Return ``value`` as a finite float.

    Raises ``error`` (``TypeError`` by default) for anything that is not a
    real number (booleans and strings included), ``ValueError`` for NaN or
    infinity.

    Examples
    --------
    >>> number(np.float32(1.5), "step")
    1.5
    >>> number(float("nan"), "step")
    Traceback (most recent call last):
    ...
    ValueError: step must be a finite number, got nan
    """
    if not _is_number(value):
        raise error(f"{field} must be a number, got {value!r}")
    out = float(value)  # type: ignore[arg-type]  # a real number, checked above
    if not math.isfinite(out):
        raise ValueError(f"{field} must be a finite number, got {out!r}")
    return out


def positive(
    value: object, field: str, *, upper: float = math.inf, error: type[Exception] = TypeError
) -> float:
    """Return ``value`` as a float in ``(0, upper)``.

    Examples
    --------
    >>> positive(0.0, "max_step", upper=math.pi)
    Traceback (most recent call last):
    ...
    ValueError: max_step must be positive and below 3.14159, got 0.0
    """
    out = number(value, field, error=error)
    if math.isinf(upper):
        if not out > 0.0:
            raise ValueError(f"{field} must be positive, got {out!r}")
    elif not 0.0 < out < upper:
        raise ValueError(f"{field} must be positive and below {upper:g}, got {out!r}")
    return out


def integer(value: object, field: str, *, least: int | None = None) -> int:
    """Return ``value`` as an int (``TypeError`` for other kinds), at least ``least``.

    Examples
    --------
    >>> integer(np.int64(3), "samples", least=2)
    3
    >>> integer(1, "steps", least=2)
    Traceback (most recent call last):
    ...
    ValueError: steps must be >= 2, got 1
    """
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise TypeError(f"{field} must be an integer, got {value!r}")
    out = int(value)
    if least is not None and out < least:
        raise ValueError(f"{field} must be >= {least}, got {out!r}")
    return out


def entries(values: object, field: str, length: int = N_JOINTS) -> list[object]:
    """Return ``values`` as a list of ``length`` entries (one per joint by default).

    Examples
    --------
    >>> entries([1, 2], "links")
    Traceback (most recent call last):
    ...
    ValueError: links must have 3 entries (one per joint), got 2: [1, 2]
    """
    if isinstance(values, str | bytes) or not hasattr(values, "__len__"):
        raise ValueError(f"{field} must be a sequence of {length} entries, got {values!r}")
    items = list(values)  # type: ignore[call-overload]  # sized, checked above
    if len(items) != length:
        per = " (one per joint)" if length == N_JOINTS else ""
        raise ValueError(f"{field} must have {length} entries{per}, got {len(items)}: {values!r}")
    return items


def pair(value: object, field: str, *, unit: str = "", error: type[Exception] = TypeError) -> Pair:
    """Return ``(lo, hi)`` as two finite floats with ``lo <= hi``.

    ``unit`` (``"degrees"``, ``"radians"``) only words the message.

    Examples
    --------
    >>> pair((1, 2), "fixed[1]")
    (1.0, 2.0)
    >>> pair((2, 1), "artificial[0] (joint 1)")
    Traceback (most recent call last):
    ...
    ValueError: artificial[0] (joint 1): lo must be <= hi, got lo=2.0, hi=1.0
    """
    if (
        isinstance(value, str | bytes)
        or not isinstance(value, Sequence | np.ndarray)
        or len(value) != 2
    ):
        where = f" in {unit}" if unit else ""
        raise ValueError(f"{field} must be a pair (lo, hi){where}, got {value!r}")
    lo = number(value[0], f"{field} lo", error=error)
    hi = number(value[1], f"{field} hi", error=error)
    if lo > hi:
        raise ValueError(f"{field}: lo must be <= hi, got lo={lo!r}, hi={hi!r}")
    return lo, hi


def range_deg(value: object, field: str, *, error: type[Exception] = TypeError) -> Pair:
    """A joint range ``(lo, hi)`` in degrees: a :func:`pair` spanning at most 360 degrees.

    Examples
    --------
    >>> range_deg((-200, 200), "artificial[2] (joint 3)")
    Traceback (most recent call last):
    ...
    ValueError: artificial[2] (joint 3): a joint range spans at most 360 degrees, got lo=-200.0, hi=200.0 (span 400.0)
    """  # noqa: E501
    lo, hi = pair(value, field, unit="degrees", error=error)
    if hi - lo > 360.0 + FULL_CIRCLE_SLACK_DEG:
        raise ValueError(
            f"{field}: a joint range spans at most 360 degrees, got lo={lo!r}, hi={hi!r} "
            f"(span {hi - lo!r})"
        )
    return lo, hi


def link_lengths(values: object, field: str = "links") -> tuple[float, float, float]:
    """Three positive, finite link lengths.

    Examples
    --------
    >>> link_lengths([1, 0, 1])
    Traceback (most recent call last):
    ...
    ValueError: links[1] (l2) must be positive, got 0.0
    """
    if isinstance(values, str | bytes) or not hasattr(values, "__len__"):
        raise TypeError(f"{field} must be a sequence of {N_JOINTS} numbers, got {values!r}")
    items = entries(values, field)
    out = []
    for k, value in enumerate(items):
        name = f"{field}[{k}] (l{k + 1})"
        length = number(value, name)
        if length <= 0.0:
            raise ValueError(f"{name} must be positive, got {length!r}")
        out.append(length)
    return out[0], out[1], out[2]


def joint(value: object, field: str = "joint") -> int:
    """A joint number, 1-based.

    Examples
    --------
    >>> joint(True)
    Traceback (most recent call last):
    ...
    ValueError: joint must be 1, 2 or 3, got True
    """
    if isinstance(value, bool) or value not in JOINTS:
        raise ValueError(f"{field} must be {_JOINT_LIST}, got {value!r}")
    return int(value)  # one of JOINTS, checked above


def failure_set(values: object, field: str = "failures") -> tuple[int, ...]:
    """A failure set: any collection of joints, returned sorted without repeats.

    Examples
    --------
    >>> failure_set({3, 1})
    (1, 3)
    >>> failure_set([1, 4])
    Traceback (most recent call last):
    ...
    ValueError: failures: unknown joint 4; valid joints are 1, 2, 3
    """
    items: Iterable[object]
    if isinstance(values, Collection) and not isinstance(values, str | bytes):
        items = values
    else:
        try:
            items = list(cast("Iterable[object]", values))  # any iterable will do
        except TypeError:
            raise ValueError(
                f"{field} must be a collection of joints from {JOINTS}, got {values!r}"
            ) from None
    out = set()
    for item in items:
        if isinstance(item, bool) or item not in JOINTS:
            valid = ", ".join(map(str, JOINTS))
            raise ValueError(f"{field}: unknown joint {item!r}; valid joints are {valid}")
        out.add(int(cast("int", item)))
    return tuple(sorted(out))


def vector(value: object, field: str, size: int) -> Array:
    """A finite float array of shape ``(size,)`` (a copy).

    Examples
    --------
    >>> vector([0.0, float("nan")], "point", 2)
    Traceback (most recent call last):
    ...
    ValueError: point must be finite, got [0.0, nan]
    """
    if isinstance(value, str | bytes):
        raise TypeError(f"{field} must be an array of {size} numbers, got {value!r}")
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{field} must be an array of {size} numbers, got {value!r}") from None
    if arr.shape != (size,):
        raise ValueError(f"{field} must have shape ({size},), got shape {arr.shape}: {value!r}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{field} must be finite, got {arr.tolist()!r}")
    return arr


def configuration(value: object, field: str = "q") -> Array:
    """A configuration: :func:`vector` of one angle (radians) per joint."""
    return vector(value, field, N_JOINTS)


def configuration_rows(value: object, field: str) -> Array:
    """A read-only float array of ``N >= 1`` finite configurations, shape ``(N, n_joints)``.

    Examples
    --------
    >>> configuration_rows(np.zeros((0, 3)), "SelfMotionManifold.q")
    Traceback (most recent call last):
    ...
    ValueError: SelfMotionManifold.q must have shape (N, 3) with N >= 1, got shape (0, 3)
    """
    q = np.array(value, dtype=float)
    if q.ndim != 2 or q.shape[1] != N_JOINTS or q.shape[0] < 1:
        raise ValueError(
            f"{field} must have shape (N, {N_JOINTS}) with N >= 1, got shape {q.shape}"
        )
    if not np.all(np.isfinite(q)):
        raise ValueError(f"{field} must be finite, got non-finite values")
    q.flags.writeable = False
    return q


def points(value: object, field: str = "points") -> Array:
    """Finite points, returned as a float array of shape ``(N, 2)``.

    Examples
    --------
    >>> points([1.0, 2.0]).shape
    (1, 2)
    >>> points([[0.0, np.inf]])
    Traceback (most recent call last):
    ...
    ValueError: points must be finite, got [[0.0, inf]]
    """
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{field} must be an array of shape (N, 2), got {value!r}") from None
    if arr.ndim == 1 and arr.shape == (2,):
        arr = arr[None]
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"{field} must have shape (N, 2), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{field} must be finite, got {arr.tolist()!r}")
    return arr


def _limit_pair(entry: object, field: str, what: str) -> Pair:
    if isinstance(entry, JointLimits):
        return entry.lower, entry.upper
    if isinstance(entry, str | bytes) or not isinstance(entry, Sequence) or len(entry) != 2:
        raise ValueError(f"{field} must be {what}, got {entry!r}")
    return entry[0], entry[1]


def joint_limits(values: object, field: str = "limits") -> tuple[JointLimits, ...]:
    """One :class:`JointLimits` (radians) per joint from JointLimits, pairs or None (full circle).

    Examples
    --------
    >>> joint_limits([(-1, 1), None, (0, 0)])[1].is_full
    True
    >>> joint_limits([(1, -1), None, None])
    Traceback (most recent call last):
    ...
    ValueError: limits[0] (joint 1): lower must be <= upper, got lower=1.0, upper=-1.0
    """
    if isinstance(values, str | bytes) or not isinstance(values, Sequence):
        raise ValueError(f"{field} must be a sequence of {N_JOINTS} JointLimits, got {values!r}")
    items = entries(values, field)
    out = []
    for k, entry in enumerate(items):
        name = f"{field}[{k}] (joint {k + 1})"
        if entry is None:
            out.append(JointLimits.full())
            continue
        lo_raw, hi_raw = _limit_pair(entry, name, "JointLimits, a pair (lo, hi) or None")
        lo = number(lo_raw, f"{name} lower")
        hi = number(hi_raw, f"{name} upper")
        if lo > hi:
            raise ValueError(f"{name}: lower must be <= upper, got lower={lo!r}, upper={hi!r}")
        out.append(JointLimits(lo, hi))
    return tuple(out)


def physical_limits(values: object, field: str = "physical") -> tuple[JointLimits | None, ...]:
    """Physical limits in radians: None (no limits), or per joint None or a pair / JointLimits.

    A range may span at most ``2 pi``; a full circle comes back as None (a free joint).

    Examples
    --------
    >>> physical_limits([None, (0.0, 7.0), None])
    Traceback (most recent call last):
    ...
    ValueError: physical[1] (joint 2): a joint range spans at most 2 pi radians, got lo=0.0, hi=7.0 (span 7.0)
    """  # noqa: E501
    if values is None:
        return (None,) * N_JOINTS
    seq = values if isinstance(values, Sequence | np.ndarray) else None
    if seq is None or isinstance(seq, str | bytes) or len(seq) != N_JOINTS:
        raise ValueError(
            f"{field} must be None or a sequence of {N_JOINTS} entries (None or a pair (lo, hi) "
            f"in radians), got {values!r}"
        )
    out: list[JointLimits | None] = []
    for k, entry in enumerate(seq):
        name = f"{field}[{k}] (joint {k + 1})"
        if entry is None:
            out.append(None)
            continue
        lo_raw, hi_raw = _limit_pair(entry, name, "None or a pair (lo, hi) in radians")
        lo = number(lo_raw, f"{name} lo")
        hi = number(hi_raw, f"{name} hi")
        if lo > hi:
            raise ValueError(f"{name}: lo must be <= hi, got lo={lo!r}, hi={hi!r}")
        if hi - lo > TWO_PI + ANGLE_TOL:
            raise ValueError(
                f"{name}: a joint range spans at most 2 pi radians, got lo={lo!r}, hi={hi!r} "
                f"(span {hi - lo!r})"
            )
        lim = JointLimits(lo, hi)
        out.append(None if lim.is_full else lim)
    return tuple(out)
