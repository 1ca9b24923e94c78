"""Tests of ftws.design: optimising artificial limits (and links) for the largest WF, and sweeps."""

from __future__ import annotations

import importlib.util
import itertools
import math
from pathlib import Path

import numpy as np
import pytest

import ftws
from ftws.design import (
    MIN_LINK_FRACTION,
    OptimizeResult,
    SweepRow,
    optimize,
    sweep,
    sweep_figure,
    sweep_values,
)
from ftws.robot import JointLimits

EQUAL = (1.0, 1.0, 1.0)
PAPER_LINKS = (1.0, 2.0, 1.0)
PAPER_ARTIFICIAL = [(-11.0, 11.0), (-100.0, 100.0), (-150.0, 150.0)]
# Cheap search settings for tests of options rather than of the optimum.
QUICK = dict(maxiter=2, popsize=3, polish_evals=10)
EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "04_optimize_equal_links.py"


@pytest.fixture(scope="module")
def equal_optimum() -> OptimizeResult:
    """The L = [1, 1, 1] optimum with the default settings (about 12 s)."""
    return optimize(EQUAL, seed=0)


def _wf(links, artificial, physical=None, failures=(1, 2, 3)) -> tuple[float, int]:
    ws = ftws.compute(links, artificial, physical, failures)
    return ws.area("WF"), ws.components("WF")


def _inside(limits: tuple[float, float], box: tuple[float, float]) -> bool:
    inner = JointLimits(math.radians(limits[0]), math.radians(limits[1]))
    outer = JointLimits(math.radians(box[0]), math.radians(box[1]))
    return outer.contains_interval(inner)


# -- the equal-link optimum ---------------------------------------------------------
def test_equal_links_optimum_is_consistent(equal_optimum: OptimizeResult) -> None:
    r = equal_optimum
    assert r.success and not r.stopped and r.engine_messages == ()
    assert r.links == EQUAL
    # Symmetric search: every joint is (-a, a) with 0 <= a <= 180.
    for lo, hi in r.artificial:
        assert lo == -hi and 0.0 <= hi <= 180.0
    # The reported area is exactly what ftws.compute gives for the reported design.
    assert (r.area, r.components) == _wf(r.links, r.artificial)
    # connected=True (the default): WF is in one piece.
    assert r.components == 1
    # History: one entry per evaluation, non-decreasing, ending at the result.
    assert len(r.history) == r.evaluations
    assert all(b >= a for a, b in zip(r.history, r.history[1:]))
    assert r.history[-1] == r.area
    # Regression values measured with seed 0 (this PR): the optimum found by six
    # seeds lies at a1 = 18.1-18.4, a2 = a3 = 110.9-111.9 deg, area 3.56193-3.56213.
    # The ranges are those of the seeds, so they do not pin one floating-point path.
    a1, a2, a3 = (hi for _, hi in r.artificial)
    assert 17.5 < a1 < 19.0
    assert 110.0 < a2 < 112.5 and 110.0 < a3 < 112.5
    assert abs(a2 - a3) < 0.1  # the optimum lies on the ridge a2 = a3
    assert 3.5619 < r.area < 3.5622


def test_same_seed_same_result(equal_optimum: OptimizeResult) -> None:
    again = optimize(EQUAL, seed=0)
    # Deterministic search and engine: identical floats, not merely close ones.
    assert again.artificial == equal_optimum.artificial
    assert again.area == equal_optimum.area
    assert again.history == equal_optimum.history


def test_brute_force_grid_finds_nothing_better(equal_optimum: OptimizeResult) -> None:
    """A grid of symmetric limits within +-4 deg of the optimum, single-piece WF only."""
    best = [hi for _, hi in equal_optimum.artificial]
    offsets = (-4.0, -2.0, -1.0, 0.0, 1.0, 2.0, 4.0)
    found = 0.0
    for d in itertools.product(offsets, repeat=3):
        a = [min(max(b + o, 0.0), 180.0) for b, o in zip(best, d)]
        area, pieces = _wf(EQUAL, [(-x, x) for x in a])
        if pieces == 1:
            found = max(found, area)
    # Tolerance 1e-4 relative: six seeds end within 6e-5 (relative) of each other, so
    # the polish may stop that far below the true maximum; a grid point beating the
    # result by more would mean the search missed the optimum, not rounding.
    assert found <= equal_optimum.area * (1.0 + 1e-4)


