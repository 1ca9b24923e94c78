"""ftws.validation: every check returns the cleaned value and names the field when it raises."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ftws import validation as check
from ftws.angles import JointLimits


def test_checks_return_cleaned_values() -> None:
    assert check.number(np.int64(3), "x") == 3.0 and isinstance(check.number(1, "x"), float)
    assert check.positive(2, "x", upper=3) == 2.0
    assert check.integer(np.int32(5), "n", least=5) == 5
    assert check.entries((1, 2, 3), "links") == [1, 2, 3]
    assert check.pair(np.array([1, 2]), "p") == (1.0, 2.0)
    assert check.range_deg((0, 360), "a") == (0.0, 360.0)
    assert check.link_lengths(np.array([1, 2, 1])) == (1.0, 2.0, 1.0)
    assert check.joint(np.int64(2)) == 2
    assert check.failure_set(frozenset({2, 3})) == (2, 3)
    assert check.failure_set(iter([3, 1])) == (1, 3)
    assert check.vector((1, 2), "point", 2).tolist() == [1.0, 2.0]
    assert check.configuration([0, 1, 2]).shape == (3,)
    rows = check.configuration_rows([[0, 1, 2]], "q")
    assert rows.shape == (1, 3) and not rows.flags.writeable
    assert check.points([[0, 1], [2, 3]]).shape == (2, 2)
    limits = check.joint_limits([JointLimits(0.0, 1.0), (1, 2), None])
    assert limits[0] == JointLimits(0.0, 1.0) and limits[2].is_full
    phys = check.physical_limits([None, (-1.0, 1.0), (0.0, 2 * math.pi)])
    assert phys == (None, JointLimits(-1.0, 1.0), None)  # a full circle is a free joint
    assert check.physical_limits(None) == (None, None, None)


@pytest.mark.parametrize(
    ("call", "error", "match"),
    [
        (lambda: check.number(True, "x"), TypeError, "x must be a number, got True"),
        (lambda: check.number("1", "x"), TypeError, "x must be a number, got '1'"),
        (lambda: check.number("1", "x", error=ValueError), ValueError, "x must be a number"),
        (lambda: check.number(math.inf, "x"), ValueError, "x must be a finite number, got inf"),
        (lambda: check.positive(-1, "x"), ValueError, r"x must be positive, got -1.0"),
        (lambda: check.positive(4, "x", upper=3), ValueError, "x must be positive and below 3"),
        (lambda: check.integer(1.0, "n"), TypeError, "n must be an integer, got 1.0"),
        (lambda: check.integer(1, "n", least=2), ValueError, "n must be >= 2, got 1"),
        (lambda: check.entries("abc", "links"), ValueError, "links must be a sequence of 3"),
        (lambda: check.entries([1], "links"), ValueError, r"links must have 3 entries"),
        (lambda: check.pair(5, "p", unit="degrees"), ValueError, r"p must be a pair \(lo, hi\) in"),
        (lambda: check.pair((1, "a"), "p"), TypeError, "p hi must be a number"),
        (lambda: check.pair((2, 1), "p"), ValueError, "p: lo must be <= hi, got lo=2.0, hi=1.0"),
        (lambda: check.range_deg((0, 361), "a"), ValueError, "a: a joint range spans at most 360"),
        (lambda: check.link_lengths("abc"), TypeError, "links must be a sequence of 3 numbers"),
        (lambda: check.link_lengths(5), TypeError, "links must be a sequence of 3 numbers"),
        (lambda: check.link_lengths((1, -1, 1)), ValueError, r"links\[1\] \(l2\) must be positive"),
        (lambda: check.link_lengths((1, "a", 1)), TypeError, r"links\[1\] \(l2\) must be a number"),
        (lambda: check.joint(4), ValueError, "joint must be 1, 2 or 3, got 4"),
        (lambda: check.joint(True, "bounds"), ValueError, "bounds must be 1, 2 or 3, got True"),
        (lambda: check.failure_set(3), ValueError, "failures must be a collection of joints"),
        (lambda: check.failure_set("12"), ValueError, "failures: unknown joint '1'"),
        (lambda: check.failure_set([0]), ValueError, "failures: unknown joint 0; valid joints"),
        (lambda: check.vector("ab", "v", 2), TypeError, "v must be an array of 2 numbers"),
        (lambda: check.vector([[1, 2]], "v", 2), ValueError, r"v must have shape \(2,\)"),
        (lambda: check.vector([1, object()], "v", 2), TypeError, "v must be an array of 2"),
        (
            lambda: check.vector([1, math.nan], "v", 2),
            ValueError,
            r"v must be finite, got \[1.0, nan\]",
        ),
        (lambda: check.configuration_rows(np.zeros((2, 2)), "q"), ValueError, r"q must have shape"),
        (lambda: check.configuration_rows([[0, math.nan, 0]], "q"), ValueError, "q must be finite"),
        (lambda: check.points([1, 2, 3]), ValueError, r"points must have shape \(N, 2\)"),
        (lambda: check.points([[1, math.nan]]), ValueError, "points must be finite"),
        (lambda: check.points([[1, object()]]), TypeError, r"points must be an array of shape"),
        (
            lambda: check.joint_limits("abc"),
            ValueError,
            "limits must be a sequence of 3 JointLimits",
        ),
        (
            lambda: check.joint_limits([(1,), None, None]),
            ValueError,
            r"limits\[0\] \(joint 1\) must be",
        ),
        (lambda: check.joint_limits([(1, 0), None, None]), ValueError, "lower must be <= upper"),
        (lambda: check.physical_limits([None]), ValueError, "physical must be None or a sequence"),
        (lambda: check.physical_limits([(1,), None, None]), ValueError, r"must be None or a pair"),
        (lambda: check.physical_limits([(1, 0), None, None]), ValueError, "lo must be <= hi"),
        (lambda: check.physical_limits([(0, 7), None, None]), ValueError, "at most 2 pi radians"),
        (lambda: check.check_region_name("W9"), ValueError, "region name must be one of W0"),
    ],
)
def test_every_check_names_the_field(call, error, match) -> None:
    with pytest.raises(error, match=match):
        call()
