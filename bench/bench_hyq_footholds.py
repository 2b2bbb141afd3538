"""Benchmark of the hyq foothold pipeline: heightmap + classification for the four legs of one
control step, on the real terrain maps of a vision run, against the issue's target of 1 ms;
and that run's real-time factor (scenarios/hyq/single-bar.yaml: one bar, 0.25 m/s).

The maps are those the run builds: its logged camera frames, body poses and joint angles
replayed through the controller's mapper (Alg. 1 with the self filter), so they hold what a
run's map holds (2-4 points per 2 cm column, not one). On every map the index's heightmaps are
checked against heightmaps of the whole map in the horizontal frame (to 1e-12).

Usage: python bench/bench_hyq_footholds.py [--log RUN.mcap]
"""

import argparse
import pathlib
import tempfile
import time
import types

import numpy as np

from legbot.methods.hyq_footholds import FootholdVision
from legbot.perception.heightmap import PIXEL_M, heightmap, to_horizontal
from legbot.recording.reader import open_log
from legbot.robots import load_robot

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "hyq" / "single-bar.yaml"
FOOTHOLDS = {"LF": (0.45, 0.32), "RF": (0.45, -0.32), "LH": (-0.30, 0.32), "RH": (-0.30, -0.32)}  # horizontal frame, m
CAMERA_TOPICS = ("/sensors/pose", "/sensors/encoders", "/sensors/head_camera", "/sensors/head_camera/depth")


def vision_run(log_path):
    """Run scenarios/hyq/single-bar.yaml (vision on) into ``log_path``: (real-time factor, simulated s)."""
    from legbot.scenario import load_scenario
    from legbot.sim.loop import run_scenario

    result = run_scenario(load_scenario(SCENARIO), log_path)
    return result.real_time_factor, result.sim_time_s


def replayed_maps(log_path, every=10):
    """Every ``every``-th map (MapIndex, world points, base position, yaw) of the vision run
    logged in ``log_path``: its camera frames merged by the controller's own mapper."""
    vision = FootholdVision(load_robot("hyq"))
    pose = joints = camera = None
    maps = []
    for topic, t, message in open_log(log_path).messages(CAMERA_TOPICS):
        if topic == "/sensors/pose":
            pose = types.SimpleNamespace(values=message)
        elif topic == "/sensors/encoders":
            joints = message["position"]
        elif topic == "/sensors/head_camera":
            camera = types.SimpleNamespace(t=t, values=message, depth=None)
        elif camera is not None and pose is not None and joints is not None:
            camera.depth = np.frombuffer(message.data, dtype=np.float32).reshape(message.height, message.width)
            vision.update_map(camera, pose, joints)
            if vision.map_version % every == 0:
                maps.append((vision.index, vision.mapper.points, np.asarray(pose.values["position"], dtype=float),
                             float(pose.values["yaw"])))
    return maps


def step_ms(vision, index, base, yaw, rounds=5, repeats=10):
    """CPU ms of four heightmaps and four classifications around FOOTHOLDS: the median over
    ``rounds`` of the mean of ``repeats`` (the machine may be shared)."""
    means = []
    for _ in range(rounds):
        started = time.process_time()
        for _ in range(repeats):
            for leg, xy in FOOTHOLDS.items():
                vision.classifier.classify(leg, index.heightmap(base, yaw, xy, default_z=base[2] - 0.6) - base[2])
        means.append(1000 * (time.process_time() - started) / repeats)
    return float(np.median(means))


def largest_difference(index, points, base, yaw):
    """Largest |index heightmap - heightmap of the whole map| (m) over FOOTHOLDS, both sizes, both filters."""
    whole = to_horizontal(points, base, yaw)
    worst = 0.0
    for xy in FOOTHOLDS.values():
        for side, edges in ((15, False), (21, False), (21, True)):
            fast = index.heightmap(base, yaw, xy, default_z=-0.6, side_px=side, edges=edges)
            worst = max(worst, float(np.abs(fast - heightmap(whole, xy, -0.6, side_px=side, edges=edges)).max()))
    return worst


def points_per_column(points):
    """Mean number of map points per occupied 2 cm xy column."""
    return len(points) / len(np.unique(np.floor(points[:, :2] / PIXEL_M).astype(np.int64), axis=0))


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--log", type=pathlib.Path, help="replay this vision run's log instead of running single-bar")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        log = args.log
        if log is None:
            log = pathlib.Path(tmp) / "run.mcap"
            rtf, sim = vision_run(log)
            print(f"vision run (single bar, {sim:.1f} s simulated): real-time factor {rtf:.2f}")
        maps = replayed_maps(log)
    if not maps:
        raise SystemExit(f"{log}: no camera frames to build a map from")
    vision = FootholdVision(load_robot("hyq"))
    times = [step_ms(vision, index, base, yaw) for index, _, base, yaw in maps]
    worst = max(largest_difference(index, points, base, yaw) for index, points, base, yaw in maps)
    sizes = [len(points) for _, points, _, _ in maps]
    print(f"heightmap + classification, four legs, on {len(maps)} maps of the run ({min(sizes)}-{max(sizes)} points, "
          f"{points_per_column(maps[-1][1]):.1f} per 2 cm column): CPU {np.median(times):.3f} ms per control step "
          f"(max {max(times):.3f}; target <= 1 ms); largest difference from the whole map's heightmaps {worst:.1e} m")
    if worst > 1e-12:
        raise SystemExit("the index's heightmaps differ from the whole map's")
