"""The centauro planner's plans on a grid of boxes, to compare two checkouts: run it with each
checkout on PYTHONPATH, writing a JSON file each, then compare them (primitives, reason and
exception text exactly; action numbers within 1e-9 m).

Usage: PYTHONPATH=CHECKOUT python bench/centauro_plan_grid.py --out FILE.json
       python bench/centauro_plan_grid.py --compare MAIN.json MINE.json
"""

import argparse
import dataclasses
import itertools
import json
import math
import sys
import time

BOXES = {"A": (0.20, 1.0, 0.15), "B": (0.40, 1.0, 0.15), "C": (1.50, 0.8, 0.15), "D": (0.15, 0.45, 0.19)}
DEPTHS = (0.08, 0.15, 0.22, 0.3, 0.45, 0.7, 1.1, 1.6, 2.2)
WIDTHS = (0.5, 0.7, 0.85, 1.2)
HEIGHTS = (0.04, 0.09, 0.13, 0.17, 0.21, 0.25, 0.31)


def cases():
    """(label, (depth, width, height, yaw_deg), disabled primitives, start_q offset rad) of the grid:
    the shipped A-D, sizes of our own (drive, over, on, long, narrow, too tall), a few yaws,
    disabled primitives and start angles off the home ones."""
    out = [(name, (*size, 0.0), (), 0.0) for name, size in BOXES.items()]
    for k, (d, w, h) in enumerate(itertools.product(DEPTHS, WIDTHS, HEIGHTS)):
        if k % 2 == 0 or w >= 0.85:  # every other narrow box
            out.append((f"g{k}", (d, w, h, (-10.0, 0.0, 7.0)[k % 3]), (), 0.0))
    for name in ("A", "B", "C"):
        out.append((f"{name}-noover", (*BOXES[name], 0.0), ("StepOver",), 0.0))
        out.append((f"{name}-noaround", (*BOXES[name], 0.0), ("DriveAround",), 0.0))
        for offset in (0.03, -0.05, 0.12):
            out.append((f"{name}-q{offset}", (*BOXES[name], 0.0), (), offset))
    out.append(("D-noaround", (*BOXES["D"], 0.0), ("DriveAround",), 0.0))
    out.append(("tall-noaround", (0.3, 0.5, 0.4, 0.0), ("DriveAround",), 0.0))
    return out


def _plain(value):
    """JSON-able form of an action field."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in sorted(value.items())}
    if isinstance(value, (tuple, list)):
        return [_plain(v) for v in value]
    if isinstance(value, float) or type(value).__name__.startswith("float"):
        return float(value)
    return value


def run(out_path):
    """Plan every case and write the results (and the CPU time of each) to ``out_path``."""
    from legbot.errors import UserError
    from legbot.methods.centauro_plan import Geometry, PlannerParams, plan_crossing
    from legbot.perception.segmentation import Box
    from legbot.robots import load_robot

    geometry, params = Geometry(load_robot("centauro")), PlannerParams()
    geometry.precompute(params)
    results = {}
    for label, (d, w, h, yaw), disabled, offset in cases():
        box = Box(d, w, h, (2.0, 0.1), yaw, h, 200)
        start_q = None
        if offset:
            start_q = {n: tuple(float(a) + (offset if j == 1 else offset / 2 if j == 2 else 0.0)
                                for j, a in enumerate(q)) for n, q in geometry.home_q.items()}
        started = time.process_time()
        try:
            plan = plan_crossing(box, geometry, params, disabled, lambda: w < 0.6, start_q)
            result = {"primitives": plan.primitives, "reason": plan.reason,
                      "actions": [_plain(dataclasses.asdict(a)) for a in plan.actions]}
        except UserError as error:
            result = {"error": str(error)}
        result["cpu_ms"] = (time.process_time() - started) * 1e3
        results[label] = result
    with open(out_path, "w") as handle:
        json.dump(results, handle, indent=0)
    print(f"{len(results)} cases, {sum(r['cpu_ms'] for r in results.values()):.0f} ms CPU -> {out_path}")


def _differ(a, b, where):
    """The first difference of two JSON values (numbers within 1e-9), or None."""
    if isinstance(a, float) or isinstance(b, float):
        ok = isinstance(a, (int, float)) and isinstance(b, (int, float)) and math.isclose(a, b, rel_tol=0, abs_tol=1e-9)
        return None if ok else f"{where}: {a!r} != {b!r}"
    if isinstance(a, dict) and isinstance(b, dict):
        if sorted(a) != sorted(b):
            return f"{where}: keys {sorted(a)} != {sorted(b)}"
        return next((d for k in a if (d := _differ(a[k], b[k], f"{where}.{k}"))), None)
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return f"{where}: {len(a)} != {len(b)} items"
        return next((d for k, (x, y) in enumerate(zip(a, b)) if (d := _differ(x, y, f"{where}[{k}]"))), None)
    return None if a == b else f"{where}: {a!r} != {b!r}"


def compare(main_path, mine_path):
    """Exit 1 unless both files hold the same plans; print the CPU times."""
    main, mine = (json.load(open(path)) for path in (main_path, mine_path))
    bad = 0
    for label in main:
        a, b = dict(main[label]), dict(mine.get(label, {}))
        ta, tb = a.pop("cpu_ms", 0), b.pop("cpu_ms", 0)
        problem = _differ(a, b, label)
        if problem:
            bad += 1
            print("DIFFERS", problem[:300])
        elif label in BOXES:
            print(f"{label}: {ta:.1f} -> {tb:.1f} ms CPU")
    kinds = {}
    for r in main.values():
        kind = "error" if "error" in r else r["primitives"][1] if len(r["primitives"]) > 1 else r["primitives"][0]
        kinds[kind] = kinds.get(kind, 0) + 1
    total = [sum(r["cpu_ms"] for r in f.values()) for f in (main, mine)]
    print(f"{len(main)} cases {kinds}: {bad} differ; total {total[0]:.0f} -> {total[1]:.0f} ms CPU")
    return 1 if bad or len(main) != len(mine) else 0


def main():
    """Write or compare."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out")
    parser.add_argument("--compare", nargs=2)
    args = parser.parse_args()
    if args.compare:
        sys.exit(compare(*args.compare))
    run(args.out)


if __name__ == "__main__":
    main()
