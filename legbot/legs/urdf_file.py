"""Reading a URDF file's XML as PyBullet will read it.

PyBullet reads a URDF line by line into an 8,192-byte buffer (a longer line is broken in two, a
lone carriage return ends the line there) and parses it with tinyxml2, which refuses processing
instructions and elements nested 100 deep, expands no DTD entities and splits number lists on
spaces only. Python's expat reads all of these without complaint, or reads other values (an
entity's mass, a tab-separated xyz), so each is one UserError here, naming the file and the line,
before legbot's kinematics and PyBullet's model could disagree. The file is bounded like a
scenario file: a regular file of at most MAX_URDF_BYTES of UTF-8 and at most MAX_ELEMENTS elements.
"""

import re
import xml.etree.ElementTree as ET
from xml.parsers import expat

from legbot.errors import UserError
from legbot.yamlio import read_bounded

MAX_URDF_BYTES = 4 * 1024 * 1024  # the shipped URDFs are < 30 kB
MAX_LINE_BYTES = 8191  # PyBullet's fgets into an 8,192-byte buffer
MAX_DEPTH = 99  # tinyxml2 in PyBullet refuses elements nested 100 deep (<robot> is the first)
MAX_ELEMENTS = 100_000  # the shipped URDFs have < 1,000
_LONG_LINE = re.compile(rb"[^\n]{%d}" % (MAX_LINE_BYTES + 1))
_LONE_CR = re.compile(rb"\r(?!\n|\Z)")
_START_TAG = re.compile(rb"<[^\s/>]+(?:\s+[^\s=/>]+\s*=\s*(?:\"[^\"]*\"|'[^']*'))*")
_ATTRIBUTE = re.compile(rb"([^\s=/>]+)\s*=\s*(\"[^\"]*\"|'[^']*')")
_BREAK = re.compile(r"[\t\n\r]")
_BROKEN_VALUE = re.compile(rb"=\s*(\"[^\"]*[\t\n\r][^\"]*\"|'[^']*[\t\n\r][^']*')")


class _Refused(Exception):
    """Raised inside the parser's handlers: the message, after 'file: line N: '."""


def read_urdf(path):
    """The root element of the URDF at ``path``, a <robot> with a name; UserError naming the
    file (and the line) when it is no regular file, too large, not UTF-8 or not XML, or holds
    what PyBullet would read differently (module docstring)."""
    raw = _read_bytes(path)
    for pattern, problem in ((_LONG_LINE, f"expected lines of at most {MAX_LINE_BYTES:,} bytes (PyBullet breaks "
                                          f"a longer line in two), found a longer one"),
                             (_LONE_CR, "expected lines that end in \\n or \\r\\n, found a lone \\r (PyBullet "
                                        "drops the rest of the line after it)")):
        found = pattern.search(raw)
        if found:
            line = raw.count(b"\n", 0, found.start()) + 1
            raise UserError(f"{path}: line {line}: {problem}")
    root = _parse(path, raw)
    if root.tag != "robot" or not root.get("name"):
        raise UserError(f"{path}: expected a <robot name=...> element at the top, found <{root.tag}> "
                        f"{'without a name' if root.tag == 'robot' else ''}".rstrip())
    return root


def _read_bytes(path):
    """The bytes of regular file ``path``: at most MAX_URDF_BYTES, valid UTF-8."""
    raw = read_bounded(path, MAX_URDF_BYTES, "URDF", prefix="cannot read the URDF: ")
    try:
        raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise UserError(f"{path}: cannot read the URDF: expected UTF-8 text, found byte 0x{raw[exc.start]:02x} "
                        f"at offset {exc.start}") from None
    return raw


def _check_values(tag, attributes, raw, start):
    """_Refused when an attribute of the start tag at byte ``start`` of ``raw`` holds a tab or
    line break, written out (expat reads it as a space, tinyxml2 keeps it) or as a reference."""
    written = {name.decode(): value.decode()[1:-1] for name, value in
               _ATTRIBUTE.findall(_START_TAG.match(raw, start).group())}
    for name, value in attributes.items():
        if _BREAK.search(value) or _BREAK.search(written.get(name, "")):
            raise _Refused(f"<{tag} {name}>: expected a value without tabs or line breaks (PyBullet "
                           f"splits numbers on spaces only), found {written.get(name, value)!r}")


def _parse(path, raw):
    """The element tree of ``raw``, refusing what tinyxml2 reads differently (module docstring)."""
    parser = expat.ParserCreate("utf-8")  # whatever the file declares: PyBullet reads its bytes as UTF-8
    builder = ET.TreeBuilder()
    depth = elements = 0
    # a tab or line break between quotes somewhere (or a character reference): look at each start tag
    suspect = _BROKEN_VALUE.search(raw) is not None or b"&#" in raw

    def start(tag, attributes):
        nonlocal depth, elements
        depth, elements = depth + 1, elements + 1
        if depth > MAX_DEPTH:
            raise _Refused(f"<{tag}>: expected elements nested at most {MAX_DEPTH} deep (PyBullet's limit)")
        if elements > MAX_ELEMENTS:
            raise _Refused(f"<{tag}>: expected at most {MAX_ELEMENTS:,} elements in the file")
        if suspect:
            _check_values(tag, attributes, raw, parser.CurrentByteIndex)
        builder.start(tag, attributes)

    def end(tag):
        nonlocal depth
        depth -= 1
        builder.end(tag)

    def entity(name, *_):
        raise _Refused(f"<!ENTITY {name}>: expected no entity declarations (PyBullet does not expand them)")

    def instruction(target, _):
        raise _Refused(f"<?{target}?>: expected no processing instructions (PyBullet refuses them)")

    parser.StartElementHandler, parser.EndElementHandler = start, end
    parser.CharacterDataHandler = builder.data
    parser.EntityDeclHandler, parser.ProcessingInstructionHandler = entity, instruction
    try:
        parser.Parse(raw, True)
    except _Refused as exc:
        raise UserError(f"{path}: line {parser.CurrentLineNumber}: {exc}") from None
    except expat.ExpatError as exc:
        raise UserError(f"{path}: cannot read the URDF: {exc}") from None
    return builder.close()