# -- options ----------------------------------------------------------------------------
def test_fixed_joints_are_not_moved() -> None:
    r = optimize(EQUAL, fixed={2: (-30, 60)}, seed=1, **QUICK)
    assert r.artificial[1] == (-30.0, 60.0)
    assert r.artificial[0][0] == -r.artificial[0][1]
    assert (r.area, r.components) == _wf(EQUAL, r.artificial)


def test_all_joints_fixed_evaluates_once() -> None:
    r = optimize(PAPER_LINKS, fixed=dict(zip((1, 2, 3), PAPER_ARTIFICIAL)))
    assert r.evaluations == 1 and r.artificial == tuple(PAPER_ARTIFICIAL)
    assert r.area == _wf(PAPER_LINKS, PAPER_ARTIFICIAL)[0]


def test_symmetric_bounds_are_respected() -> None:
    r = optimize(EQUAL, bounds={1: (10, 20), 3: (90, 100)}, **QUICK)
    assert 10.0 <= r.artificial[0][1] <= 20.0
    assert 90.0 <= r.artificial[2][1] <= 100.0


def test_asymmetric_bounds_are_respected() -> None:
    r = optimize(EQUAL, symmetric=False, bounds={2: (-50, 120), 3: (-160, 0)}, **QUICK)
    assert -50.0 <= r.artificial[1][0] <= r.artificial[1][1] <= 120.0
    assert -160.0 <= r.artificial[2][0] <= r.artificial[2][1] <= 0.0
    assert (r.area, r.components) == _wf(EQUAL, r.artificial)


def test_asymmetric_without_physical_limits_centres_joint_1() -> None:
    # Turning A1 only turns WF about the base, so A1 is searched centred on 0;
    # joints 2 and 3 may take any range, also across +-180 degrees.
    r = optimize(EQUAL, symmetric=False, **QUICK)
    lo1, hi1 = r.artificial[0]
    assert lo1 == -hi1
    for lo, hi in r.artificial[1:]:
        assert -180.0 <= lo <= hi <= lo + 360.0
    assert (r.area, r.components) == _wf(EQUAL, r.artificial)


def test_asymmetric_search_starts_from_the_symmetric_optimum() -> None:
    # The asymmetric space holds every symmetric design; its search first runs the
    # symmetric one (maxiter // 2 generations, polished) and keeps its best, so it
    # can never end below that run.
    fixed = {1: (-18.0, 18.0)}
    options = dict(popsize=3, polish_evals=20, fixed=fixed)
    sym = optimize(EQUAL, symmetric=True, maxiter=1, **options)
    asym = optimize(EQUAL, symmetric=False, maxiter=2, **options)
    assert asym.area >= sym.area
    assert asym.evaluations > sym.evaluations
    assert (asym.area, asym.components) == _wf(EQUAL, asym.artificial)


def test_artificial_limits_stay_inside_physical_limits() -> None:
    # With physical limits one evaluation takes 0.2-1 s (against 0.03 s without):
    # a handful of evaluations is enough to check the limits are respected.
    tiny = dict(maxiter=0, popsize=2, polish_evals=2)
    physical = [(-90.0, 90.0), None, (-100.0, 60.0)]
    sym = optimize(EQUAL, physical=physical, **tiny)
    assert sym.artificial[0][1] <= 90.0 and sym.artificial[2][1] <= 60.0
    asym = optimize(EQUAL, physical=[(-90.0, 90.0), (10.0, 170.0), None], symmetric=False, **tiny)
    assert _inside(asym.artificial[0], (-90.0, 90.0))
    assert _inside(asym.artificial[1], (10.0, 170.0))
    for r, phys in ((sym, physical), (asym, [(-90.0, 90.0), (10.0, 170.0), None])):
        assert r.physical == tuple(phys)
        assert (r.area, r.components) == _wf(EQUAL, r.artificial, phys)


