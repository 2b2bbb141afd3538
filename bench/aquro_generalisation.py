"""AQuRo CPG on S_STIM ramps, seeds and injuries that no shipped scenario uses (issue 9, done-when
line 1): each variant is scenarios/aquro/ramp.yaml with overrides; prints a table of the run's end
(timeout = no fall), the gait segments found from its log (legbot.analysis.gaits) and the
progress. Usage (about 0.5 CPU min per 40 s run):

    PYTHONPATH=. nice -n 5 python bench/aquro_generalisation.py [--jobs 2] [--out DIR] [--only NAME ...]
"""

import argparse
import multiprocessing
import pathlib
import tempfile

from legbot.analysis.gaits import analyze_gaits
from legbot.recording.reader import open_log
from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario

RAMP = pathlib.Path(__file__).resolve().parents[1] / "scenarios" / "aquro" / "ramp.yaml"
VARIANTS = {  # name -> overrides of ramp.yaml
    "slope 1/900": ["duration_s=32", "controller.params.stimulus={start: 0.0, per_step: 0.00111111, max: 4.0}"],
    "slope 1/1500": ["duration_s=50", "controller.params.stimulus={start: 0.0, per_step: 0.00066667, max: 4.0}"],
    "seed 3": ["seed=3"],
    "seed 4": ["seed=4"],
    "RH injured at 1600": ["controller.params.injured=[{leg: RH, at_step: 1600}]"],
    "LF injured at 1200": ["controller.params.injured=[{leg: LF, at_step: 1200}]"],
}


def run(job):
    """One variant: (name, status, end s, gait segments)."""
    name, out = job
    log = pathlib.Path(out) / (name.replace(" ", "-").replace("/", "_") + ".mcap")
    result = run_scenario(load_scenario(RAMP, VARIANTS[name]), log)
    return name, result.status, result.sim_time_s, analyze_gaits(open_log(log))["segments"]


def main():
    """Run the variants and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=None)
    ap.add_argument("--only", nargs="+", default=list(VARIANTS))
    args = ap.parse_args()
    out = pathlib.Path(args.out or tempfile.mkdtemp(prefix="aquro-general-"))
    out.mkdir(parents=True, exist_ok=True)
    with multiprocessing.Pool(args.jobs) as pool:
        rows = pool.map(run, [(n, str(out)) for n in args.only], chunksize=1)
    print("| variant | end | gait segments: gait start-end s (cycles) |")
    print("|---|---|---|")
    for name, status, end, segs in rows:
        text = ", ".join(f"{s['gait']} {s['start']:.1f}-{s['end']:.1f} ({s['n_cycles']})" for s in segs)
        print(f"| {name} | {status} at {end:.1f} s | {text} |")


if __name__ == "__main__":
    main()
