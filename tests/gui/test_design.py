"""ftws.gui.design, design_file and presets: the edited design, its file and the presets."""

from __future__ import annotations

import json

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import ftws
from ftws import gui as gs

from ._helpers import FIG1, angle_range, link
from ._helpers import design as _design

# -- design JSON -----------------------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(gs.PRESETS))
def test_presets_round_trip_through_json(name: str) -> None:
    design = gs.PRESETS[name]
    assert gs.design_from_json(design.to_json()) == design


def test_round_trip_keeps_physical_limits_and_failures() -> None:
    design = _design(physical=[(-20, 30), None, (-160, 160)], failures=(2,))
    data = json.loads(design.to_json())
    assert data["format"] == gs.DESIGN_FORMAT and data["version"] == gs.DESIGN_VERSION
    assert data["physical"] == [[-20.0, 30.0], None, [-160.0, 160.0]]
    assert gs.design_from_json(design.to_json()) == design


@settings(deadline=None, max_examples=60)
@given(
    links=st.tuples(link, link, link),
    artificial=st.tuples(angle_range, angle_range, angle_range),
    physical=st.tuples(*[st.none() | angle_range] * 3),
    failures=st.sets(st.sampled_from((1, 2, 3))),
)
def test_any_design_in_range_round_trips(links, artificial, physical, failures) -> None:
    design = gs.Design.from_values(links, artificial, physical, sorted(failures))
    assert gs.design_from_json(design.to_json()) == design


#: A file as the GUI's own Design record wrote it before the GUI used the core's (issue 9).
SAVED_BEFORE_ISSUE_9 = """{
  "format": "ftws-design",
  "version": 1,
  "links": [1.0, 2.0, 1.0],
  "artificial": [[-11.0, 11.0], [-100.0, 100.0], [-90.0, 90.0]],
  "physical": [null, [-170.0, 170.0], null],
  "failures": [2, 3]
}
"""


def test_a_design_file_saved_before_the_core_record_still_loads() -> None:
    design = gs.design_from_json(SAVED_BEFORE_ISSUE_9)
    assert type(design) is ftws.Design and gs.Design is ftws.Design
    assert design == ftws.Design.from_values(
        (1, 2, 1), [(-11, 11), (-100, 100), (-90, 90)], [None, (-170, 170), None], (2, 3)
    )
    assert json.loads(design.to_json()) == json.loads(SAVED_BEFORE_ISSUE_9)


def test_robot_summary_is_accepted_as_a_design() -> None:
    ws = ftws.compute(**FIG1.compute_kwargs())
    assert gs.design_from_dict(ws.summary()["robot"]) == FIG1


