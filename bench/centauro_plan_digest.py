"""A digest of the centauro planner's plans on a grid of boxes, to check that a speed-up of the
planner changes no plan, not even by one bit of a float: per case the sha256 of the repr of the
plan's primitives, actions and reason (or of the UserError message), then one digest of all.

The grid: depths 0.08-1.8 m, widths 0.4-1.3 m, heights 0.03-0.32 m (drive over, StepOver,
StepOn/StepDown, all four on top, drive around, no plan), three yaws, a detour possible only
for some, with StepOver, StepOn, DriveAround or Reshape disabled on some boxes, and start
angles off the home ones on a few.

Usage: PYTHONPATH=CHECKOUT python bench/centauro_plan_digest.py > FILE; diff two such files.
"""

import hashlib
import itertools
import sys
import time

from legbot.errors import UserError
from legbot.methods.centauro_plan import Geometry, PlannerParams, plan_crossing
from legbot.perception.segmentation import Box
from legbot.robots import load_robot

DEPTHS = (0.08, 0.12, 0.2, 0.3, 0.4, 0.55, 0.75, 1.1, 1.5, 1.8)
WIDTHS = (0.4, 0.6, 0.8, 1.0, 1.3)
HEIGHTS = (0.03, 0.08, 0.12, 0.15, 0.19, 0.23, 0.27, 0.32)
YAWS = (0.0, -10.0, 7.0)
DISABLED = ((), ("StepOver",), ("StepOn",), ("DriveAround",), ("Reshape",), ("StepOver", "DriveAround"))


def cases():
    """(label, box, disabled primitives, detour possible, start angle offset (rad)) of the grid."""
    out = []
    for k, (d, w, h) in enumerate(itertools.product(DEPTHS, WIDTHS, HEIGHTS)):
        box = Box(d, w, h, (2.0, 0.1), YAWS[k % 3], h, 200)
        out.append((f"{d}x{w}x{h}", box, (), k % 4 != 0, 0.0))
        if k % 5 == 0:
            disabled = DISABLED[1 + (k // 5) % (len(DISABLED) - 1)]
            out.append((f"{d}x{w}x{h}-no{'+'.join(disabled)}", box, disabled, k % 3 != 0, 0.0))
        if k % 23 == 0:
            out.append((f"{d}x{w}x{h}-q", box, (), True, (0.03, -0.05)[k % 2]))
    return out


def digest(value):
    """The sha256 (hex) of ``repr(value)``."""
    return hashlib.sha256(repr(value).encode()).hexdigest()


def main():
    """Print one digest per case and the overall digest (the CPU time to stderr)."""
    geometry, params = Geometry(load_robot("centauro")), PlannerParams()
    geometry.precompute(params)
    total, started = hashlib.sha256(), time.process_time()
    for label, box, disabled, around, offset in cases():
        start_q = None
        if offset:
            start_q = {n: tuple(float(a) + (offset if j == 1 else offset / 2 if j == 2 else 0.0)
                                for j, a in enumerate(q)) for n, q in geometry.home_q.items()}
        try:
            plan = plan_crossing(box, geometry, params, disabled, lambda: around, start_q)
            line = digest((plan.primitives, plan.actions, plan.reason))
            kind = next((p for p in plan.primitives if p.startswith("Step")), plan.primitives[0])
        except UserError as error:
            line, kind = digest(str(error)), "UserError"
        total.update(line.encode())
        print(f"{label:40s} {kind:12s} {line}")
    print(f"overall {total.hexdigest()}")
    print(f"{time.process_time() - started:.1f} s CPU", file=sys.stderr)  # not part of the digest


if __name__ == "__main__":
    main()
