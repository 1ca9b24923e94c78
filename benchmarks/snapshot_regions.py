"""Write or compare a snapshot of every region of bench_compute.py's robots, to the last bit.

A speed change must not move the mathematics: take a snapshot before it,
another after, and compare. For each of the benchmark's robots (Fig. 1,
Fig. 2(a), B = +-170 deg, the Kinova arm, the random robots with and
without physical limits, the same fixed seed) and each region, the snapshot
keeps the area (as a hex float), the polygon's area and a hash of its WKB,
the components, ``n_pieces``, ``exact_area`` and every boundary piece
(parameters as hex floats, orientation, family). The comparison prints
every region that differs, which fields, and the area's relative change.

    python benchmarks/snapshot_regions.py write before.json [--robots 20] [--physical-robots 60]
    python benchmarks/snapshot_regions.py compare before.json after.json

To snapshot another commit, run ``write`` with ``PYTHONPATH=<its checkout>/src``
(bench_compute.py's baselines are checked out in ``/tmp/ftws-baseline-<rev>``).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_compute import robot_cases  # noqa: E402


def snapshot(n_free: int, n_physical: int) -> dict[str, dict[str, dict[str, object]]]:
    """Every region of every benchmark robot, exactly, by robot and region name."""
    import ftws
    from ftws.robot import Robot
    from ftws.workspace import clear_cache

    out: dict[str, dict[str, dict[str, object]]] = {}
    for name, c in robot_cases(n_free, n_physical).items():
        robot = Robot.from_degrees(c["links"], c["artificial"], c["physical"], c["failures"])
        clear_cache()
        ws = ftws.compute_robot(robot)
        out[name] = {
            region_name: {
                "area": float(r.area).hex(),
                "polygon_area": float(r.geometry.area).hex(),
                "polygon_wkb_sha1": hashlib.sha1(r.geometry.wkb).hexdigest(),
                "components": r.components,
                "n_pieces": r.n_pieces,
                "exact_area": r.exact_area,
                "pieces": [
                    [float(bp.piece.ta).hex(), float(bp.piece.tb).hex(), bp.orientation, bp.family]
                    for bp in r.boundary
                ],
            }
            for region_name, r in ws.regions.items()
        }
    return out


def compare(a: dict, b: dict) -> int:
    """Print the regions that differ between two snapshots; return how many."""
    differ = 0
    for robot in sorted(set(a) | set(b)):
        for name in sorted(set(a.get(robot, {})) | set(b.get(robot, {}))):
            x, y = a.get(robot, {}).get(name), b.get(robot, {}).get(name)
            if x == y:
                continue
            differ += 1
            if x is None or y is None:
                print(f"{robot} {name}: only in {'the second' if x is None else 'the first'}")
                continue
            fields = [k for k in x if x[k] != y.get(k)]
            ax, ay = float.fromhex(x["area"]), float.fromhex(y["area"])
            rel = abs(ax - ay) / max(abs(ax), 1e-300)
            print(f"{robot} {name}: {', '.join(fields)} differ; area {ax!r} -> {ay!r} ({rel:.2e})")
    total = sum(len(v) for v in a.values())
    print(f"{differ} of {total} regions differ")
    return differ


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    write = sub.add_parser("write", help="snapshot this ftws into a JSON file")
    write.add_argument("path")
    write.add_argument("--robots", type=int, default=20, help="random robots, no physical")
    write.add_argument("--physical-robots", type=int, default=60, help="... with physical")
    cmp_ = sub.add_parser("compare", help="compare two snapshots (exit status 1 if they differ)")
    cmp_.add_argument("first")
    cmp_.add_argument("second")
    args = parser.parse_args()
    if args.command == "write":
        data = snapshot(args.robots, args.physical_robots)
        Path(args.path).write_text(json.dumps(data, indent=0, sort_keys=True))
        print(f"{sum(len(v) for v in data.values())} regions of {len(data)} robots -> {args.path}")
        return
    first = json.loads(Path(args.first).read_text())
    second = json.loads(Path(args.second).read_text())
    sys.exit(1 if compare(first, second) else 0)


if __name__ == "__main__":
    main()
