"""The one error type for user mistakes, caught once at the CLI edge, and ``one_line``, which
keeps a message with a hostile path in it (a newline, a terminal escape) on one line."""

import re

# C0 controls, DEL, C1 controls (U+0085 is a line break), the Unicode line and paragraph
# separators, and the lone surrogates that stand for a file name's undecodable bytes
_UNPRINTABLE = re.compile("[\x00-\x1f\x7f-\x9f\u2028\u2029\udc80-\udcff]")
_NAMED = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}


def _escaped(match):
    char = match.group()
    if char in _NAMED:
        return _NAMED[char]
    code = ord(char)
    if 0xDC80 <= code <= 0xDCFF:  # os.fsdecode's stand-in for the byte code - 0xDC00
        return f"\\x{code - 0xDC00:02x}"
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}"


def one_line(text):
    """``text`` with every control character, line separator and undecodable file-name byte
    written as a backslash escape (\\n, \\x1b, \\u2028, \\xff): one printable line."""
    return _UNPRINTABLE.sub(_escaped, str(text))


class UserError(Exception):
    """A mistake in the user's input (scenario, log path, option).

    Each entry of ``problems`` is one complete line that names the file, the field and what
    was expected; the CLI prints them one per line and exits with code 2. A path or value with
    a line break or other control character in it is escaped (``one_line``), so the line stays one.
    """

    def __init__(self, problems):
        if isinstance(problems, str):
            problems = [problems]
        self.problems = [one_line(problem) for problem in problems]
        super().__init__("\n".join(self.problems))
