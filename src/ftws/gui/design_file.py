"""Reading a saved design file (JSON) back into a :class:`~ftws.gui.design.Design`.

Writing is :meth:`Design.to_dict` / :meth:`Design.to_json`. The reader checks
the file's structure (naming the field at fault) and then the GUI's ranges
(:func:`~ftws.gui.design.check_design`). It also accepts the ``"robot"`` entry
of :meth:`ftws.Workspace.summary`, which has no ``format`` key.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping

from ..names import JOINTS, N_JOINTS
from .constants import DESIGN_FORMAT, DESIGN_VERSION
from .design import Design, Pair, check_design

__all__ = ["design_from_dict", "design_from_json"]

_JOINT_LIST = ", ".join(map(str, JOINTS))


def _number(value: object, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{name} must be a number, got {value!r}")
    out = float(value)
    if not math.isfinite(out):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return out


def _pair(value: object, name: str) -> Pair:
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise ValueError(f"{name} must be a pair [lo, hi] in degrees, got {value!r}")
    return (_number(value[0], f"{name}[0]"), _number(value[1], f"{name}[1]"))


def _joint_list(data: Mapping[str, object], key: str) -> list[object]:
    value = data[key]
    if not isinstance(value, (list, tuple)) or len(value) != N_JOINTS:
        raise ValueError(f"{key} must be a list of {N_JOINTS} entries, got {value!r}")
    return list(value)


def design_from_dict(data: object) -> Design:
    """Read a design from plain data, checking its structure and the GUI's ranges.

    Accepts the dict written by :meth:`Design.to_dict` and also the ``"robot"``
    entry of :meth:`ftws.Workspace.summary` (no ``format`` key).

    Raises
    ------
    ValueError
        Naming the field, for a missing key, a wrong type or a value outside
        the ranges of the GUI's controls.

    Examples
    --------
    >>> design_from_dict({"links": [1, 2, 1], "artificial": [[-1, 1]] * 3}).failures
    (1, 2, 3)
    >>> design_from_dict({"links": [1, 2], "artificial": [[-1, 1]] * 3})
    Traceback (most recent call last):
    ...
    ValueError: links must be a list of 3 entries, got [1, 2]
    """
    if not isinstance(data, Mapping):
        raise ValueError(f"a design must be a JSON object, got {type(data).__name__}")
    fmt = data.get("format", DESIGN_FORMAT)
    if fmt != DESIGN_FORMAT:
        raise ValueError(f"format must be {DESIGN_FORMAT!r}, got {fmt!r}")
    version = data.get("version", DESIGN_VERSION)
    if version != DESIGN_VERSION:
        raise ValueError(f"version must be {DESIGN_VERSION}, got {version!r}")
    for key in ("links", "artificial"):
        if key not in data:
            raise ValueError(f"design is missing the key {key!r}")
    links = [_number(v, f"links[{k}]") for k, v in enumerate(_joint_list(data, "links"))]
    artificial = [
        _pair(v, f"artificial[{k}]") for k, v in enumerate(_joint_list(data, "artificial"))
    ]
    physical: list[Pair | None] = [None] * N_JOINTS
    if data.get("physical") is not None:
        physical = [
            None if v is None else _pair(v, f"physical[{k}]")
            for k, v in enumerate(_joint_list(data, "physical"))
        ]
    failures_raw = data.get("failures", list(JOINTS))
    if not isinstance(failures_raw, (list, tuple)):
        raise ValueError(f"failures must be a list of joints ({_JOINT_LIST}), got {failures_raw!r}")
    for joint in failures_raw:
        if isinstance(joint, bool) or joint not in JOINTS:
            raise ValueError(f"failures: unknown joint {joint!r}; valid joints are {_JOINT_LIST}")
    design = Design.from_values(links, artificial, physical, failures_raw)
    check_design(design)
    return design


def design_from_json(text: str | bytes) -> Design:
    """Parse a saved design file (see :func:`design_from_dict`).

    Examples
    --------
    >>> design_from_json("[1, 2")
    Traceback (most recent call last):
    ...
    ValueError: design file is not valid JSON: Expecting ',' delimiter at line 1 column 6
    """
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        raise ValueError(
            f"design file is not valid JSON: {err.msg} at line {err.lineno} column {err.colno}"
        ) from None
    return design_from_dict(data)
