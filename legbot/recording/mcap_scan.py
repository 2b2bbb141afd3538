"""A fast front-to-back scan of an MCAP file's records, for LogReader.

It reads what mcap.stream_reader.StreamReader(validate_crcs=True) reads, in the same order,
with the same checks (magic at both ends, record length limit, chunk CRCs, the data section
CRC), but a Message record is one ``struct.unpack_from`` on the record's bytes and comes out
as a plain ``(channel id, log time ns, data)`` tuple instead of a mcap.records.Message built
through the library's byte-at-a-time stream (~7 us a message; ~0.5 s for an 80 s hexapod
run's log). Header, Footer, Schema, Channel, Metadata, Attachment and DataEnd records are
decoded by mcap.records as before; the index and statistics records of the summary, which
LogReader never uses, are skipped whole. Like StreamReader it raises where a record breaks
off or fails a check, after yielding every record before it; a chunk's records come out
only once the whole chunk has decompressed and passed its CRC.
"""

import io
import struct
import zlib

import zstandard
from mcap.data_stream import ReadDataStream
from mcap.exceptions import EndOfFile, InvalidMagic, RecordLengthLimitExceeded, UnsupportedCompressionError
from mcap.opcode import Opcode
from mcap.records import Attachment, Channel, Chunk, DataEnd, Footer, Header, Metadata, Schema
from mcap.stream_reader import CRCValidationError
from mcap.writer import MCAP0_MAGIC

try:
    import lz4.frame as lz4
except ImportError:  # as in mcap.stream_reader: an lz4 chunk is then an error
    lz4 = None

RECORD_SIZE_LIMIT = 4 * 2**30  # StreamReader's default
_RECORD_HEAD = struct.Struct("<BQ")  # opcode, record length
_MESSAGE_FIELDS = struct.Struct("<HIQQ")  # channel id, sequence, log time, publish time
_CHUNK_FIELDS = struct.Struct("<QQQI")  # start time, end time, uncompressed size, uncompressed CRC
_U32 = struct.Struct("<I")
_U64 = struct.Struct("<Q")
_DECODED = {Opcode.HEADER: Header, Opcode.FOOTER: Footer, Opcode.SCHEMA: Schema, Opcode.CHANNEL: Channel,
            Opcode.METADATA: Metadata, Opcode.ATTACHMENT: Attachment, Opcode.DATA_END: DataEnd}


def _decode(opcode, body):
    return _DECODED[opcode].read(ReadDataStream(io.BytesIO(body)))


def _message(body, start, end):
    """The (channel id, log time, data) tuple of the Message record in body[start:end]."""
    if end - start < _MESSAGE_FIELDS.size:
        raise EndOfFile()
    channel_id, _, log_time, _ = _MESSAGE_FIELDS.unpack_from(body, start)
    return channel_id, log_time, body[start + _MESSAGE_FIELDS.size:end]


def _chunk_parts(body):
    """(compression, uncompressed size, CRC, compressed data, start and end time) of a Chunk
    record's body."""
    first, last, size, crc = _CHUNK_FIELDS.unpack_from(body, 0)
    at = _CHUNK_FIELDS.size
    (name_length,) = _U32.unpack_from(body, at)
    compression = str(body[at + 4:at + 4 + name_length], "utf-8")
    at += 4 + name_length
    (data_length,) = _U64.unpack_from(body, at)
    data = body[at + 8:at + 8 + data_length]
    if len(data) != data_length:
        raise EndOfFile()
    return compression, size, crc, data, first, last


def chunk_records(body):
    """The Schema, Channel and message-tuple records inside a Chunk record's body, in order,
    after decompressing it and checking its CRC (when it has one)."""
    compression, size, crc, data, first, last = _chunk_parts(body)
    if compression == "zstd":
        raw = zstandard.decompress(data, size)
    elif compression == "lz4":
        if lz4 is None:
            raise UnsupportedCompressionError("lz4")
        raw = lz4.decompress(data)
    elif compression == "":
        raw = data
    else:
        raise UnsupportedCompressionError(compression)
    if crc != 0 and zlib.crc32(raw) != crc:
        chunk = Chunk(compression=compression, data=data, message_start_time=first, message_end_time=last,
                      uncompressed_crc=crc, uncompressed_size=size)
        raise CRCValidationError(expected=crc, actual=zlib.crc32(raw), record=chunk)
    records, at, end = [], 0, len(raw)
    while at < end:
        opcode, length = _RECORD_HEAD.unpack_from(raw, at)
        start, at = at + _RECORD_HEAD.size, at + _RECORD_HEAD.size + length
        if at > end:
            raise EndOfFile()
        if opcode == Opcode.MESSAGE:
            records.append(_message(raw, start, at))
        elif opcode in (Opcode.SCHEMA, Opcode.CHANNEL):
            records.append(_decode(opcode, raw[start:at]))
    return records


def _read(stream, length):
    data = stream.read(length)
    if len(data) != length:
        raise EndOfFile()
    return data


def scan(stream, chunks=True):
    """Yield the records of the MCAP file open in binary ``stream``, as described in the module
    docstring; with ``chunks`` False the chunks are read past, not decompressed (their
    records do not come out)."""
    magic = _read(stream, len(MCAP0_MAGIC))
    if magic != MCAP0_MAGIC:
        raise InvalidMagic(tuple(magic))
    crc = zlib.crc32(magic)  # of the data section so far, for the DataEnd record's check
    while True:
        head = _read(stream, _RECORD_HEAD.size)
        opcode, length = _RECORD_HEAD.unpack(head)
        if length > RECORD_SIZE_LIMIT:
            raise RecordLengthLimitExceeded(opcode, length, RECORD_SIZE_LIMIT)
        body = _read(stream, length)
        if opcode == Opcode.MESSAGE:
            yield _message(body, 0, length)
        elif opcode == Opcode.CHUNK:
            if chunks:
                yield from chunk_records(body)
        elif opcode in _DECODED:
            record = _decode(opcode, body)
            if opcode == Opcode.DATA_END and record.data_section_crc not in (0, crc):
                raise CRCValidationError(expected=record.data_section_crc, actual=crc, record=record)
            yield record
            if opcode == Opcode.FOOTER:
                if _read(stream, len(MCAP0_MAGIC)) != MCAP0_MAGIC:
                    raise InvalidMagic("at the end")
                return
        crc = zlib.crc32(body, zlib.crc32(head, crc))
