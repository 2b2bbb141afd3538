"""Read a legbot MCAP log back, including one whose writer was killed before the footer.

The log is read front to back as a stream, so a truncated file yields every message of its
complete chunks; where a record breaks off (or a chunk fails its CRC), reading stops,
``complete`` becomes False and a warning says the log is incomplete. A message that does not
decode is skipped and counted in a warning.
"""

import contextlib
import dataclasses
import json
import pathlib
import stat
import struct

import numpy as np
import orjson
import yaml
from mcap.exceptions import EndOfFile, InvalidMagic
from mcap.records import Attachment, Channel, Footer, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap_protobuf.decoder import DecoderFactory

from legbot.errors import UserError
from legbot.recording import channels
from legbot.recording.mcap_scan import scan

# A log's message records are read once and kept in memory by the first messages() call when
# their payloads add up to at most this many bytes, so each further pass (analyze makes one
# per analysis) skips the file and the record parser.
MAX_CACHED_BYTES = 256 * 1024 * 1024


@dataclasses.dataclass(frozen=True)
class LogAttachment:
    """A file stored in the log (e.g. the robot's URDF)."""

    name: str
    media_type: str
    data: bytes


class LogReader:
    """A legbot log opened with ``open_log``.

    ``metadata``: record name -> {key: value} (legbot writes one record, "legbot").
    ``attachments``: list of LogAttachment. ``complete``: False when the footer is missing or
    a record breaks off. ``warnings``: one-line messages about the log's state.
    """

    def __init__(self, path):
        self.path = pathlib.Path(path)
        self.metadata = {}
        self.attachments = []
        self.warnings = []
        self.complete = False
        self._cached = None  # the Schema, Channel and message records of a whole pass
        self._channel_ids = None  # numpy array, see _message_records
        self._derived = {}
        self._scan()

    def _records(self, chunks):
        with open(self.path, "rb") as stream:
            try:
                yield from scan(stream, chunks=chunks)
            except Exception as exc:  # noqa: BLE001 - a record cut off or corrupt raises anything from
                # McapError and struct.error to ZstdError or MemoryError (a garbage length): stop there
                self._mark_incomplete(stream.tell(), exc)

    def _message_records(self, wanted=None):
        """The log's Schema and Channel records and its messages as (channel id, log time ns,
        data) tuples, in file order: read in one pass and kept on the first call (when they fit
        MAX_CACHED_BYTES; else streamed from the file on every call), from memory after that.
        From memory, ``wanted`` (a set of topics) leaves out the messages of every channel id
        that no Channel record gives one of those topics."""
        if self._cached is not None and wanted is not None:
            if self._channel_ids is None:  # per kept record: its channel id, -1 for Channel and Schema
                self._channel_ids = np.array([r[0] if isinstance(r, tuple) else -1 for r in self._cached])
            ids = [r.id for r in self._cached if isinstance(r, Channel) and r.topic in wanted]
            for i in np.flatnonzero(np.isin(self._channel_ids, ids + [-1])).tolist():
                yield self._cached[i]
            return
        if self._cached is None:
            records = (r for r in self._records(chunks=True) if isinstance(r, (tuple, Channel, Schema)))
            kept, size = [], 0
            for record in records:
                kept.append(record)
                size += len(record[2]) if isinstance(record, tuple) else 0
                if size > MAX_CACHED_BYTES:  # too big to keep: stream this pass, and the next
                    yield from kept
                    yield from records
                    return
            self._cached = kept
        yield from self._cached

    def _mark_incomplete(self, offset, exc):
        self.complete = False
        message = (f"log is incomplete (it breaks off near byte {offset}: "
                   f"{type(exc).__name__}; was the run killed?); reading up to the last "
                   f"complete chunk")
        if not any(w.startswith("log is incomplete") for w in self.warnings):  # one break, seen by each pass
            self.warnings.append(message)

    def _scan(self):
        try:  # not Path.exists: it raises on a name over 255 bytes
            info = self.path.stat()
        except FileNotFoundError:
            raise UserError(f"{self.path}: no such log file") from None
        except OSError as exc:  # a symlink loop, a name too long, a file as a directory
            raise UserError(f"{self.path}: cannot open the log: {exc.strerror or exc}") from None
        if not stat.S_ISREG(info.st_mode):  # a FIFO or device would block or never end
            raise UserError(f"{self.path}: expected a regular file (an MCAP log)")
        if info.st_size == 0:
            raise UserError(f"{self.path}: the file is empty; expected an MCAP log")
        try:
            stream = open(self.path, "rb")
        except OSError as exc:  # no read permission
            raise UserError(f"{self.path}: cannot open the log: {exc.strerror or exc}") from None
        with stream:
            try:
                next(StreamReader(stream).records)
            except (InvalidMagic, EndOfFile, struct.error, StopIteration):
                raise UserError(f"{self.path}: not an MCAP file (it does not start with the MCAP magic "
                                f"and header)") from None
            except OSError as exc:
                raise UserError(f"{self.path}: cannot read the file ({exc.__class__.__name__})") from None
            except Exception as exc:  # noqa: BLE001 - the magic is there but the header record is garbage
                raise UserError(f"{self.path}: the MCAP header is corrupt ({exc.__class__.__name__})") from None
        footer = False
        for record in self._records(chunks=False):
            if isinstance(record, Metadata):
                self.metadata[record.name] = dict(record.metadata)
            elif isinstance(record, Attachment):
                self.attachments.append(LogAttachment(record.name, record.media_type,
                                                      record.data))
            elif isinstance(record, Footer):
                footer = True
        self.complete = footer

    def scenario(self):
        """The run's resolved scenario (the mapping its YAML loads to), from the log's legbot
        metadata record; {} when the log has none; UserError naming the log when it is not a
        YAML mapping."""
        text = self.metadata.get(channels.METADATA_NAME, {}).get("scenario_yaml", "")
        try:
            scenario = (yaml.safe_load(text) or {}) if text else {}
        except (yaml.YAMLError, ValueError, RecursionError) as exc:  # a damaged or forged log (safe_load
            # refuses !!python tags; an integer of thousands of digits is a ValueError, deep nesting a RecursionError)
            raise UserError(f"{self.path}: metadata scenario_yaml: expected the run's scenario as YAML, "
                            f"found a value it cannot read ({exc.__class__.__name__})") from None
        if not isinstance(scenario, dict):
            raise UserError(f"{self.path}: metadata scenario_yaml: expected a mapping of scenario fields, "
                            f"found {type(scenario).__name__}")
        return scenario

    def derived(self, key, compute):
        """``compute()`` the first time ``key`` is asked for, the kept value after that: a result
        that several analyses derive from this log (the callers must not change it)."""
        if key not in self._derived:
            self._derived[key] = compute()
        return self._derived[key]

    def messages(self, topics=None):
        """Yield (topic, t in s, payload) in file order (the Recorder writes in time order).

        JSON messages decode to dicts, protobuf ones to foxglove.* message objects, others stay
        bytes. ``topics``: an iterable of topics to keep, or None for all.
        """
        wanted = None if topics is None else set(topics)
        schemas = {}
        channels = {}
        decoders = {}
        protobuf = DecoderFactory()
        undecodable = []
        for record in self._message_records(wanted):
            if isinstance(record, tuple):
                channel_id, log_time, data = record
                channel = channels.get(channel_id)
                if channel is None or (wanted is not None and channel.topic not in wanted):
                    continue
                decode = decoders.get(channel_id)
                if decode is None:
                    decode = _decoder(channel, schemas.get(channel.schema_id), protobuf)
                    decoders[channel_id] = decode
                try:
                    payload = decode(data)
                except Exception as exc:  # a corrupt message or schema is skipped and counted
                    undecodable.append((channel.topic, log_time / 1e9, exc))
                    continue
                yield channel.topic, log_time / 1e9, payload
            elif isinstance(record, Channel):
                channels[record.id] = record
            elif isinstance(record, Schema):
                schemas[record.id] = record
        if undecodable:
            topic, t, exc = undecodable[0]
            message = (f"{len(undecodable)} message(s) could not be decoded and were skipped (first: {topic} "
                       f"at t={t:.3f} s: {type(exc).__name__})")
            if message not in self.warnings:
                self.warnings.append(message)


