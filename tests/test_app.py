"""The app's wiring (ftws.app.Session, main), with a real viser server and no browser."""

from __future__ import annotations

import socket
import subprocess
import sys
import time

import numpy as np
import pytest

import ftws
from ftws import gui as gs

FIG1 = gs.PRESETS["Fig. 1"]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture(scope="module")
def server_session():
    import viser

    from ftws.app import Session

    server = viser.ViserServer(host="127.0.0.1", port=_free_port(), verbose=False)
    session = Session(server, FIG1)
    assert session.worker.wait_idle(30.0)
    yield session
    session.close()
    server.stop()


def test_session_draws_the_default_robot(server_session) -> None:
    session = server_session
    assert session.frame is not None and session.frame.design == FIG1
    assert "WF = 9.1 % of W0" in session.gui_readout.content
    assert "Ready" in session.gui_status.content
    assert session.gui_artificial[2].value == (-150.0, 150.0)


def test_session_edits_clamp_and_write_back(server_session) -> None:
    session = server_session
    session.set_physical(3, None)  # checkbox unticked: nothing changes
    assert session.worker.wait_idle(10.0)
    assert session.design.physical[2] is None
    session.set_physical(3, (-120.0, 120.0))
    assert session.worker.wait_idle(10.0)
    assert session.design.artificial[2] == (-120.0, 120.0)
    assert session.gui_artificial[2].value == (-120.0, 120.0)  # the slider shows the clamp
    assert "Joint 3: artificial limits clamped" in session.gui_status.content
    session.load_preset("Fig. 2(b)")
    assert session.worker.wait_idle(10.0)
    assert session.gui_has_physical[2].value is False
    assert not session.gui_physical[2].visible
    assert "split into 2 pieces" in session.gui_readout.content


def test_session_latest_slider_value_wins(server_session) -> None:
    session = server_session
    for half in np.linspace(150, 100, 40):
        session.set_artificial(3, (-half, half))
    assert session.worker.wait_idle(10.0)
    assert session.frame is not None and session.frame.design.artificial[2] == (-100.0, 100.0)
    assert "WF = 38.9 % of W0" in session.gui_readout.content


def test_session_rewrites_only_the_layers_that_changed(server_session) -> None:
    session = server_session
    session.set_artificial(3, (-149.0, 149.0))
    assert session.worker.wait_idle(10.0)
    nodes = dict(session.scene_writer.nodes)
    written = session.nodes_written
    session.set_artificial(3, (-148.0, 148.0))
    assert session.worker.wait_idle(10.0)
    # W0, W3 and WF: fill and edge each; W1, W2 and the arm (q3 = 0) are untouched.
    assert session.nodes_written - written == 6
    assert all(session.scene_writer.nodes[key] is node for key, node in nodes.items())  # in place
    frame = session.frame
    assert frame is not None
    for name in ftws.REGION_NAMES:
        node = session.scene_writer.nodes[f"/{name}/fill"]
        np.testing.assert_array_equal(node.vertices, frame.layers[name].vertices)
        np.testing.assert_array_equal(node.faces, frame.layers[name].faces)
        segments = frame.layers[name].segments
        points = session.scene_writer.nodes[f"/{name}/edge"].points
        np.testing.assert_array_equal(points[: len(segments)], segments)
        np.testing.assert_array_equal(
            points[len(segments) :], segments[[-1] * (len(points) - len(segments))]
        )
    session.set_artificial(3, (-150.0, 150.0))
    assert session.worker.wait_idle(10.0)


def test_main_rejects_a_bad_design_file(tmp_path, capsys) -> None:
    from ftws.app import main

    bad = tmp_path / "bad.json"
    bad.write_text('{"links": [1, 2, 1]}')
    with pytest.raises(SystemExit) as exc:
        main(["--design", str(bad)])
    assert exc.value.code == 2
    assert "missing the key 'artificial'" in capsys.readouterr().err


