"""Why a point is, or is not, failure tolerant: verdicts, manifolds and the failure what-if.

For the paper's robot (Fig. 1: L = [1, 2, 1], A = [+-11, +-100, +-150] degrees,
F = {1, 2, 3}) this takes one point inside WF and one in W0 but outside WF,
and prints for each: the self-motion manifolds of the point (their number,
closed or open, and how much of them lies inside the artificial limits), the
verdict for every region with its reason, the lock angles of each A_i that
defeat the point, and, for the middle of the first such range, what the arm
can still do after its joint locks there (the closest point it reaches).

Run ``python examples/05_why_not_failure_tolerant.py``.
"""

from __future__ import annotations

import math

import numpy as np

import ftws
from ftws.gui import manifold_segments

LINKS = (1.0, 2.0, 1.0)
ARTIFICIAL = [(-11, 11), (-100, 100), (-150, 150)]
POINTS = {"inside WF": (0.0, 2.1), "in W0, outside WF": (3.7, 1.3)}


def main() -> dict[str, dict[str, object]]:
    """Print the explanation of each point; return it as data (for the smoke test)."""
    ws = ftws.compute(links=LINKS, artificial=ARTIFICIAL)
    out: dict[str, dict[str, object]] = {}
    for label, point in POINTS.items():
        manifolds = ftws.preimage(LINKS, point)
        _, inside = manifold_segments(manifolds, ws.robot.artificial, links=LINKS)
        why = ws.explain(point)
        print(f"Point {point} ({label})")
        kinds = ", ".join("closed" if m.closed else "open" for m in manifolds)
        share = float(inside.mean()) if len(inside) else 0.0
        print(f"  {len(manifolds)} self-motion manifold(s) ({kinds}); {share:.0%} inside C_A")
        defeats: dict[str, object] = {}
        for name, verdict in why.items():
            mark = "in " if verdict.member else "out"
            print(f"  {name} {mark}  {verdict.reason}")
            if verdict.uncovered_locks:
                lo, hi = verdict.uncovered_locks[0]  # radians
                joint = ftws.names.locked_joint(name)
                w = ftws.what_if(ws.robot, point, joint, (lo + hi) / 2, np.zeros(3))
                print(f"      what if: {w.message}")
                lock_deg = math.degrees((lo + hi) / 2)
                defeats[name] = {"lock_deg": lock_deg, "reached": w.reached, "gap": w.distance}
        out[label] = {
            "manifolds": len(manifolds),
            "members": {name: v.member for name, v in why.items()},
            "defeats": defeats,
        }
        print()
    return out


if __name__ == "__main__":
    main()