def _json(data):
    """json.loads, through orjson (the same values, ~3x faster) unless orjson refuses the text
    (integers past 64 bits, NaN literals of a log written by json.dumps)."""
    try:
        return orjson.loads(data)
    except orjson.JSONDecodeError:
        return json.loads(data)


def _decoder(channel, schema, protobuf):
    if channel.message_encoding == "json":
        return _json
    try:
        decode = protobuf.decoder_for(channel.message_encoding, schema)
    except Exception as exc:  # a corrupt schema: every message of the channel fails to decode
        def fail(data, exc=exc):
            raise exc
        return fail
    return decode if decode is not None else bytes


_shared = None  # while shared_readers() is active: resolved path -> LogReader


@contextlib.contextmanager
def shared_readers():
    """Within this block open_log returns one reader per file, with the message records it
    keeps, instead of a new one each call (analyze's analyses each open the log)."""
    global _shared
    outer, _shared = _shared, {} if _shared is None else _shared
    try:
        yield
    finally:
        _shared = outer


def open_log(path):
    """Open the MCAP log at ``path``; a missing or non-MCAP file raises UserError."""
    if _shared is None:
        return LogReader(path)
    try:
        key = pathlib.Path(path).resolve()
    except (OSError, RuntimeError):  # a symlink loop (RuntimeError before Python 3.13), a name too long
        return LogReader(path)  # which says why in one line
    if key not in _shared:
        _shared[key] = LogReader(path)
    return _shared[key]
