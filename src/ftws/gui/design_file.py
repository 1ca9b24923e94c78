"""Reading a saved design file (JSON) back into a :class:`~ftws.Design`, within the GUI's ranges.

Writing is :meth:`ftws.Design.to_dict` / :meth:`ftws.Design.to_json`. The
reader is the core's :meth:`ftws.Design.from_dict` (the file's structure,
checked by :mod:`ftws.validation`, naming the field at fault) followed by the
GUI's own range checks (:func:`~ftws.gui.design.check_design`: the values must
fit the GUI's controls). It also accepts the ``"robot"`` entry of
:meth:`ftws.Workspace.summary`, which has no ``format`` key.
"""

from __future__ import annotations

from ..robot import Design
from .design import check_design

__all__ = ["design_from_dict", "design_from_json"]


def design_from_dict(data: object) -> Design:
    """Read a design from plain data, checking its structure and the GUI's ranges.

    Accepts the dict written by :meth:`ftws.Design.to_dict` and also the
    ``"robot"`` entry of :meth:`ftws.Workspace.summary` (no ``format`` key).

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
    ValueError: links must have 3 entries (one per joint), got 2: [1, 2]
    >>> design_from_dict({"links": [1, 9, 1], "artificial": [[-1, 1]] * 3})
    Traceback (most recent call last):
    ...
    ValueError: links[1] (l2) must lie in [0.1, 5], got 9.0
    """
    return check_design(Design.from_dict(data))


def design_from_json(text: str | bytes) -> Design:
    """Parse a saved design file (see :func:`design_from_dict`).

    Examples
    --------
    >>> design_from_json("[1, 2")
    Traceback (most recent call last):
    ...
    ValueError: design file is not valid JSON: Expecting ',' delimiter at line 1 column 6
    """
    return check_design(Design.from_json(text))
