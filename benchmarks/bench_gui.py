"""Server-side latency of ftws-gui under a fast synthetic slider drag.

A real viser server runs on a free port with no browser attached. The app's
own :class:`ftws.app.Session` is built on the server's GUI and scene, and the
drag goes through the same path a slider callback takes (edit the design,
clamp, submit to the coalescing worker, compute, push the scene and readout
inside ``atomic()``). Events arrive at ``--rate`` per second for
``--seconds`` seconds. ``--drag a3`` (the default) sweeps the A3 half-width
between 150 and 60 degrees (the engine then recomputes W0, W3 and WF only);
``--drag link`` sweeps the length of link 2 between 1.5 and 2.5 (every region
changes); ``--drag both`` (or ``--links``) sends one event of each per tick.
``--physical`` runs the same drags on two designs with physical limits
instead of the paper's Fig. 1: a planar arm on a Kinova Gen3's joints 2/4/6
(issue 10) and the paper's robot with B = +-170 deg on every joint; the A3
half-width then sweeps from min(150, B3's half-width) down to 40 % of that,
and link 2 by +-25 % about its length.

Latency is measured per pushed update, from the arrival of the oldest event it
answers (dropped events are answered by the next computation) to the end of
the push. ``--task points|path|area|FILE`` loads a task into the Task folder
first (a built-in one of ``--task-size`` vertices across Fig. 1's WF, or a CSV /
GeoJSON file): the task panel then checks it after each frame in a process of
its own, and the check's timings are reported (the check, and the wait from the frame to
the task's readout). ``--stub`` also runs the worker with a sink that only stores the
frames, to separate the compute from the cost of building the messages
(``--stub-only`` runs just that). ``--map`` switches the tolerance-map layer
on first (the worker then also builds the map of every frame: its cells, meshes
and readout), to compare the latency with and without it. The load average is printed with each run:
other processes on the machine lengthen every figure. The fill meshes use
``mapbox-earcut`` (about 3 ms less per A3 update than constrained Delaunay).
``--frame-processes N`` gives the session the frame processes ``ftws-gui``
gives each tab (default: as ``ftws-gui`` here, 1 on a machine with two cores);
``--frame-processes 0`` computes every frame on the worker's thread, for comparison.

Run: ``.venv/bin/python benchmarks/bench_gui.py [--drag a3|link|both] [--rate 50]
[--seconds 10] [--map] [--task points|path|area|FILE [--task-size 20]]
[--stub | --stub-only] [--physical] [--frame-processes N]``
"""

from __future__ import annotations

import argparse
import os
import socket
import time
from pathlib import Path

import numpy as np

from ftws import gui as gs
from ftws.gui.frame_process import DEFAULT_FRAME_PROCESSES

# The app starts with the candidate arcs hidden, and then skips converting them.
_HIDDEN = {"candidates": False}


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


#: The designs of ``--physical`` (issue 10), by name.
PHYSICAL_DESIGNS = {
    "Kinova Gen3 joints 2/4/6": gs.Design.from_values(
        (0.4454, 0.3143, 0.2553),
        [(-33.11, 33.11), (-68.11, 36.98), (-102.29, 107.04)],
        [(-128.9, 128.9), (-147.8, 147.8), (-120.3, 120.3)],
    ),
    "paper robot, B = +-170": gs.Design.from_values(
        (1.0, 2.0, 1.0), [(-11, 11), (-100, 100), (-150, 150)], [(-170, 170)] * 3
    ),
}


def _a3_top(design: gs.Design) -> float:
    """Widest A3 half-width of the drag: 150 deg, or less inside B3."""
    b3 = design.physical[2]
    return 150.0 if b3 is None else min(150.0, 0.5 * (b3[1] - b3[0]))


def _drag_values(rate: float, seconds: float, top: float = 150.0) -> np.ndarray:
    """A3 half-widths of a back-and-forth drag: top -> 0.4 top -> top every 4 s (150 -> 60)."""
    t = np.arange(int(rate * seconds)) / rate
    phase = (t / 4.0) % 1.0
    tri = 1.0 - np.abs(2.0 * phase - 1.0)  # 0 -> 1 -> 0
    return np.round(top - 0.6 * top * tri, 1)


def _link_value(k: int, rate: float, base: float = 2.0) -> float:
    """Length of link 2 at event ``k``: base (1 + 0.25 sin t), rounded to the 0.01 step."""
    return round(base * (1.0 + 0.25 * float(np.sin(k / rate))), 2)