@pytest.mark.parametrize(
    ("data", "match"),
    [
        ("[1, 2", "not valid JSON"),
        ("[1, 2, 3]", "must be a JSON object"),
        ('{"links": [1, 2, 1]}', "missing the key 'artificial'"),
        ('{"format": "other", "links": [1, 2, 1], "artificial": []}', "format must be"),
        ('{"version": 7, "links": [1, 2, 1], "artificial": []}', "version must be 1"),
        ('{"links": [1, 2], "artificial": [[0, 1], [0, 1], [0, 1]]}', "links must have 3 entries"),
        ('{"links": [1, "a", 1], "artificial": [[0, 1], [0, 1], [0, 1]]}', r"links\[1\] must be"),
        ('{"links": [1, 2, 1], "artificial": [[0, 1], [0], [0, 1]]}', r"artificial\[1\] must be a"),
        (
            '{"links": [1, 2, 1], "artificial": [[0, 1], [0, 1], [0, 1]], "failures": [4]}',
            "unknown joint 4",
        ),
        (
            '{"links": [1, 2, 1], "artificial": [[0, 1], [0, 1], [0, 1]], "failures": 3}',
            "failures must be a list",
        ),
        ('{"links": [1, 9, 1], "artificial": [[0, 1], [0, 1], [0, 1]]}', r"links\[1\] \(l2\)"),
        (
            '{"links": [1, 2, 1], "artificial": [[0, 1], [0, 1], [170, 190]]}',
            r"artificial\[2\] \(joint 3\) must satisfy",
        ),
        (
            '{"links": [1, 2, 1], "artificial": [[0, 1], [0, 1], [0, 1]],'
            ' "physical": [null, [5, -5], null]}',
            r"physical\[1\]: lo must be <= hi",
        ),
        (
            '{"links": [1, 2, 1], "artificial": [[0, NaN], [0, 1], [0, 1]]}',
            "must be a finite number",
        ),
    ],
)
def test_bad_design_files_raise_value_error_naming_the_field(data: str, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        gs.design_from_json(data)


# -- clamping ------------------------------------------------------------------------------


def test_clamping_moves_artificial_inside_physical_and_says_so() -> None:
    design = _design(physical=[None, (-50, 60), None])
    clamped, message = gs.clamp_design(design)
    assert clamped.artificial[1] == (-50.0, 60.0)
    assert clamped.artificial[0] == design.artificial[0]
    assert clamped.artificial[2] == design.artificial[2]
    assert "Joint 2" in message and "[-50°, 60°]" in message


def test_clamping_a_range_entirely_outside_gives_a_locked_joint() -> None:
    design = _design(
        artificial=[(30, 60), (-100, 100), (-150, 150)], physical=[(-20, 20), None, None]
    )
    clamped, message = gs.clamp_design(design)
    assert clamped.artificial[0] == (20.0, 20.0)
    assert "Joint 1" in message


def test_clamping_keeps_a_valid_design_unchanged() -> None:
    design = _design(physical=[(-20, 20), None, (-170, 170)])
    clamped, message = gs.clamp_design(design)
    assert clamped is design and message == ""


def test_clamping_keeps_links_in_the_slider_range() -> None:
    clamped, message = gs.clamp_design(_design(links=(0.0, 2.0, 99.0)))
    assert clamped.links == (gs.LINK_RANGE[0], 2.0, gs.LINK_RANGE[1])
    assert "Link 1" in message and "Link 3" in message


@settings(deadline=None, max_examples=60)
@given(
    artificial=st.tuples(angle_range, angle_range, angle_range),
    physical=st.tuples(*[st.none() | angle_range] * 3),
)
def test_a_clamped_design_is_always_accepted_by_the_engine(artificial, physical) -> None:
    clamped, _ = gs.clamp_design(_design(artificial=artificial, physical=physical))
    ftws.Robot.from_degrees(**clamped.compute_kwargs())  # raises if invalid


def test_edit_helpers() -> None:
    d = gs.with_link(FIG1, 2, 1.5)
    d = gs.with_artificial(d, 3, (-90, 80))
    d = gs.with_physical(d, 1, (-30, 30))
    d = gs.with_failure(d, 1, False)
    assert d.links == (1.0, 1.5, 1.0)
    assert d.artificial[2] == (-90.0, 80.0)
    assert d.physical == ((-30.0, 30.0), None, None)
    assert d.failures == (2, 3)
    assert gs.with_failure(d, 1, True).failures == (1, 2, 3)
    assert gs.with_physical(d, 1, None).physical == (None, None, None)
    assert gs.arm_q_deg(d) == (0.0, 0.0, -5.0)


def test_compute_kwargs_drop_all_none_physical_limits() -> None:
    assert FIG1.compute_kwargs()["physical"] is None
    kwargs = _design(physical=[None, (-120, 120), None]).compute_kwargs()
    assert kwargs["physical"] == [None, (-120.0, 120.0), None]


def test_default_physical_range_contains_the_artificial_one() -> None:
    for art in [(-11.0, 11.0), (-175.0, 0.0), (0.0, 180.0)]:
        lo, hi = gs.default_physical(art)
        assert lo <= art[0] <= art[1] <= hi


# -- presets -------------------------------------------------------------------------------


def test_paper_presets() -> None:
    assert FIG1.links == (1.0, 2.0, 1.0)
    assert FIG1.artificial == ((-11.0, 11.0), (-100.0, 100.0), (-150.0, 150.0))
    assert FIG1.physical == (None, None, None) and FIG1.failures == (1, 2, 3)
    assert gs.PRESETS["Fig. 2(a)"].artificial[2] == (-100.0, 100.0)
    assert gs.PRESETS["Equal links"].links == (1.0, 1.0, 1.0)


def test_fig2b_preset_splits_wf_into_two_pieces_and_fig2a_does_not() -> None:
    ws_a = ftws.compute(**gs.PRESETS["Fig. 2(a)"].compute_kwargs())
    ws_b = ftws.compute(**gs.PRESETS["Fig. 2(b)"].compute_kwargs())
    assert ws_a.components("WF") == 1
    assert ws_b.components("WF") == 2
    # Two pieces from +-95 degrees on (see presets._FIG2B_A3_DEG): +-90 is safely split.
    ws_95 = ftws.compute((1, 2, 1), [(-11, 11), (-100, 100), (-95, 95)])
    assert ws_95.components("WF") == 2
