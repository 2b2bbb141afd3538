"""A chunked, zstd-compressed MCAP writer with a lean message path and compression on a
background thread.

It has the methods of mcap.writer.Writer that legbot uses (start, add_metadata,
add_attachment, register_schema, register_channel, add_message, finish) and writes the same
layout: magic, header, metadata and attachments, then chunks (schema, channel and message
records, zstd-compressed, CRC of the uncompressed data) each followed by its message indexes,
then data end, the summary (schemas, channels, statistics, chunk, attachment and metadata
indexes, summary offsets), footer and magic. Every record except Message and MessageIndex is
encoded by mcap.records; a Message record is one struct.pack (the library's path costs ~3.6 us
per message, this one ~0.6 us), and so is each chunk's MessageIndex record. Finished chunks
are compressed, checksummed and written by one worker thread, in order (zstd, zlib.crc32 and
file writes release the GIL); at most ``MAX_PENDING`` chunks wait for it, so a slow disk
slows the run instead of filling memory.
"""

import itertools
import queue
import struct
import threading
import zlib

import zstandard
from mcap.data_stream import RecordBuilder
from mcap.opcode import Opcode
from mcap.records import (Attachment, AttachmentIndex, Channel, Chunk, ChunkIndex, DataEnd, Footer,
                          Header, Metadata, MetadataIndex, Schema, Statistics,
                          SummaryOffset)
from mcap.writer import MCAP0_MAGIC

MAX_PENDING = 4
_MESSAGE_HEADER = struct.Struct("<BQHIQQ")  # opcode, record length, channel, sequence, log, publish
_MESSAGE_FIELDS = 22  # bytes of the Message record before its data


def _message_index(channel_id, records):
    """A MessageIndex record of (log time, offset) ``records`` in one struct.pack (the bytes of
    mcap.records.MessageIndex.write, which packs two integers at a time holding the GIL)."""
    n = len(records)
    return struct.pack(f"<BQHI{2 * n}Q", Opcode.MESSAGE_INDEX, 6 + 16 * n, channel_id, 16 * n,
                       *itertools.chain.from_iterable(records))


class _OpenChunk:
    """The records of the chunk being filled, with each channel's (log time, offset) index."""

    def __init__(self):
        self.parts = []
        self.size = 0
        self.indexes = {}

    def add_record(self, record):
        builder = RecordBuilder()
        record.write(builder)
        data = builder.end()
        self.parts.append(data)
        self.size += len(data)


