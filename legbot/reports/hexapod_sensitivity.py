"""Calibration, sensitivity and lost-distance tables of the tactile hexapod (issue 13).

Reads a `legbot sweep` directory of the calibration cells (low density, 1 m, both gaits, both
height classes, blind and method; Fig. 16) with an optional ``variant`` axis
(scenarios/hexapod/sweep-sensitivity.yaml, sweep-calibration.yaml) and writes Markdown:

* per variant: the blind and method errors over the four cells, and their change from the
  reference variant (the sensitivity table);
* per cell of one variant: blind mean |dx|, |dy|, |dyaw| beside Fig. 16's (the calibration table);
* the lost distance split by cause (legbot.analysis.encounters), blind and method.

Usage: ``python -m legbot.reports.hexapod_sensitivity SWEEP_DIR [--variant NAME] [--out FILE]``.
"""

import argparse
import pathlib

import numpy as np

from legbot.analysis import paper_values as paper
from legbot.analysis.encounters import CATEGORIES, encounter_breakdown
from legbot.sweep import load_sweep, plan_runs, summary_rows

GAIT, HEIGHT, ENABLED = "controller.params.gait", "height", "controller.params.enabled"
FINISHED = ("finished", "goal")  # an interrupted or cut-off run is not a result
CELLS = [(g, h) for g in ("wave", "tripod") for h in ("small", "large")]


def sweep_rows(sweep_file, sweep_dir):
    """Summary rows (legbot.sweep.summary_rows) of the runs of ``sweep_file`` logged in ``sweep_dir``."""
    runs = [run for run in plan_runs(load_sweep(sweep_file), sweep_dir) if run.log_path.exists()]
    rows = summary_rows(runs, {})
    return [r for r in rows if not r.get("error") and r.get("final_error.distance_m") is not None
            and r.get("status") in FINISHED]


def _mean(values):
    return float(np.mean(values)) if len(values) else float("nan")


def cell_errors(rows):
    """{(variant, gait, height, enabled): {dx, dy, dyaw, dist (mean abs, cm / deg), n}}."""
    groups = {}
    for r in rows:
        key = (r.get("variant", "shipped"), r[GAIT], r[HEIGHT], bool(r[ENABLED]))
        groups.setdefault(key, []).append(r)
    return {key: {"dx": _mean([abs(r["final_error.dx_m"]) * 100 for r in group]),
                  "dy": _mean([abs(r["final_error.dy_m"]) * 100 for r in group]),
                  "dyaw": _mean([abs(r["final_error.dyaw_deg"]) for r in group]),
                  "dist": _mean([r["final_error.distance_m"] * 100 for r in group]), "n": len(group)}
            for key, group in groups.items()}


def _num(value, spec=".1f"):
    """``value`` formatted, or "-" when it is NaN (a sweep without method or blind runs)."""
    return "-" if np.isnan(value) else format(value, spec)


def variant_summary(cells, variant):
    """Means over the four calibration cells of one variant: blind |dx|, blind and method distance
    error (cm), the method / blind ratio and the largest blind |dx| / paper |dx| over the cells."""
    blind = [cells[(variant, g, h, False)] for g, h in CELLS if (variant, g, h, False) in cells]
    method = [cells[(variant, g, h, True)] for g, h in CELLS if (variant, g, h, True) in cells]
    ratios = [cells[(variant, g, h, False)]["dx"] / paper.HEXAPOD_BASELINE_LOW_1M[(g, h)][0]
              for g, h in CELLS if (variant, g, h, False) in cells]
    out = {"blind_dx": _mean([c["dx"] for c in blind]), "blind": _mean([c["dist"] for c in blind]),
           "method": _mean([c["dist"] for c in method]), "runs": sum(c["n"] for c in blind + method),
           "worst_dx_ratio": max(ratios, default=float("nan"))}
    out["ratio"] = out["method"] / out["blind"] if out["blind"] else float("nan")
    return out


def sensitivity_table(cells, reference="shipped"):
    """Markdown: one row per variant, its four-cell means and the change from ``reference``."""
    variants = list(dict.fromkeys(key[0] for key in cells))
    ref = variant_summary(cells, reference) if reference in variants else None
    lines = ["| variant | runs | blind mean abs dx (cm) | blind error (cm) | method error (cm) | change blind | "
             "change method | method / blind | worst blind dx / paper |", "|---|---|---|---|---|---|---|---|---|"]
    for variant in variants:
        s = variant_summary(cells, variant)
        change_b = _num(s["blind"] - ref["blind"], "+.1f") if ref else "-"
        change_m = _num(s["method"] - ref["method"], "+.1f") if ref else "-"
        lines.append(f"| {variant} | {s['runs']} | {_num(s['blind_dx'])} | {_num(s['blind'])} | {_num(s['method'])} | "
                     f"{change_b} | {change_m} | {_num(s['ratio'], '.2f')} | {_num(s['worst_dx_ratio'], '.2f')} |")
    return "\n".join(lines)


