"""`legbot analyze` of files that are not (whole) legbot logs: one clear line and exit 2, never a
traceback; a truncated or damaged legbot log analyses up to what is readable; several logs go
on past a bad one."""

import json
import random
import subprocess
import sys

import pytest
from mcap.writer import Writer

from legbot.analysis.analyze import analyze
from legbot.errors import UserError

from test_analysis import write_run


def other_tool_log(path):
    """A valid MCAP file as another tool writes it: its own topics, no legbot metadata."""
    with open(path, "wb") as handle:
        writer = Writer(handle)
        writer.start(profile="ros2", library="another-tool")
        schema = writer.register_schema("Temp", "jsonschema", b"{}")
        channel = writer.register_channel("/temperature", "json", schema)
        writer.add_message(channel, 1, b'{"celsius": 21}', 1)
        writer.finish()


def impostor_log(path):
    """Another tool's log with legbot's metadata name and topics but other message content."""
    with open(path, "wb") as handle:
        writer = Writer(handle)
        writer.start()
        writer.add_metadata("legbot", {"scenario_name": "x", "seed": "0"})
        schema = writer.register_schema("Pose", "jsonschema", b"{}")
        pose = writer.register_channel("/robot/pose", "json", schema)
        writer.add_message(pose, 1, b'{"x": 1}', 1)
        writer.finish()


BAD = [
    ("empty", lambda p: p.write_bytes(b""), "the file is empty"),
    ("text", lambda p: p.write_text("hello, not a log\n"), "not an MCAP file"),
    ("png", lambda p: p.write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(500)), "not an MCAP file"),
    ("magic only", lambda p: p.write_bytes(b"\x89MCAP0\r\n"), "not an MCAP file"),
    ("other tool", other_tool_log, "not a legbot log"),
    ("same topics, other content", impostor_log, "a message does not have the content legbot writes"),
    ("cut in the header", lambda p: (write_run(p), p.write_bytes(p.read_bytes()[:40])), "breaks off before"),
]


@pytest.mark.parametrize("label,make,expected", BAD, ids=[b[0] for b in BAD])
def test_bad_file_is_one_line_and_exit_2(tmp_path, label, make, expected):
    path = tmp_path / "bad.mcap"
    make(path)
    done = subprocess.run([sys.executable, "-m", "legbot.cli", "analyze", str(path)], capture_output=True,
                          text=True, timeout=60)
    assert done.returncode == 2 and "Traceback" not in done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and expected in lines[0] and str(path) in lines[0], lines


def test_every_truncation_point_analyses_or_is_one_clear_error(tmp_path):
    full = tmp_path / "full.mcap"
    write_run(full, chunk_size=2048, n=3000)
    data = full.read_bytes()
    rng = random.Random(0)
    cut = tmp_path / "cut.mcap"
    durations = []
    for size in sorted({0, 1, 8, 30, 200, *(rng.randrange(len(data)) for _ in range(40)), len(data) - 1}):
        cut.write_bytes(data[:size])
        try:
            result = analyze(cut)
        except UserError as exc:
            assert len(exc.problems) == 1 and str(cut) in exc.problems[0]
            continue
        assert result.complete is False and result.warnings
        durations.append(result.duration_s)
    assert len(durations) > 30 and durations == sorted(durations)  # more bytes, more of the run


def test_damaged_bytes_never_crash_the_reader(tmp_path):
    full = tmp_path / "full.mcap"
    write_run(full, chunk_size=2048, n=2000)
    data = full.read_bytes()
    rng = random.Random(1)
    damaged = tmp_path / "damaged.mcap"
    analysed = 0
    for _ in range(40):
        spoilt = bytearray(data)
        at = rng.randrange(len(data) - 16)
        spoilt[at:at + 16] = bytes(rng.randrange(256) for _ in range(16))
        damaged.write_bytes(bytes(spoilt))
        try:
            analyze(damaged)
            analysed += 1
        except UserError as exc:
            assert len(exc.problems) == 1
    assert analysed > 20


def test_several_logs_go_on_past_a_bad_one(tmp_path):
    for name in ("a", "c"):
        write_run(tmp_path / f"{name}.mcap")
    (tmp_path / "b.mcap").write_text("not a log")
    done = subprocess.run([sys.executable, "-m", "legbot.cli", "analyze", str(tmp_path), "--json"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and "Traceback" not in done.stderr
    runs = json.loads(done.stdout)["runs"]
    assert [r["status"] for r in runs] == ["goal", "unreadable", "goal"]
    assert "not an MCAP file" in runs[1]["error"]
    assert json.loads(done.stdout)["groups"][0]["runs"] == 2
    assert done.stderr.strip().splitlines() == [f"error: {runs[1]['error']}"]
