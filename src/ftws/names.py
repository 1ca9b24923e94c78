"""Region names and joint numbers: the one source every module reads them from.

Joints are numbered from 1 at the base, as in the paper. ``W0`` is the
pre-failure workspace, ``W1``-``W3`` the post-failure workspaces (``Wi``:
joint ``i`` has locked) and ``WF`` the failure-tolerant workspace. Nothing
else in the package parses a region name or spells the joint list.
"""

from __future__ import annotations

__all__ = [
    "FAILURE_TOLERANT",
    "JOINTS",
    "N_JOINTS",
    "POST_FAILURE",
    "PRE_FAILURE",
    "REGION_NAMES",
    "check_region_name",
    "locked_joint",
    "post_failure_region",
]

#: The joints of a planar 3R arm, from the base out.
JOINTS: tuple[int, ...] = (1, 2, 3)
#: Their number.
N_JOINTS = len(JOINTS)
#: The pre-failure workspace ``W0 = f(C_A)``.
PRE_FAILURE = "W0"
#: The failure-tolerant workspace ``WF``.
FAILURE_TOLERANT = "WF"
#: The post-failure workspaces, one per joint: ``POST_FAILURE[i - 1]`` is ``Wi``.
POST_FAILURE: tuple[str, ...] = tuple(f"W{joint}" for joint in JOINTS)
#: Every region ftws computes, in display order.
REGION_NAMES: tuple[str, ...] = (PRE_FAILURE, *POST_FAILURE, FAILURE_TOLERANT)

_JOINT_OF_REGION = dict(zip(POST_FAILURE, JOINTS))


def check_region_name(name: object) -> str:
    """Return ``name`` if it is a region name, else raise ``ValueError`` listing the valid ones.

    Examples
    --------
    >>> check_region_name("WF")
    'WF'
    >>> check_region_name("W4")
    Traceback (most recent call last):
    ...
    ValueError: region name must be one of W0, W1, W2, W3, WF, got 'W4'
    """
    if not isinstance(name, str) or name not in REGION_NAMES:
        raise ValueError(f"region name must be one of {', '.join(REGION_NAMES)}, got {name!r}")
    return name


def post_failure_region(joint: int) -> str:
    """The name of the region that survives the failure of ``joint``: ``Wi``.

    Examples
    --------
    >>> post_failure_region(2)
    'W2'
    >>> post_failure_region(4)
    Traceback (most recent call last):
    ...
    ValueError: joint must be one of 1, 2, 3, got 4
    """
    if isinstance(joint, bool) or joint not in JOINTS:
        raise ValueError(f"joint must be one of {', '.join(map(str, JOINTS))}, got {joint!r}")
    return POST_FAILURE[int(joint) - 1]


def locked_joint(region: str) -> int:
    """The joint whose failure a post-failure region ``Wi`` is about: ``i``.

    Examples
    --------
    >>> locked_joint("W3")
    3
    >>> locked_joint("WF")
    Traceback (most recent call last):
    ...
    ValueError: a post-failure region is one of W1, W2, W3, got 'WF'
    """
    joint = _JOINT_OF_REGION.get(region)
    if joint is None:
        raise ValueError(
            f"a post-failure region is one of {', '.join(POST_FAILURE)}, got {region!r}"
        )
    return joint
