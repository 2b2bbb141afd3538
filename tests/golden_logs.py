"""Digests of short reference runs, to prove that a change to the step loop or the recorder
keeps every trajectory and every logged message bit for bit.

A digest hashes, per topic, the sequence of (log time, publish time, payload) of a run's MCAP
log, plus every schema and attachment; JSON payloads are hashed after a json.loads/json.dumps
round trip (so only number spelling and whitespace may differ between encoders, never a value
or a key order), protobuf and binary payloads byte for byte. Metadata (git commit, library
versions) is left out: it names the checkout, not the run.

Runs are bit for bit the same on the same kind of machine only: numpy picks its SIMD loops and
OpenBLAS its kernels per CPU, and they round differently (an AVX-512 machine and an AVX2 one
differ in the last bit of the IMU, and a titan8 run then takes another path). So
tests/data/golden_logs.json holds digests per machine kind (`machine_kind()`), and a kind with
no digests is skipped by the test, which says so.

Regenerate (only when a change is MEANT to alter the runs, e.g. new physics, a new robot card or
IK): PYTHONPATH=. python tests/golden_logs.py --write. That keeps only this machine kind's digests,
since the other kinds' ones were made with the old runs. To add a machine kind for code whose
runs have NOT changed, use --add on a checkout whose runs are known good.
"""

import argparse
import hashlib
import json
import pathlib
import platform
import tempfile

import threadpoolctl
from mcap.reader import make_reader
from numpy._core._multiarray_umath import __cpu_features__

from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario

ROOT = pathlib.Path(__file__).resolve().parents[1]
GOLDEN = ROOT / "tests" / "data" / "golden_logs.json"

#: name -> (scenario file, overrides): short runs through every sensor type and controller.
RUNS = {
    "hexapod-blind": ("scenarios/hexapod/wave-low-small-1m.yaml",
                      ["controller.params.enabled=false", "duration_s=4"]),
    "hexapod-tactile": ("scenarios/hexapod/tripod-high-large-1m.yaml", ["duration_s=4"]),
    "demo-8-sensors": ("scenarios/demo.yaml", ["duration_s=1.5"]),
    "titan8-detour": ("scenarios/titan8/6.3-detour.yaml", ["duration_s=1.5"]),
}


def machine_kind():
    """The CPU architecture, the kernel of numpy's OpenBLAS and numpy's widest SIMD level, e.g.
    "x86_64/Haswell/AVX2": what decides how this machine rounds legbot's floats."""
    blas = [info.get("architecture") or info["internal_api"] for info in threadpoolctl.threadpool_info()
            if info["user_api"] == "blas" and "numpy" in pathlib.Path(info["filepath"]).parent.name]
    simd = next((level for level in ("AVX512_SKX", "AVX512F", "AVX2", "SSE42", "ASIMD")
                 if __cpu_features__.get(level)), "baseline")
    return f"{platform.machine()}/{'+'.join(blas) or 'no-blas'}/{simd}"


def _canonical(channel, data):
    if channel.message_encoding == "json":
        return json.dumps(json.loads(data)).encode()
    return data


def log_digest(path):
    """{"topics": {topic: sha256 of its messages}, "schemas": sha256, "attachments": sha256,
    "messages": count} of the MCAP log at ``path``."""
    topics = {}
    schemas = hashlib.sha256()
    attachments = hashlib.sha256()
    count = 0
    with open(path, "rb") as stream:
        reader = make_reader(stream)
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            digest = topics.get(channel.topic)
            if digest is None:
                digest = topics[channel.topic] = hashlib.sha256()
                schemas.update(f"{channel.topic}|{channel.message_encoding}|".encode())
                if schema is not None:
                    schemas.update(f"{schema.name}|{schema.encoding}|".encode() + schema.data)
            digest.update(f"{message.log_time}|{message.publish_time}|".encode())
            digest.update(_canonical(channel, message.data))
            count += 1
        for attachment in reader.iter_attachments():
            attachments.update(f"{attachment.name}|{attachment.media_type}|".encode() + attachment.data)
    return {"messages": count, "schemas": schemas.hexdigest(), "attachments": attachments.hexdigest(),
            "topics": {topic: h.hexdigest() for topic, h in sorted(topics.items())}}


def run_digest(name, out_dir):
    """Run reference run ``name`` into ``out_dir``; its status, final pose and log digest."""
    source, overrides = RUNS[name]
    result = run_scenario(load_scenario(ROOT / source, overrides), pathlib.Path(out_dir) / f"{name}.mcap")
    return {"status": result.status, "sim_time_s": result.sim_time_s, **log_digest(result.log_path)}


def main():
    """Print the digests of every reference run, or write them to GOLDEN with --write."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    action = parser.add_mutually_exclusive_group()
    action.add_argument("--write", action="store_true",
                        help=f"make {GOLDEN.relative_to(ROOT)} this machine kind's digests only")
    action.add_argument("--add", action="store_true",
                        help="add (or replace) this machine kind's digests, keeping the other kinds'")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        digests = {name: run_digest(name, tmp) for name in RUNS}
    kinds = json.loads(GOLDEN.read_text()) if args.add else {}
    kinds[machine_kind()] = digests
    text = json.dumps(kinds if (args.write or args.add) else {machine_kind(): digests},
                      indent=1, sort_keys=True) + "\n"
    if args.write or args.add:
        GOLDEN.write_text(text)
    print(text, end="")


if __name__ == "__main__":
    main()
