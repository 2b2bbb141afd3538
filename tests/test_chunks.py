"""The chunked MCAP writer (legbot.recording.chunks): files that mcap's own readers and
@mcap/core read back whole, with correct indexes, statistics and CRCs, and errors of the chunk
thread surfacing in the caller."""

import io
import zlib

import pytest
import zstandard
from mcap.reader import make_reader
from mcap.records import Chunk, ChunkIndex, Message, MessageIndex, Statistics
from mcap.stream_reader import StreamReader

from legbot.recording.chunks import ChunkWriter


def _write(stream, n_messages=500, chunk_size=2000):
    """A small file with two schemas, three channels and messages of varying size; returns the
    (channel id, log time, data) written, in order."""
    writer = ChunkWriter(stream, chunk_size=chunk_size)
    writer.start(library="test")
    writer.add_metadata("run", {"seed": "3"})
    writer.add_attachment(create_time=1, log_time=2, name="robot.urdf", media_type="application/xml",
                          data=b"<robot/>")
    schema_a = writer.register_schema("a", "jsonschema", b"{}")
    schema_b = writer.register_schema("b", "protobuf", b"\x01\x02")
    ids = [writer.register_channel("/a", "json", schema_a), writer.register_channel("/b", "protobuf", schema_b)]
    written = []
    for i in range(n_messages):
        if i == n_messages // 2:  # a channel registered mid-file goes into the open chunk
            ids.append(writer.register_channel("/late", "json", schema_a, {"k": "v"}))
        channel = ids[i % len(ids)]
        data = (b'{"i":%d}' % i) * (1 + i % 7)
        writer.add_message(channel, 1000 * i, data, 1000 * i + 1)
        written.append((channel, 1000 * i, data))
    writer.finish()
    return written


def test_file_reads_back_whole_through_the_index_and_the_stream(tmp_path):
    path = tmp_path / "x.mcap"
    with open(path, "wb") as stream:
        written = _write(stream)
    with open(path, "rb") as stream:
        reader = make_reader(stream)
        summary = reader.get_summary()
        indexed = [(c.id, m.log_time, m.data) for _, c, m in reader.iter_messages(log_time_order=False)]
        topics = {c.id: c.topic for c in summary.channels.values()}
        assert reader.get_header().library == "test"
        assert [m.name for m in reader.iter_metadata()] == ["run"]
        assert [a.data for a in reader.iter_attachments()] == [b"<robot/>"]
    assert indexed == written
    assert topics == {1: "/a", 2: "/b", 3: "/late"}
    assert summary.channels[3].metadata == {"k": "v"}
    stats = summary.statistics
    assert stats.message_count == len(written) and stats.channel_count == 3 and stats.schema_count == 2
    assert stats.metadata_count == 1 and stats.attachment_count == 1
    assert (stats.message_start_time, stats.message_end_time) == (0, 1000 * (len(written) - 1))
    assert stats.channel_message_counts == {c: sum(1 for w in written if w[0] == c) for c in (1, 2, 3)}
    assert stats.chunk_count == len(summary.chunk_indexes) > 10


def test_chunks_crcs_and_message_indexes_are_right(tmp_path):
    stream = io.BytesIO()
    _write(stream)
    data = stream.getvalue()
    records = list(StreamReader(io.BytesIO(data), skip_magic=False, emit_chunks=True).records)
    chunks = [r for r in records if isinstance(r, Chunk)]
    stats = [r for r in records if isinstance(r, Statistics)]
    assert len(stats) == 1 and stats[0].chunk_count == len(chunks)
    for position, record in enumerate(records):
        if not isinstance(record, Chunk):
            continue
        raw = zstandard.ZstdDecompressor().decompress(record.data, max_output_size=record.uncompressed_size)
        assert len(raw) == record.uncompressed_size and zlib.crc32(raw) == record.uncompressed_crc
        inner = {}
        for offset, message in _messages_at_offsets(raw):
            inner[offset] = message
        times = [m.log_time for m in inner.values()]
        assert (record.message_start_time, record.message_end_time) == (min(times), max(times))
        following = records[position + 1:]
        indexes = []
        for r in following:
            if not isinstance(r, MessageIndex):
                break
            indexes.append(r)
        assert sum(len(i.records) for i in indexes) == len(inner)
        for index in indexes:
            for log_time, offset in index.records:
                assert inner[offset].channel_id == index.channel_id and inner[offset].log_time == log_time
    chunk_indexes = [r for r in records if isinstance(r, ChunkIndex)]
    assert [ci.chunk_start_offset for ci in chunk_indexes] == sorted(ci.chunk_start_offset for ci in chunk_indexes)
    assert data.endswith(b"\x89MCAP0\r\n")


