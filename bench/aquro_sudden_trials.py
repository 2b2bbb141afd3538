"""AQuRo sudden-obstacle trials (paper, Avoiding a Sudden Obstacle / Fig. 13B): a 3 x 3 x 2 cm
block appears a third of the way through a fore paw's flight (legbot.analysis.redirects.
FLIGHT_FRACTION: the paper's 0.1 s into a swing of more than 0.21 s), on its intended foothold
or 2 cm further ahead, for several swings of LF and RF and several seeds; prints a table of the
redirect latencies and names every trial that is not redirected to a clear foothold in 0.11 s.

Each seed's blind run (no ToF map) gives, for each chosen swing, the paw's planned flight (the
``flight_s`` of its swing_start decision) and the controller's predicted foothold (the
``landing`` of the controller state, the paper's green ball) when the block appears; a trial
then runs the ToF scenario with the same seed and the block there. Usage (about 0.5 CPU min
per trial):

    PYTHONPATH=. nice -n 5 python bench/aquro_sudden_trials.py [--seeds 0 1] [--swings 3] [--fraction F] [--jobs 2] [--out DIR] [--reuse]
"""

import argparse
import math
import multiprocessing
import pathlib
import tempfile

import numpy as np

from legbot.analysis.analyze import analyze
from legbot.analysis.redirects import FLIGHT_FRACTION, swing_aims
from legbot.recording.reader import open_log
from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario

SCENARIOS = pathlib.Path(__file__).resolve().parents[1] / "scenarios" / "aquro"
STRIDE = 0.16  # m, as scenarios/aquro/sudden-obstacle.yaml
BLOCK = [0.03, 0.03, 0.02]  # m
OFFSETS = (0.0, 0.02)  # m ahead of the aim
LATENCY_S = 0.11  # the paper's redirect time
AFTER_S = 1.5  # s simulated after the appearance: the redirected paw lands and the next swings follow


def trial(job):
    """Run one trial; its row: latency of the first redirect of the swinging leg after the
    block appeared (None without one), whether it lands clear, the other redirects (other legs,
    later swings, or before the appearance) and how the run ended (a fall fails the trial)."""
    seed, leg, swing, ahead, out, reuse = job
    x = swing["aim"][0] + ahead * math.cos(swing["yaw"])
    y = swing["aim"][1] + ahead * math.sin(swing["yaw"])
    log = pathlib.Path(out) / f"s{seed}-{leg}-{swing['lift']:.2f}-{int(ahead * 100)}cm.mcap"
    overrides = [f"seed={seed}", f"duration_s={swing['appear'] + AFTER_S:.3f}",
                 f"controller.params.step_length_m={STRIDE}",
                 f"obstacles=[{{type: box, position: [{x:.4f}, {y:.4f}], size: {BLOCK}, appear_at_s: {swing['appear']}}}]"]
    if not (reuse and log.exists()):
        run_scenario(load_scenario(SCENARIOS / "tof-base.yaml", overrides), log)
    result = analyze(log).to_json()
    found = result["swing_redirects"] or {"redirects": []}
    mine = [r for r in found["redirects"] if r["leg"] == leg and r["latency_s"] is not None]
    false = [r for r in found["redirects"] if r not in mine[:1]]
    return {"seed": seed, "leg": leg, "start": swing["start"], "lift": swing["lift"], "land": swing["land"],
            "appear": swing["appear"], "ahead": ahead,
            "latency": mine[0]["latency_s"] if mine else None, "clear": bool(mine and mine[0]["clear"]),
            "false": len(false), "end": result["status"], "end_t": result["duration_s"], "log": str(log)}


def main():
    """Blind runs, trials, and the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    ap.add_argument("--swings", type=int, default=3, help="swings per fore leg starting after 2.5 s")
    ap.add_argument("--fraction", type=float, default=FLIGHT_FRACTION,
                    help="the block appears this fraction of the paw's flight after its lift-off")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=None, help="directory for the logs (default: a temporary one)")
    ap.add_argument("--reuse", action="store_true", help="analyse the logs already in --out instead of re-running them")
    args = ap.parse_args()
    out = pathlib.Path(args.out or tempfile.mkdtemp(prefix="aquro-sudden-"))
    out.mkdir(parents=True, exist_ok=True)
    jobs = []
    for seed in args.seeds:
        blind = out / f"blind-s{seed}.mcap"
        if not (args.reuse and blind.exists()):
            run_scenario(load_scenario(SCENARIOS / "base.yaml", [f"seed={seed}", "duration_s=11",
                                                                  f"controller.params.step_length_m={STRIDE}"]), blind)
        for leg in ("LF", "RF"):
            jobs += [(seed, leg, s, ahead, str(out), args.reuse) for s in swing_aims(open_log(blind), leg, 2.5, args.swings, args.fraction)
                     for ahead in OFFSETS]
    with multiprocessing.Pool(args.jobs) as pool:
        rows = pool.map(trial, jobs, chunksize=1)
    print("| seed | leg | swing start s | flight s | block | appears s | appear -> landing s | latency s | clear | run end | other redirects |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        latency = "none" if r["latency"] is None else f"{r['latency']:.3f}"
        print(f"| {r['seed']} | {r['leg']} | {r['start']:.3f} | {r['lift']:.3f}-{r['land']:.3f} | "
              f"{'on aim' if r['ahead'] == 0 else '+2 cm'} | {r['appear']:.3f} | {r['land'] - r['appear']:.3f} | "
              f"{latency} | {'yes' if r['clear'] else '-'} | {r['end']} at {r['end_t']:.2f} s | {r['false']} |")
    redirected = [r for r in rows if r["latency"] is not None and r["latency"] <= LATENCY_S and r["clear"]]
    met = [r for r in redirected if r["end"] != "fall"]
    latencies = np.array([r["latency"] for r in redirected])
    print(f"\n{len(redirected)} of {len(rows)} trials redirected to a clear foothold within {LATENCY_S} s"
          + (f" (latency {latencies.min():.3f}-{latencies.max():.3f} s, median {np.median(latencies):.3f})" if len(redirected) else "")
          + f", {len(met)} of them without a fall in the {AFTER_S} s after the appearance; other redirects "
          + f"{sum(r['false'] for r in rows)}; block at {args.fraction:.3f} of the flight; logs in {out}")
    for r in rows:
        if r not in met:
            print(f"FAILED: seed {r['seed']} {r['leg']} swing {r['start']:.3f} s, block {r['ahead'] * 100:.0f} cm ahead: "
                  f"latency {r['latency']}, clear {r['clear']}, {r['end']} at {r['end_t']:.2f} s ({r['log']})")


if __name__ == "__main__":
    main()