def target_table(cells, factor=1.5):
    """Markdown: per variant, each cell's blind mean |dx| and its ratio to Fig. 16's, and how many of
    the four cells lie within ``factor`` of the paper (issue 13's calibration target)."""
    variants = list(dict.fromkeys(key[0] for key in cells))
    lines = ["| variant | runs | " + " | ".join(f"{g} {h}: blind abs dx (cm), x paper" for g, h in CELLS)
             + f" | cells within {factor}x |", "|---|---|" + "---|" * (len(CELLS) + 1)]
    for variant in variants:
        blind = {(g, h): cells[(variant, g, h, False)] for g, h in CELLS if (variant, g, h, False) in cells}
        ratios = {cell: c["dx"] / paper.HEXAPOD_BASELINE_LOW_1M[cell][0] for cell, c in blind.items()}
        text = [f"{blind[cell]['dx']:.1f}, {ratios[cell]:.2f}" if cell in blind else "-" for cell in CELLS]
        within = sum(1 / factor <= r <= factor for r in ratios.values())
        lines.append(f"| {variant} | {sum(c['n'] for c in blind.values())} | " + " | ".join(text)
                     + f" | {within} of {len(blind)} |")
    return "\n".join(lines)


def calibration_table(cells, variant):
    """Markdown: the blind low-density 1 m cells of ``variant`` beside Fig. 16 (mean abs values)."""
    lines = ["| gait | height | runs | ours abs dx, dy (cm), dyaw (deg) | paper abs dx, dy (cm), dyaw (deg) | "
             "dx ours / paper | method error (cm) |", "|---|---|---|---|---|---|---|"]
    for gait, height in CELLS:
        blind, method = cells.get((variant, gait, height, False)), cells.get((variant, gait, height, True))
        if blind is None:
            continue
        dx, dy, dyaw = paper.HEXAPOD_BASELINE_LOW_1M[(gait, height)]
        m = f"{method['dist']:.1f} (n={method['n']})" if method else "-"
        lines.append(f"| {gait} | {height} | {blind['n']} | {blind['dx']:.1f}, {blind['dy']:.1f}, {blind['dyaw']:.1f} | "
                     f"{dx}, {dy}, {dyaw} | {blind['dx'] / dx:.2f} | {m} |")
    return "\n".join(lines)


def breakdown_table(rows, variant):
    """Markdown: lost distance per run by cause (cm) and per-encounter numbers, blind and method."""
    lines = ["| runs | n | lost per run (cm) | " + " | ".join(CATEGORIES) + " | encounters per run | "
             "lost per encounter (cm) | abs dyaw per encounter (deg) | encounter duration (s) | "
             "encounters mainly on top / blocked |",
             "|---|---|---|" + "---|" * len(CATEGORIES) + "---|---|---|---|---|"]
    for enabled in (False, True):
        chosen = [r for r in rows if r.get("variant", "shipped") == variant and bool(r[ENABLED]) == enabled]
        results = [encounter_breakdown(r["log"]) for r in chosen]
        if not results:
            continue
        encounters = [e for res in results for e in res["encounters"]]
        by = [_mean([res["by_category_m"][c] * 100 for res in results]) for c in CATEGORIES]
        main = [e["main"] for e in encounters]
        lines.append(f"| {'method' if enabled else 'blind'} | {len(results)} | "
                     f"{_mean([res['deficit_m'] * 100 for res in results]):.1f} | "
                     + " | ".join(f"{v:.1f}" for v in by)
                     + f" | {len(encounters) / len(results):.1f} | {_mean([e['lost_m'] * 100 for e in encounters]):.1f} | "
                       f"{_mean([abs(e['dyaw_deg']) for e in encounters]):.1f} | "
                       f"{_mean([e['t1'] - e['t0'] for e in encounters]):.1f} | "
                       f"{main.count('foot_on_top')} / {main.count('leg_blocked')} |")
    return "\n".join(lines)


def main(argv=None):
    """Print (or write to --out) the three tables of a calibration-cell sweep."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep_file")
    parser.add_argument("sweep_dir")
    parser.add_argument("--variant", default="shipped", help="variant of the calibration and breakdown tables")
    parser.add_argument("--reference", default="shipped", help="variant the changes are measured from")
    parser.add_argument("--out")
    args = parser.parse_args(argv)
    rows = sweep_rows(args.sweep_file, args.sweep_dir)
    cells = cell_errors(rows)
    text = (f"## Sensitivity (four calibration cells, change from `{args.reference}`)\n\n"
            f"{sensitivity_table(cells, args.reference)}\n\n"
            f"## Blind |dx| per cell against Fig. 16 (target: within 1.5x)\n\n{target_table(cells)}\n\n"
            f"## Calibration cells, variant `{args.variant}` (Fig. 16)\n\n{calibration_table(cells, args.variant)}\n\n"
            f"## Lost distance by cause, variant `{args.variant}` (cm per run)\n\n{breakdown_table(rows, args.variant)}\n")
    if args.out:
        pathlib.Path(args.out).write_text(text)
    print(text)


if __name__ == "__main__":
    main()