def _messages_at_offsets(raw):
    """(offset, Message) of every Message record in decompressed chunk data."""
    offset = 0
    while offset < len(raw):
        opcode, length = raw[offset], int.from_bytes(raw[offset + 1:offset + 9], "little")
        body = raw[offset + 9:offset + 9 + length]
        if opcode == 0x05:
            yield offset, Message(channel_id=int.from_bytes(body[0:2], "little"),
                                  sequence=int.from_bytes(body[2:6], "little"),
                                  log_time=int.from_bytes(body[6:14], "little"),
                                  publish_time=int.from_bytes(body[14:22], "little"), data=body[22:])
        offset += 9 + length


def test_file_opens_in_mcap_core_with_crcs_checked(tmp_path, mcap_core_report):
    path = tmp_path / "x.mcap"
    with open(path, "wb") as stream:
        written = _write(stream)
    report = mcap_core_report(path)
    assert report["footer"] and report["stream_done"]
    assert report["indexed_messages"] == len(written)
    assert sum(c["messages"] for c in report["channels"]) == len(written)
    assert report["metadata"] == ["run"] and report["attachments"] == ["robot.urdf"]


class _FailingStream(io.BytesIO):
    """A stream whose writes fail once ``limit`` bytes are written (a full disk)."""

    def __init__(self, limit):
        super().__init__()
        self.limit = limit

    def write(self, data):
        if self.tell() + len(data) > self.limit:
            raise OSError("No space left on device")
        return super().write(data)


def test_an_error_of_the_chunk_thread_reaches_the_caller():
    with pytest.raises(OSError, match="No space left"):
        _write(_FailingStream(limit=3000), n_messages=2000)


def test_json_payloads_keep_their_values_as_json_dumps_wrote_them(tmp_path):
    """orjson replaced json.dumps: every value must read back as json.dumps (with numpy scalars
    and arrays as .item()/.tolist(), NaN and infinities as null) wrote it before."""
    import json
    import math

    import numpy as np

    from legbot.recording import channels
    from legbot.recording.reader import open_log
    from legbot.recording.writer import Recorder

    payload = {"joints": {"hip": np.float64(0.1) + np.float64(0.2), "knee": np.float32(0.1), "tiny": 1e-05,
                          "big": 1e16, "neg": -0.0, "int": np.int64(7)},
               "flags": [np.bool_(True), False, None], "array": np.arange(3, dtype=np.float32) / 3,
               "nested": {"bad": [math.nan, -math.inf, np.array([1.0, np.inf])]}, "text": "Schrittlänge",
               3: "int key"}
    expected = {"joints": {"hip": 0.30000000000000004, "knee": 0.10000000149011612, "tiny": 1e-05,
                           "big": 1e16, "neg": -0.0, "int": 7},
                "flags": [True, False, None], "array": [0.0, 0.3333333432674408, 0.6666666865348816],
                "nested": {"bad": [None, None, [1.0, None]]}, "text": "Schrittlänge", "3": "int key"}
    with Recorder(tmp_path / "run.mcap", {"scenario_name": "x", "seed": "0", "scenario_yaml": "",
                                          "legbot_version": "0", "git_commit": "0"}) as rec:
        rec.json(channels.STATE.topic, 0.0, payload)
    [(_, _, values)] = open_log(tmp_path / "run.mcap").messages()
    assert values == expected
    assert json.dumps(values) == json.dumps(expected)  # same key order, same float bits


def test_reader_scan_yields_what_mcaps_stream_reader_yields_at_every_cut(tmp_path):
    from legbot.recording.mcap_scan import scan

    stream = io.BytesIO()
    _write(stream, n_messages=300, chunk_size=1500)
    data = stream.getvalue()
    flipped = bytearray(data)
    flipped[len(data) // 2] ^= 0xFF  # inside a chunk: its CRC fails

    def records(read, blob):
        out = []
        try:
            for record in read(io.BytesIO(blob)):
                if isinstance(record, Message):
                    out.append((record.channel_id, record.log_time, record.data))
                elif isinstance(record, tuple) or type(record).__name__ in ("Schema", "Channel", "Metadata", "Attachment"):
                    out.append(record)
        except Exception as exc:  # noqa: BLE001 - both stop where the file breaks off
            out.append(type(exc).__name__ == "CRCValidationError")
        return out

    ours = lambda s: scan(s)  # noqa: E731
    theirs = lambda s: StreamReader(s, validate_crcs=True).records  # noqa: E731
    for blob in [data, bytes(flipped)] + [data[:cut] for cut in range(9, len(data), 97)]:
        assert records(ours, blob) == records(theirs, blob)