def test_connected_rejects_split_workspaces() -> None:
    # With A1 = +-11 and A2 = +-100 on the paper's arm, WF is in two pieces for
    # every A3 = +-a with 20 <= a <= 98 (examples/03_paper_fig2b.py).
    fixed = {1: PAPER_ARTIFICIAL[0], 2: PAPER_ARTIFICIAL[1]}
    box = {3: (20.0, 98.0)}
    strict = optimize(PAPER_LINKS, fixed=fixed, bounds=box, maxiter=1, popsize=4, polish_evals=5)
    assert not strict.success and strict.components == 2
    loose = optimize(
        PAPER_LINKS, fixed=fixed, bounds=box, connected=False, maxiter=1, popsize=4, polish_evals=5
    )
    assert loose.success and loose.components == 2
    assert (strict.area, strict.components) == _wf(PAPER_LINKS, strict.artificial)
    assert (loose.area, loose.components) == _wf(PAPER_LINKS, loose.artificial)


def test_optimize_links_holds_the_total_length() -> None:
    r = optimize(EQUAL, optimize_links=True, total_length=3.0, **QUICK)
    # Lengths are rounded to 1e-9 and l3 = T - l1 - l2: the sum is exact up to rounding.
    assert sum(r.links) == pytest.approx(3.0, abs=1e-12)
    assert min(r.links) >= MIN_LINK_FRACTION * 3.0 - 1e-12
    assert (r.area, r.components) == _wf(r.links, r.artificial)
    default_total = optimize((0.5, 1.0, 0.5), optimize_links=True, **QUICK)
    assert sum(default_total.links) == pytest.approx(2.0, abs=1e-12)


def test_link_bounds_are_respected() -> None:
    bounds = {"L1": (0.8, 1.2), "L2": (0.8, 1.0), "L3": (0.9, 1.4)}
    r = optimize(EQUAL, optimize_links=True, bounds=bounds, **QUICK)
    for length, (lo, hi) in zip(r.links, bounds.values()):
        assert lo - 1e-9 <= length <= hi + 1e-9  # 1e-9: the lengths' rounding


def test_progress_reports_and_can_stop() -> None:
    seen: list[tuple[float, float]] = []
    r = optimize(EQUAL, progress=lambda f, a: seen.append((f, a)), **QUICK)
    # One call per evaluation, then a last one at 100 %.
    assert len(seen) == r.evaluations + 1
    assert seen[-1] == (1.0, r.area)
    fractions = [f for f, _ in seen]
    assert all(0.0 < f <= 1.0 for f in fractions)
    assert fractions == sorted(fractions)
    assert [a for _, a in seen[:-1]] == list(r.history)

    calls = []

    def stop_after_five(fraction: float, best: float) -> bool:
        calls.append(fraction)
        return len(calls) < 5

    stopped = optimize(EQUAL, progress=stop_after_five, **QUICK)
    assert stopped.stopped and stopped.evaluations == 5
    assert (stopped.area, stopped.components) == _wf(EQUAL, stopped.artificial)