def _run_events(submit, values: np.ndarray, rate: float) -> float:
    """Call ``submit(k, half)`` on schedule; return the seconds it overran."""
    start = time.perf_counter()
    late = 0.0
    for k, half in enumerate(values):
        due = start + k / rate
        now = time.perf_counter()
        if now < due:
            time.sleep(due - now)
        else:
            late = max(late, now - due)
        submit(k, float(half))
    return late


def _expected_final(design: gs.Design, drag: str, values: np.ndarray, rate: float) -> gs.Design:
    """The design the last event of the drag asks for."""
    k = len(values) - 1
    if drag in ("link", "both"):
        design = gs.with_link(design, 2, _link_value(k, rate, design.links[1]))
    if drag in ("a3", "both"):
        design = gs.with_artificial(design, 3, (-values[k], values[k]))
    return gs.clamp_design(design)[0]


def _task_file(spec: str, size: int) -> tuple[str, bytes]:
    """A task file's name and bytes: built in (across Fig. 1's WF, near radius 2.1) or read."""
    if spec not in ("points", "path", "area"):
        path = Path(spec)
        return path.name, path.read_bytes()
    if spec == "area":  # an annular sector, half its vertices on each arc
        half = max(2, size // 2)
        t = np.radians(np.linspace(-60.0, 60.0, half))
        ring = np.concatenate([2.05 * np.exp(1j * t), 2.2 * np.exp(1j * t[::-1])])
        xy = np.stack([ring.real, ring.imag], axis=1)
    else:
        t = np.radians(np.linspace(-60.0, 60.0, max(2, size)))
        xy = 2.1 * np.stack([np.cos(t), np.sin(t)], axis=1)
    rows = "\n".join(f"{x!r},{y!r}" for x, y in xy.tolist())
    return f"bench-{spec}.csv", f"# ftws task: {spec}\n{rows}\n".encode()


def bench_viser(
    rate: float,
    seconds: float,
    drag: str,
    design: gs.Design,
    label: str,
    tolerance: bool,
    task: tuple[str, bytes] | None = None,
    frame_processes: int = 0,
) -> gs.WorkerStats:
    import viser

    from ftws.app import Session

    class TimedSession(Session):
        """The app's session, also keeping each published frame's timings."""

        frames: list[tuple[float, float, float]]

        def _publish(self, frame: gs.Frame) -> None:
            super()._publish(frame)
            self.frames.append((frame.engine_s, frame.compute_s, frame.tolerance_s))

    gs.warm_engine_imports()  # as ftws-gui does at its start
    server = viser.ViserServer(host="127.0.0.1", port=_free_port(), verbose=False)
    top = _a3_top(design)
    base = design.links[1]
    TimedSession.frames = []
    session = TimedSession(server, design, frame_processes=frame_processes)
    try:
        assert session.worker.wait_idle(30.0)
        if tolerance:
            session.show_tolerance_map(True)
        _wait_lanes(session)
        for frac in (14 / 15, 0.8, 2 / 3, 1.0):  # warm up (imports, caches)
            session.set_artificial(3, (-frac * top, frac * top))
            session.worker.wait_idle(30.0)
        session.set_artificial(3, design.artificial[2])  # back to the design's A3
        session.worker.wait_idle(30.0)
        checker = session.task.checker.worker
        if task is not None:
            assert session.task.load(*task), session.task.gui_note.content
            assert checker.wait_idle(60.0)
        session.worker.reset_stats()
        checker.reset_stats()
        session.frames.clear()
        nodes0, builds0, hits0 = (
            session.nodes_written,
            session.layer_cache.builds,
            session.layer_cache.hits,
        )

        def submit(k: int, half: float) -> None:
            if drag in ("link", "both"):
                session.set_link(2, _link_value(k, rate, base))
            if drag in ("a3", "both"):
                session.set_artificial(3, (-half, half))

        values = _drag_values(rate, seconds, top)
        load = os.getloadavg()[0]
        cpu0 = time.process_time()
        late = _run_events(submit, values, rate)
        t_last = time.perf_counter()
        assert session.worker.wait_idle(30.0)
        assert checker.wait_idle(60.0)
        settle = time.perf_counter() - t_last
        cpu = time.process_time() - cpu0
        stats = session.stats
        final = session.frame.design if session.frame is not None else None
        assert final == _expected_final(design, drag, values, rate), final
        layer = " with the tolerance map" if tolerance else ""
        lanes = (
            f", {frame_processes} frame process{'es' if frame_processes > 1 else ''}"
            if frame_processes
            else ", no frame process"
        )
        print(
            f"viser server (no browser), {label}, {drag} drag{layer}{lanes}, "
            f"{len(values)} ticks at {rate:g}/s:"
        )
        _report(stats, settle, late, load, cpu, session.frames)
        if frame_processes:
            lanes_used = session._frame_lanes  # type: ignore[attr-defined]
            print(
                f"  computed by the frame processes {sum(lane.frames for lane in lanes_used)} "
                f"of {stats.computations} (of which on the lane's thread instead "
                f"{sum(lane.local_frames for lane in lanes_used)}); core share of the "
                f"process {', '.join(f'{lane.core_share:.2f}' for lane in lanes_used)}; "
                f"results superseded by a newer one {stats.superseded}"
            )
        n = max(1, stats.computations)
        print(
            f"  scene nodes written per update {(session.nodes_written - nodes0) / n:.1f}; "
            f"layer cache: {session.layer_cache.builds - builds0} items built, "
            f"{session.layer_cache.hits - hits0} reused"
        )
        if task is not None:
            _report_task(session, task[0], checker.stats)
        return stats
    finally:
        session.close()
        server.stop()


def _wait_lanes(session: object, timeout: float = 60.0) -> None:
    """Wait until the session's frame processes have started (they start in the background)."""
    lanes = session._frame_lanes  # type: ignore[attr-defined]
    end = time.perf_counter() + timeout
    while not all(lane.ready() for lane in lanes):
        if time.perf_counter() > end:
            raise RuntimeError("the frame processes did not start")
        time.sleep(0.05)


def bench_stub(
    rate: float, seconds: float, drag: str, design: gs.Design, label: str, tolerance: bool
) -> gs.WorkerStats:
    published: list[gs.Frame] = []
    errors: list[str] = []
    cache = gs.LayerCache()  # as a Session has
    worker = gs.LatestWorker(
        lambda request: gs.build_frame(request, cache),
        published.append,
        on_error=lambda r, m: errors.append(m),
    )
    top = _a3_top(design)
    base = design.links[1]
    shown = {**_HIDDEN, "tolerance": tolerance}
    try:
        for frac in (14 / 15, 0.8, 2 / 3, 1.0):  # warm up, as in bench_viser
            d = gs.clamp_design(gs.with_artificial(design, 3, (-frac * top, frac * top)))[0]
            request = gs.UpdateRequest(d, **shown)
            worker.submit(request)
            worker.wait_idle(30.0)
        worker.reset_stats()
        published.clear()
        state = {"design": design}

        def submit(k: int, half: float) -> None:
            d = state["design"]
            if drag in ("link", "both"):
                d = gs.clamp_design(gs.with_link(d, 2, _link_value(k, rate, base)))[0]
                state["design"] = d
                worker.submit(gs.UpdateRequest(d, **shown))
            if drag in ("a3", "both"):
                d = gs.clamp_design(gs.with_artificial(d, 3, (-half, half)))[0]
                state["design"] = d
                worker.submit(gs.UpdateRequest(d, **shown))

        values = _drag_values(rate, seconds, top)
        load = os.getloadavg()[0]
        cpu0 = time.process_time()
        late = _run_events(submit, values, rate)
        t_last = time.perf_counter()
        assert worker.wait_idle(30.0)
        settle = time.perf_counter() - t_last
        cpu = time.process_time() - cpu0
        assert not errors, errors
        assert published[-1].design == _expected_final(design, drag, values, rate)
        layer = " with the tolerance map" if tolerance else ""
        print(
            f"worker + stub sink, {label}, {drag} drag{layer}, {len(values)} ticks at {rate:g}/s:"
        )
        stats = worker.stats
        frames = [(f.engine_s, f.compute_s, f.tolerance_s) for f in published]
        _report(stats, settle, late, load, cpu, frames)
        return stats
    finally:
        worker.close()


def _report(
    stats: gs.WorkerStats,
    settle: float,
    late: float,
    load: float,
    cpu: float,
    frames: list[tuple[float, float, float]],
) -> None:
    ms = 1e3
    print("  fill meshes by earcut (ftws.gui.meshes.mesh_from_geometry, method='auto')")
    print(
        f"  load average {load:.2f} at the start ({os.cpu_count()} cores); process CPU "
        f"{ms * cpu / max(1, stats.computations):.1f} ms per update (less sensitive to load)"
    )
    print(f"  events {stats.events}, computations {stats.computations}, dropped {stats.dropped}")
    print(
        f"  latency (oldest answered event -> scene and readout sent): median "
        f"{ms * stats.median_latency():.1f} ms, p95 {ms * stats.p95_latency():.1f} ms, "
        f"max {ms * max(stats.latency_s):.1f} ms"
    )
    print(
        f"  latency (newest event -> sent): median "
        f"{ms * gs.percentile(stats.newest_latency_s, 50):.1f} ms, p95 "
        f"{ms * gs.percentile(stats.newest_latency_s, 95):.1f} ms"
    )
    engine = [e for e, _, _ in frames]
    convert = [c - e - t for e, c, t in frames]
    tolerance = [t for _, _, t in frames]
    print(
        f"  per update, median (p95): compute {ms * gs.percentile(stats.compute_s, 50):.1f} "
        f"({ms * gs.percentile(stats.compute_s, 95):.1f}) ms = ftws.compute "
        f"{ms * gs.percentile(engine, 50):.1f} ({ms * gs.percentile(engine, 95):.1f}) ms + "
        f"conversion {ms * gs.percentile(convert, 50):.1f} "
        f"({ms * gs.percentile(convert, 95):.1f}) ms + tolerance map "
        f"{ms * gs.percentile(tolerance, 50):.1f} ({ms * gs.percentile(tolerance, 95):.1f}) ms; "
        "push (scene + readout) "
        f"{ms * gs.percentile(stats.publish_s, 50):.1f} "
        f"({ms * gs.percentile(stats.publish_s, 95):.1f}) ms"
    )
    print(
        f"  idle {ms * settle:.1f} ms after the last event (nothing queued behind the drag); "
        f"event schedule overran by at most {ms * late:.1f} ms"
    )


def _report_task(session: object, name: str, stats: gs.WorkerStats) -> None:
    ms = 1e3
    view = session.task.view  # type: ignore[attr-defined]
    frame = session.frame  # type: ignore[attr-defined]
    assert view is not None and view.request.workspace is frame.workspace  # the last frame's
    print(
        f"  task {name} ({view.draft.kind}, {len(view.draft)} vertices; last: "
        f"{'ok' if view.ok else 'not ok'}): {stats.computations} checks for "
        f"{stats.events} frames; check median {ms * gs.percentile(stats.compute_s, 50):.1f} ms "
        f"(p95 {ms * gs.percentile(stats.compute_s, 95):.1f}); frame -> task readout sent "
        f"median {ms * stats.median_latency():.1f} ms, p95 {ms * stats.p95_latency():.1f} ms"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rate", type=float, default=50.0, help="events per second")
    parser.add_argument("--seconds", type=float, default=10.0, help="length of the drag")
    parser.add_argument(
        "--drag",
        choices=("a3", "link", "both"),
        default="a3",
        help="what to drag: the A3 range, the length of link 2, or both at once",
    )
    parser.add_argument("--links", action="store_true", help="same as --drag both")
    parser.add_argument("--map", action="store_true", help="with the tolerance-map layer on")
    parser.add_argument(
        "--task", help="load a task first: points, path, area (built in) or a CSV/GeoJSON file"
    )
    parser.add_argument(
        "--task-size", type=int, default=20, help="vertices of a built-in task (default 20)"
    )
    parser.add_argument("--stub", action="store_true", help="also run with a stub sink")
    parser.add_argument("--stub-only", action="store_true", help="only run with a stub sink")
    parser.add_argument(
        "--physical",
        action="store_true",
        help="drag the Kinova-joint arm and the paper robot with B = +-170 instead of Fig. 1",
    )
    parser.add_argument(
        "--frame-processes",
        type=int,
        default=DEFAULT_FRAME_PROCESSES,
        metavar="N",
        help="frame processes of the session, as ftws-gui's option (default: %(default)s, "
        "what ftws-gui uses here; 0 to compare with the worker thread alone)",
    )
    args = parser.parse_args()
    drag = "both" if args.links else args.drag
    task = None if args.task is None else _task_file(args.task, args.task_size)
    designs = PHYSICAL_DESIGNS if args.physical else {"paper Fig. 1": gs.PRESETS["Fig. 1"]}
    for label, design in designs.items():
        if not args.stub_only:
            bench_viser(
                args.rate, args.seconds, drag, design, label, args.map, task, args.frame_processes
            )
        if args.stub or args.stub_only:
            bench_stub(args.rate, args.seconds, drag, design, label, args.map)


if __name__ == "__main__":
    main()