class ChunkWriter:
    """Writes an MCAP file to the binary ``stream`` in zstd chunks of about ``chunk_size``
    uncompressed bytes. Call start first and finish last; finish does not close ``stream``."""

    def __init__(self, stream, chunk_size=1024 * 1024):
        self._stream = stream
        self._chunk_size = chunk_size
        self._chunk = _OpenChunk()
        self._schemas = []
        self._channels = []
        self._message_counts = {}
        self._times = None  # (first, last) log time of all messages
        self._chunk_indexes = []
        self._attachment_indexes = []
        self._metadata_indexes = []
        self._attachment_count = 0
        self._pending = queue.Queue(MAX_PENDING)
        self._error = None
        self._worker = threading.Thread(target=self._write_chunks, name="mcap-chunks", daemon=True)

    def _write_record(self, record):
        """Write one record straight to the stream; its (offset, length)."""
        builder = RecordBuilder()
        record.write(builder)
        data = builder.end()
        offset = self._stream.tell()
        self._stream.write(data)
        return offset, len(data)

    def start(self, profile="", library=""):
        """Write the magic and the header, and start the chunk thread."""
        self._stream.write(MCAP0_MAGIC)
        self._write_record(Header(profile, library))
        self._worker.start()

    def add_metadata(self, name, data):
        """Write a Metadata record (str -> str) now, outside any chunk."""
        self._sync()
        offset, length = self._write_record(Metadata(name=name, metadata=data))
        self._metadata_indexes.append(MetadataIndex(offset=offset, length=length, name=name))

    def add_attachment(self, create_time, log_time, name, media_type, data):
        """Write an Attachment record now, outside any chunk."""
        self._sync()
        offset, length = self._write_record(Attachment(create_time=create_time, log_time=log_time,
                                                       name=name, media_type=media_type, data=data))
        self._attachment_indexes.append(AttachmentIndex(
            offset=offset, length=length, create_time=create_time, log_time=log_time,
            data_size=len(data), name=name, media_type=media_type))
        self._attachment_count += 1

    def register_schema(self, name, encoding, data):
        """Add a schema (to the open chunk and the summary); its id, from 1."""
        schema = Schema(id=len(self._schemas) + 1, name=name, encoding=encoding, data=data)
        self._schemas.append(schema)
        self._chunk.add_record(schema)
        return schema.id

    def register_channel(self, topic, message_encoding, schema_id, metadata=None):
        """Add a channel (to the open chunk and the summary); its id, from 1."""
        channel = Channel(id=len(self._channels) + 1, topic=topic, message_encoding=message_encoding,
                          schema_id=schema_id, metadata=dict(metadata or {}))
        self._channels.append(channel)
        self._chunk.add_record(channel)
        return channel.id

    def add_message(self, channel_id, log_time, data, publish_time, sequence=0):
        """Append a Message record to the open chunk; the chunk goes to the thread when full."""
        chunk = self._chunk
        index = chunk.indexes.get(channel_id)
        if index is None:
            index = chunk.indexes[channel_id] = []
        index.append((log_time, chunk.size))
        chunk.parts.append(_MESSAGE_HEADER.pack(Opcode.MESSAGE, _MESSAGE_FIELDS + len(data), channel_id,
                                                sequence, log_time, publish_time))
        chunk.parts.append(data)
        chunk.size += 9 + _MESSAGE_FIELDS + len(data)
        if chunk.size > self._chunk_size:
            self._close_chunk()

    def _close_chunk(self):
        """Hand the open chunk to the thread (when it holds messages) and open a new one."""
        chunk = self._chunk
        if not chunk.indexes:
            return
        times = [t for index in chunk.indexes.values() for t, _ in index]
        first, last = min(times), max(times)
        self._times = (first, last) if self._times is None else (min(self._times[0], first),
                                                                 max(self._times[1], last))
        for channel_id, index in chunk.indexes.items():
            self._message_counts[channel_id] = self._message_counts.get(channel_id, 0) + len(index)
        self._chunk = _OpenChunk()
        self._put((b"".join(chunk.parts), chunk.indexes, first, last))

    def _put(self, item):
        while self._error is None:
            try:
                self._pending.put(item, timeout=0.1)
                return
            except queue.Full:
                continue
        raise self._error

    def _write_chunks(self):
        """The thread: compress, checksum and write each chunk and its message indexes."""
        while True:
            item = self._pending.get()
            try:
                if item is None:
                    return
                if self._error is None:
                    self._write_chunk(*item)
            except BaseException as exc:  # noqa: BLE001 - handed to the writing thread
                self._error = exc
            finally:
                self._pending.task_done()

    def _write_chunk(self, data, indexes, first, last):
        compressed = zstandard.compress(data)
        chunk = Chunk(compression="zstd", data=compressed, message_start_time=first,
                      message_end_time=last, uncompressed_crc=zlib.crc32(data),
                      uncompressed_size=len(data))
        start, length = self._write_record(chunk)
        offsets, index_start, parts, size = {}, self._stream.tell(), [], 0
        for channel_id, records in indexes.items():
            offsets[channel_id] = index_start + size
            parts.append(_message_index(channel_id, records))
            size += len(parts[-1])
        index_data = b"".join(parts)
        self._stream.write(index_data)
        self._chunk_indexes.append(ChunkIndex(
            message_start_time=first, message_end_time=last, chunk_start_offset=start,
            chunk_length=length, message_index_offsets=offsets, message_index_length=len(index_data),
            compression="zstd", compressed_size=len(compressed), uncompressed_size=len(data)))

    def _sync(self):
        """Wait until the thread has written every chunk handed to it; raise its error."""
        self._pending.join()
        if self._error is not None:
            raise self._error

    def finish(self):
        """Write the last chunk, data end, summary, footer and magic; stop the thread."""
        try:
            self._close_chunk()
        finally:  # the thread drains the queue even after an error, so this put returns
            self._pending.put(None)
            self._worker.join()
        if self._error is not None:
            raise self._error
        self._write_record(DataEnd(0))
        self._write_summary()
        self._stream.write(MCAP0_MAGIC)

    def _statistics(self):
        first, last = self._times or (0, 0)
        return Statistics(
            message_count=sum(self._message_counts.values()), schema_count=len(self._schemas),
            channel_count=len(self._channels), attachment_count=self._attachment_count,
            metadata_count=len(self._metadata_indexes), chunk_count=len(self._chunk_indexes),
            message_start_time=first, message_end_time=last,
            channel_message_counts=dict(self._message_counts))

    def _write_summary(self):
        summary_start = self._stream.tell()
        builder = RecordBuilder()
        offsets = []
        groups = ((Opcode.SCHEMA, self._schemas), (Opcode.CHANNEL, self._channels),
                  (Opcode.STATISTICS, [self._statistics()]), (Opcode.CHUNK_INDEX, self._chunk_indexes),
                  (Opcode.ATTACHMENT_INDEX, self._attachment_indexes),
                  (Opcode.METADATA_INDEX, self._metadata_indexes))
        for opcode, records in groups:
            group_start = builder.count
            for record in records:
                record.write(builder)
            offsets.append(SummaryOffset(group_opcode=opcode, group_start=summary_start + group_start,
                                         group_length=builder.count - group_start))
        summary_offset_start = summary_start + builder.count
        for offset in offsets:
            offset.write(builder)
        summary = builder.end()
        crc = zlib.crc32(struct.pack("<BQQQ", Opcode.FOOTER, 20, summary_start, summary_offset_start),
                         zlib.crc32(summary))
        self._stream.write(summary)
        self._write_record(Footer(summary_start=summary_start, summary_offset_start=summary_offset_start,
                                  summary_crc=crc))