def test_result_to_dict_and_workspace() -> None:
    r = optimize(PAPER_LINKS, fixed={1: (-11, 11), 2: (-100, 100)}, maxiter=1, popsize=3)
    data = r.to_dict()
    assert data["area"] == r.area and data["artificial"][0] == [-11.0, 11.0]
    assert r.workspace().area("WF") == r.area
    # The result carries the one record of a design in degrees; the old fields read it.
    assert isinstance(r.design, ftws.Design)
    assert (r.links, r.artificial, r.failures) == (
        r.design.links,
        r.design.artificial,
        r.design.failures,
    )
    assert r.physical is None and r.design.physical == (None, None, None)
    assert ftws.compute_robot(r.design.to_robot()).area("WF") == r.area
    assert ftws.Design.from_json(r.design.to_json()) == r.design


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(fixed={4: (-10, 10)}), r"fixed: unknown joint 4; valid joints are 1, 2, 3"),
        (dict(fixed=[(-10, 10)]), r"fixed must be a dict joint -> \(lo, hi\)"),
        (dict(fixed={1: (10, -10)}), r"fixed\[1\]: lo must be <= hi, got lo=10.0, hi=-10.0"),
        (dict(fixed={1: (0, 400)}), r"fixed\[1\]: a joint range spans at most 360 degrees"),
        (dict(fixed={1: 5}), r"fixed\[1\] must be a pair \(lo, hi\), got 5"),
        (dict(fixed={1: (float("nan"), 1)}), r"fixed\[1\] lo must be a finite number"),
        (
            dict(fixed={1: (-100, 100)}, physical=[(-90, 90), None, None]),
            r"fixed\[1\] = \(-100, 100\) deg must lie inside physical\[0\] = \(-90, 90\) deg",
        ),
        (dict(total_length=0.0, optimize_links=True), r"total_length must be positive, got 0.0"),
        (dict(total_length=-3, optimize_links=True), r"total_length must be positive, got -3.0"),
        (dict(total_length=3.0), r"total_length=3.0 needs optimize_links=True"),
        (dict(bounds=[(0, 10)]), r"bounds must be a dict"),
        (dict(bounds={5: (0, 10)}), r"bounds: unknown key 5; valid keys are joints 1, 2, 3"),
        (dict(bounds={1: (0, 10, 20)}), r"bounds\[1\] must be a pair \(lo, hi\)"),
        (dict(bounds={1: (20, 10)}), r"bounds\[1\]: lo must be <= hi, got lo=20.0, hi=10.0"),
        (dict(bounds={1: (0, 200)}), r"bounds\[1\] = \(0, 200\) deg: with symmetric=True .*<= 180"),
        (dict(bounds={1: (-5, 10)}), r"bounds\[1\] = \(-5, 10\) deg: with symmetric=True"),
        (
            dict(bounds={1: (-100, 100)}, symmetric=False, physical=[(-90, 90), None, None]),
            r"bounds\[1\] = \(-100, 100\) deg must lie inside physical\[0\]",
        ),
        (
            dict(bounds={2: (-200, 200)}, symmetric=False),
            r"bounds\[2\] = \(-200, 200\) deg spans more than 360 degrees",
        ),
        (dict(bounds={1: (0, 10)}, fixed={1: (0, 5)}), r"bounds\[1\]: joint 1 is also in fixed"),
        (dict(bounds={"L1": (0.5, 1)}), r"bounds: 'L1' need optimize_links=True"),
        (
            dict(bounds={"L1": (0.0, 1)}, optimize_links=True),
            r"bounds\['L1'\] = \(0, 1\): link bounds need 0 < lo <= hi",
        ),
        (
            dict(bounds={"L1": (2, 3), "L2": (2, 3)}, optimize_links=True),
            r"total_length = 3 cannot be split into links within bounds",
        ),
        (
            dict(physical=[(10, 90), None, None]),
            r"symmetric=True needs physical\[0\] \(joint 1\) = \(10, 90\) deg to contain 0",
        ),
        (dict(maxiter=-1), r"maxiter must be an integer >= 0, got -1"),
        (dict(popsize=0), r"popsize must be an integer >= 1, got 0"),
        (dict(popsize=2.5), r"popsize must be an integer >= 1, got 2.5"),
        (dict(polish_evals=-1), r"polish_evals must be an integer >= 0, got -1"),
        (dict(polish_evals="10"), r"polish_evals must be an integer >= 0, got '10'"),
        (dict(seed="zero"), r"seed must be an integer, got 'zero'"),
        (dict(progress=3), r"progress must be callable"),
        (dict(failures=(4,)), r"failures: unknown joint 4; valid joints are 1, 2, 3"),
        (dict(physical="none"), r"physical must be None or 3 entries"),
        (dict(physical=[(10, -10), None, None]), r"physical\[0\] \(joint 1\): lo must be <= hi"),
        (dict(physical=[None, None]), r"physical must have 3 entries \(one per joint\), got 2"),
        (
            dict(physical=[None, (0, 361), None]),
            r"physical\[1\] \(joint 2\): a joint range spans at most 360 degrees, got \(0, 361\)",
        ),
    ],
)
def test_bad_options_raise_value_error(kwargs: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        optimize(EQUAL, **kwargs)


def test_bad_links_raise_the_engine_error() -> None:
    with pytest.raises(ValueError, match=r"links\[1\] \(l2\) must be positive, got -1.0"):
        optimize((1.0, -1.0, 1.0))


def test_non_number_raises_type_error() -> None:
    with pytest.raises(TypeError, match=r"fixed\[1\] lo must be a number, got 'a'"):
        optimize(EQUAL, fixed={1: ("a", 1)})


def test_symmetric_half_width_from_physical_limits_across_180() -> None:
    # B1 = [100, 400] contains 0 (as 360): the largest symmetric A1 is +-40, which the
    # bound check reports without evaluating anything (with physical limits on joint 1
    # one evaluation takes seconds).
    physical = [(100.0, 400.0), None, None]
    with pytest.raises(ValueError, match=r"must satisfy 0 <= lo <= hi <= 40$"):
        optimize(EQUAL, physical=physical, bounds={1: (0.0, 50.0)})
    with pytest.raises(ValueError, match=r"must satisfy 0 <= lo <= hi <= 170$"):
        optimize(EQUAL, physical=[None, (-170.0, 175.0), None], bounds={2: (0.0, 171.0)})


# -- sweep -------------------------------------------------------------------------------
def test_sweep_tells_the_paper_story() -> None:
    rows = sweep(PAPER_LINKS, PAPER_ARTIFICIAL, "A3", [150, 100, 90])
    narrow, wide, split = rows
    assert [r.value for r in rows] == [150.0, 100.0, 90.0]
    # Paper Fig. 1: narrow WF; Fig. 2(a): tightening A3 to +-100 enlarges it markedly;
    # Fig. 2(b): tightening further splits it in two.
    assert narrow.pieces("WF") == 1 and wide.pieces("WF") == 1 and split.pieces("WF") == 2
    assert wide.area("WF") > 2.0 * narrow.area("WF")
    assert split.area("WF") > 0.0
    # W3 grows as A3 tightens, W0 shrinks.
    assert narrow.area("W3") < wide.area("W3") < split.area("W3")
    assert narrow.area("W0") > wide.area("W0") > split.area("W0")
    # Every row is exactly the engine's answer.
    for row in rows:
        ws = ftws.compute(PAPER_LINKS, [*PAPER_ARTIFICIAL[:2], (-row.value, row.value)])
        assert row.areas == tuple(ws.area(n) for n in ftws.REGION_NAMES)
        assert row.components == tuple(ws.components(n) for n in ftws.REGION_NAMES)


@pytest.mark.parametrize(
    ("vary", "value", "links", "artificial"),
    [
        ("A3.lo", -120.0, PAPER_LINKS, [(-11, 11), (-100, 100), (-120, 150)]),
        ("a2.HI", 90.0, PAPER_LINKS, [(-11, 11), (-100, 90), (-150, 150)]),
        ("A1", 20.0, PAPER_LINKS, [(-20, 20), (-100, 100), (-150, 150)]),
        ("L2", 1.5, (1.0, 1.5, 1.0), PAPER_ARTIFICIAL),
    ],
)
def test_sweep_parameters(vary: str, value: float, links: tuple, artificial: list) -> None:
    (row,) = sweep(PAPER_LINKS, PAPER_ARTIFICIAL, vary, [value])
    ws = ftws.compute(links, artificial)
    assert row.value == value
    assert row.areas == tuple(ws.area(n) for n in ftws.REGION_NAMES)
    assert row.as_dict()["WF_pieces"] == ws.components("WF")


def test_sweep_with_physical_limits_and_failures() -> None:
    physical = [None, (-170.0, 170.0), None]
    (row,) = sweep(PAPER_LINKS, PAPER_ARTIFICIAL, "A2", [120], physical, (2, 3))
    ws = ftws.compute(PAPER_LINKS, [(-11, 11), (-120, 120), (-150, 150)], physical, (2, 3))
    assert row.area("WF") == ws.area("WF")


def test_sweep_empty_values_gives_no_rows() -> None:
    assert sweep(PAPER_LINKS, PAPER_ARTIFICIAL, "A3", []) == []


@pytest.mark.parametrize(
    ("args", "error", "match"),
    [
        (("B3", [1]), ValueError, r"vary must be one of A1, A2, A3 \(half-width\).*got 'B3'"),
        (("A4", [1]), ValueError, r"vary must be one of .*got 'A4'"),
        ((3, [1]), ValueError, r"vary must be one of .*got 3"),
        (("A3", [-5]), ValueError, r"sweep A3=-5: artificial\[2\] \(joint 3\): lo must be <= hi"),
        (("A3.lo", [160]), ValueError, r"sweep A3.lo=160: artificial\[2\] \(joint 3\)"),
        (("L1", [0]), ValueError, r"sweep L1=0: links\[0\] \(l1\) must be positive"),
        (("A3", 5), ValueError, r"values must be a sequence of numbers, got 5"),
        (("A3", [float("inf")]), ValueError, r"values\[0\] must be a finite number"),
        (("A3", ["x"]), TypeError, r"values\[0\] must be a number, got 'x'"),
    ],
)
def test_sweep_errors(args: tuple, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        sweep(PAPER_LINKS, PAPER_ARTIFICIAL, *args)


def test_sweep_checks_every_value_first() -> None:
    with pytest.raises(ValueError, match=r"sweep A3.hi=-200"):
        sweep(PAPER_LINKS, PAPER_ARTIFICIAL, "A3.hi", [150, -200])


def test_sweep_bad_base_robot() -> None:
    with pytest.raises(ValueError, match=r"artificial must be a sequence of 3 pairs"):
        sweep(PAPER_LINKS, "wide", "A3", [10])
    with pytest.raises(ValueError, match=r"links must be a sequence of 3 lengths"):
        sweep(1.0, PAPER_ARTIFICIAL, "A3", [10])
    with pytest.raises(ValueError, match=r"artificial must have 3 pairs"):
        sweep(PAPER_LINKS, PAPER_ARTIFICIAL[:2], "A3.lo", [10])
    with pytest.raises(ValueError, match=r"artificial\[2\] \(joint 3\) must be a pair"):
        sweep(PAPER_LINKS, [*PAPER_ARTIFICIAL[:2], 5], "A3.hi", [10])


def test_sweep_row_accessors() -> None:
    row = SweepRow(value=1.0, areas=(1.0, 2.0, 3.0, 4.0, 0.5), components=(1, 1, 1, 1, 2))
    assert row.area("W2") == 3.0 and row.pieces("WF") == 2
    assert row.as_dict() == {
        "value": 1.0,
        **{"W0": 1.0, "W1": 2.0, "W2": 3.0, "W3": 4.0, "WF": 0.5},
        **{"W0_pieces": 1, "W1_pieces": 1, "W2_pieces": 1, "W3_pieces": 1, "WF_pieces": 2},
    }
    with pytest.raises(ValueError, match=r"region name must be one of W0, W1, W2, W3, WF"):
        row.area("W4")


def test_sweep_values() -> None:
    assert sweep_values(150, 20, 5)[:3] == [150.0, 145.0, 140.0]
    assert sweep_values(150, 20, 5)[-1] == 20.0 and len(sweep_values(150, 20, 5)) == 27
    assert sweep_values(0, 1, 0.1)[-1] == 1.0  # 0.1 steps land on 1 despite rounding
    assert sweep_values(0, 1, 0.3) == [0.0, 0.3, 0.6, 0.9]
    assert sweep_values(5, 5, 1) == [5.0]
    with pytest.raises(ValueError, match=r"step must be positive, got -1.0"):
        sweep_values(0, 1, -1)
    with pytest.raises(ValueError, match=r"step must be a finite number"):
        sweep_values(0, 1, float("nan"))
    with pytest.raises(ValueError, match=r"gives 100001 values; at most 10000 are allowed"):
        sweep_values(0, 1, 1e-5)


def test_sweep_figure_plots_wf_area_and_pieces() -> None:
    rows = sweep(PAPER_LINKS, PAPER_ARTIFICIAL, "A3", [100, 90])
    fig = sweep_figure(rows, "A3", title="t")
    area_ax, pieces_ax = fig.axes
    (line,) = area_ax.get_lines()
    np.testing.assert_array_equal(line.get_xdata(), [100.0, 90.0])
    np.testing.assert_array_equal(line.get_ydata(), [r.area("WF") for r in rows])
    assert list(pieces_ax.get_lines()[0].get_ydata()) == [1, 2]
    assert "A3 half-width" in area_ax.get_xlabel()
    assert "l2" in sweep_figure(rows, "L2").axes[0].get_xlabel()
    assert "lower limit" in sweep_figure(rows, "A1.lo").axes[0].get_xlabel()
    with pytest.raises(ValueError, match=r"vary must be one of"):
        sweep_figure(rows, "Q")


# -- the example --------------------------------------------------------------------------
def test_example_runs_quickly(capsys: pytest.CaptureFixture[str]) -> None:
    spec = importlib.util.spec_from_file_location("example_04", EXAMPLE)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.__doc__.splitlines()[0].startswith("Optimal artificial joint limits")
    summary = module.main(0, maxiter=1, popsize=2, polish_evals=3)
    out = capsys.readouterr().out
    assert "A1 = ±" in out and "WF: area" in out and "evaluations in" in out
    assert summary["links"] == [1.0, 1.0, 1.0] and summary["components"] == 1


# -- warm starts (optimize(initial=...), issue 13) --------------------------------------
def test_initial_designs_are_evaluated_first_and_kept() -> None:
    near = [(-18.2, 18.2), (-111.4, 111.4), (-111.4, 111.4)]  # near the L = [1, 1, 1] optimum
    cold = optimize(EQUAL, **QUICK)
    warm = optimize(EQUAL, initial=[[(-5, 5), (0, 0), (0, 0)], near], **QUICK)
    start_area = _wf(EQUAL, near)[0]
    # The quick search alone stays far below the optimum; started from `near`, the
    # result is at least as good as `near` (it is in the initial population).
    assert cold.area < start_area <= warm.area
    # The starting designs are the first evaluations, in order.
    assert warm.history[1] == start_area
    assert (warm.area, warm.components) == _wf(EQUAL, warm.artificial)


def test_initial_designs_are_mapped_into_the_search_space() -> None:
    # Symmetric search: (-10, 30) keeps its half-width 20; a fixed joint keeps its limits.
    r = optimize(
        EQUAL,
        fixed={2: (-30, 60)},
        initial=[[(-10, 30), (0, 0), (-90, 90)]],
        maxiter=0,
        popsize=1,
        polish_evals=0,
    )
    assert r.history[0] == _wf(EQUAL, [(-20, 20), (-30, 60), (-90, 90)])[0]


@pytest.mark.parametrize(
    ("initial", "match"),
    [
        ("wide", r"initial must be a sequence of designs \(3 pairs each\), got 'wide'"),
        ([[(0, 1)]], r"initial\[0\] must be 3 pairs \(lo, hi\), got \[\(0, 1\)\]"),
        ([[(0, 1), (0, 1), (5, -5)]], r"initial\[0\]\[2\] \(joint 3\): lo must be <= hi"),
        ([[(0, 1), (0, 1), 5]], r"initial\[0\]\[2\] \(joint 3\) must be a pair \(lo, hi\)"),
    ],
)
def test_bad_initial_designs_raise_value_error(initial: object, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        optimize(EQUAL, initial=initial)


def test_a_flat_start_does_not_end_the_search() -> None:
    # On l = (1.36, 1.36, 0.27) the first generations of seed 0 find no acceptable
    # design (every score 0): differential evolution used to take that for
    # convergence and stop after 42 evaluations (issue 13, an atlas cell of area 0
    # where the full search finds 0.40). Now every generation runs.
    links = (3 / 2.2, 3 / 2.2, 0.6 / 2.2)
    r = optimize(links, seed=0, maxiter=8, popsize=4, polish_evals=20)
    assert r.evaluations >= (8 + 1) * 4 * 3  # the whole population, every generation