def test_console_script_opens_a_design_and_prints_the_url(tmp_path) -> None:
    design_file = tmp_path / "fig2b.json"
    design_file.write_text(gs.PRESETS["Fig. 2(b)"].to_json())
    port = _free_port()
    proc = subprocess.Popen(
        [sys.executable, "-m", "ftws.app", "--port", str(port), "--design", str(design_file)],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        assert proc.stdout is not None
        lines = []
        deadline = time.monotonic() + 30.0
        while time.monotonic() < deadline:
            line = proc.stdout.readline()
            lines.append(line)
            if "running at" in line or not line:
                break
        assert f"ftws-gui running at http://127.0.0.1:{port}" in "".join(lines)
    finally:
        proc.terminate()
        proc.wait(10.0)


def test_session_implements_the_session_interface(server_session) -> None:
    from ftws.gui.session import SessionInterface

    members = [
        name for name in vars(SessionInterface) if not name.startswith("_") and name not in ("mro",)
    ]
    assert {"design", "frame", "locked", "batch", "submit", "subscribe", "draw_arm"} <= set(members)
    for name in members:
        assert hasattr(server_session, name), name
    assert server_session.name == "server" and server_session.camera is None


def test_a_panel_needs_only_the_session_interface() -> None:
    """The studies panel on a minimal stand-in session: no ftws.app.Session involved."""
    import contextlib
    import threading

    import viser

    from ftws.app_studies import StudiesPanel

    class Stub:
        def __init__(self, server: viser.ViserServer) -> None:
            self.gui, self.scene, self.camera, self.name = server.gui, server.scene, None, "stub"
            self.design, self.frame = FIG1, None
            self.failure_probability = gs.FAILURE_PROBABILITY
            self.lock = threading.RLock()
            self.subscribers: list = []
            self.submitted: list = []

        def locked(self):
            return self.lock

        @contextlib.contextmanager
        def batch(self):
            with self.lock:
                yield

        def submit(self, design, note=""):
            self.submitted.append((design, note))

        def subscribe(self, on_frame):
            self.subscribers.append(on_frame)

        def draw_arm(self, points, reach):
            pass

        def fit_camera(self):
            pass

    server = viser.ViserServer(host="127.0.0.1", port=_free_port(), verbose=False)
    try:
        stub = Stub(server)
        panel = StudiesPanel(stub)
        assert stub.subscribers == [panel.on_frame]
        for half in (150.0, 120.0):
            frame = gs.build_frame(gs.UpdateRequest(gs.with_artificial(FIG1, 3, (-half, half))))
            for on_frame in stub.subscribers:
                on_frame(frame)
        x, area, _ = (np.asarray(v) for v in panel.gui_plot.data)
        assert x.tolist() == [120.0, 150.0] and panel.curve.vary == "A3"
        assert area[0] == pytest.approx(frame.workspace.area("WF"), rel=1e-12)
        panel.close()
    finally:
        server.stop()


# -- the tolerance map (issue 12) ------------------------------------------------------------


def test_tolerance_map_layer_is_drawn_and_read_out_only_when_on(session) -> None:
    assert session.frame.tolerance is None and not session.gui_map_readout.visible
    assert not any(key.startswith("/map/") for key in session.scene_writer.nodes)
    session.set_failure_probability((0.3, 0.2, 0.1))
    assert session.worker.wait_idle(30.0)
    assert session.frame.tolerance is None  # still off: nothing computed
    session.show_tolerance_map(True)
    assert session.worker.wait_idle(30.0)
    frame = session.frame
    layer = frame.tolerance
    assert layer is not None and session.gui_map_readout.visible
    for k, (vertices, faces) in enumerate(layer.fills):
        node = session.scene_writer.nodes.get(f"/map/fill{k}")
        if len(faces) == 0:
            assert node is None
            continue
        np.testing.assert_array_equal(node.vertices, vertices)
        assert tuple(node.color) == gs.hex_to_rgb(layer.colors[k]) and node.visible
    ws = frame.workspace
    assert f"Expected area after one failure: {ws.expected_area((0.3, 0.2, 0.1)):.3f}" in (
        session.gui_map_readout.content
    )
    assert layer.colors[3] in session.gui_map_legend.content
    # The clicked point's surviving set and survival probability.
    session.click((3.0, 0.0))
    expect = float(ws.survival([(3.0, 0.0)], (0.3, 0.2, 0.1))[0])
    assert "Survives the failure of joints {1, 2} (2 of 3)" in session.gui_point.content
    assert f"survival probability {expect:.3g}" in session.gui_point.content
    # Dragging keeps it live: the map follows the design.
    session.set_artificial(3, (-120.0, 120.0))
    assert session.worker.wait_idle(30.0)
    assert session.frame.tolerance is not layer and session.frame.tolerance is not None
    # Off: hidden, and later frames skip it.
    session.show_tolerance_map(False)
    assert not session.scene_writer.nodes["/map/fill3"].visible
    assert "survival probability" not in session.gui_point.content
    session.set_artificial(3, (-150.0, 150.0))
    assert session.worker.wait_idle(30.0)
    assert session.frame.tolerance is None


def test_bad_failure_probabilities_say_which_field(session) -> None:
    session.show_tolerance_map(True)
    session.set_failure_probability((0.1, -0.2, 0.1))
    assert session.worker.wait_idle(30.0)
    message = "failure_probability[1] (joint 2) must be >= 0, got -0.2"
    assert f"⚠ **Expected area:** {message}" in session.gui_map_readout.content
    assert session.frame.tolerance is not None  # the map itself is still drawn
    session._on_probability(2, None, 0.0)  # what a cleared box would send
    assert session.worker.wait_idle(30.0)
    assert "failure_probability[1] (joint 2) must be a finite number, got nan" in (
        session.gui_map_readout.content
    )
    sent = []
    session.target.send_file_download = lambda *a, **k: sent.append(a)
    session._on_export_geojson(None)
    assert sent == [] and "GeoJSON not exported" in session.gui_status.content


def test_export_geojson_sends_every_region_and_cell(session) -> None:
    import json

    sent = []
    session.target.send_file_download = lambda name, data, **kw: sent.append((name, data))
    session.set_failure_probability((0.3, 0.2, 0.1))
    assert session.worker.wait_idle(30.0)
    session._on_export_geojson(None)
    ((name, data),) = sent
    assert name == "ftws-workspace.geojson"
    collection = json.loads(data)
    ws = session.frame.workspace
    areas = {f["properties"]["name"]: f["properties"]["area"] for f in collection["features"]}
    assert areas["WF"] == pytest.approx(ws.area("WF"), rel=1e-12)
    assert areas["S{1,2,3}"] == pytest.approx(ws.area("WF"), rel=1e-12)
    expected = collection["properties"]["expected_area"]
    assert expected == pytest.approx(ws.expected_area((0.3, 0.2, 0.1)), rel=1e-12)


def test_a_session_with_a_frame_process_shows_what_the_worker_thread_computes() -> None:
    import viser

    from ftws.app import Session

    design = gs.Design.from_values(
        (1.0, 2.0, 1.0), [(-11, 11), (-100, 100), (-150, 150)], [(-170, 170)] * 3
    )
    server = viser.ViserServer(host="127.0.0.1", port=_free_port(), verbose=False)
    session = Session(server, design, frame_processes=1)
    try:
        (lane,) = session._frame_lanes
        assert session.worker.lanes == 2
        deadline = time.monotonic() + 60.0
        while not lane.ready() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert lane.ready() and session.worker.wait_idle(30.0)
        # A drag faster than a frame (40-60 ms each, uncached: other tests may have
        # computed these designs in this process): once the thread computes the
        # first, the next requests go to the process.
        ftws.workspace.clear_cache()
        session.set_artificial(3, (-137.5, 137.5))
        deadline = time.monotonic() + 10.0
        while not session.worker._lane_busy[0] and time.monotonic() < deadline:
            time.sleep(0.0005)
        for half in (121.5, 103.5, 87.5):
            session.set_artificial(3, (-half, half))
        assert session.worker.wait_idle(60.0)
        assert lane.frames >= 1 and lane.local_frames == 0  # the second lane was used
        frame = session.frame
        assert frame is not None and frame.design.artificial[2] == (-87.5, 87.5)
        here = gs.build_frame(gs.UpdateRequest(frame.design))
        for name in frame.layers:
            assert frame.workspace.area(name) == here.workspace.area(name)
            np.testing.assert_array_equal(frame.layers[name].faces, here.layers[name].faces)
        assert session.stats.errors == 0
    finally:
        session.close()
        server.stop()
    assert not lane._child.running


def test_frame_processes_must_not_be_negative() -> None:
    from ftws.app import Session

    with pytest.raises(ValueError, match="frame_processes must be >= 0, got -1"):
        Session(object(), FIG1, frame_processes=-1)


def test_main_refuses_a_negative_frame_process_count(capsys) -> None:
    from ftws.app import main

    with pytest.raises(SystemExit) as exc:
        main(["--frame-processes", "-2"])
    assert exc.value.code == 2
    assert "--frame-processes must be >= 0, got -2" in capsys.readouterr().err
