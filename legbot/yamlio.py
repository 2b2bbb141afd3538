"""YAML reading that remembers where each value came from, for file:line error messages.

Hostile input is refused before it is built: a file larger than ``MAX_FILE_BYTES``, nesting
deeper than ``MAX_DEPTH`` and anchors/aliases whose expansion passes ``MAX_NODES`` nodes (the
"billion laughs" shape) are each one UserError, found in a single pass over the parser's events.
"""

import copy
import os
import pathlib
import re
import stat

import yaml

from legbot.errors import UserError

MAX_FILE_BYTES = 4 * 1024 * 1024  # a scenario or sweep file; the shipped ones are < 3 kB
MAX_DEPTH = 64  # nested mappings/lists; the scenario schema needs 5
MAX_NODES = 100_000  # scalars + collections after every alias is expanded
_INDEX = re.compile(r"-?[0-9]+")  # a list index in a dotted path: ASCII digits ('²'.isdigit() is true)

_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class Sourced:
    """Plain YAML data plus a map from path tuples to 'file:line' strings."""

    def __init__(self, data, lines):
        self.data = data
        self.lines = lines

    def locate(self, path):
        """'file:line' of the deepest known prefix of ``path``, or None."""
        path = tuple(path)
        while path:
            if path in self.lines:
                return self.lines[path]
            path = path[:-1]
        return self.lines.get((), None)


def _at(where, mark, numbered):
    """'file:line' (or just ``where`` for a one-line --set value)."""
    return f"{where}:{mark.line + 1}" if numbered and mark is not None else where


def _syntax_error(exc, where, numbered):
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    at = _at(where, mark, numbered)
    problem = getattr(exc, "problem", None) or getattr(exc, "reason", None) or str(exc).splitlines()[0]
    return UserError(f"{at}: YAML syntax error: {problem}")


def check_bounds(text, where, numbered=True):
    """Refuse ``text`` whose nesting passes MAX_DEPTH or whose alias expansion passes MAX_NODES.

    One pass over the parser's events; each anchor's expanded size is remembered, so an alias
    costs O(1) however large the tree it stands for.
    """
    sizes = {}  # anchor -> expanded node count
    stack = []  # [anchor, expanded node count] of each open collection
    total = 0  # every node once, an alias as the size of what it stands for
    try:
        for event in yaml.parse(text, Loader=_LOADER):
            if isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
                stack.append([event.anchor, 1])
                if len(stack) > MAX_DEPTH:
                    raise UserError(f"{_at(where, event.start_mark, numbered)}: nested deeper than {MAX_DEPTH} "
                                    f"levels; expected a scenario-shaped file")
                added = 1
            elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
                anchor, size = stack.pop()
                if anchor is not None:
                    sizes[anchor] = size
                if stack:
                    stack[-1][1] += size
                continue
            elif isinstance(event, yaml.AliasEvent):
                added = sizes.get(event.anchor, 1)  # an undefined alias is the composer's error
            elif isinstance(event, yaml.ScalarEvent):
                added = 1
                if event.anchor is not None:
                    sizes[event.anchor] = 1
            else:
                continue
            if stack and not isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
                stack[-1][1] += added
            total += added
            if total > MAX_NODES:
                raise UserError(f"{_at(where, event.start_mark, numbered)}: expands to more than {MAX_NODES} "
                                f"values (anchors and aliases included); refusing to expand it")
    except yaml.YAMLError as exc:
        raise _syntax_error(exc, where, numbered) from None


class _Builder:
    """Plain data from a composed node tree, with 'file:line' of every path."""

    def __init__(self, filename, numbered=True):
        self.filename = filename
        self.numbered = numbered
        self.lines = {}
        self.constructor = yaml.constructor.SafeConstructor()

    def build(self, node, path=()):
        self.lines[path] = _at(self.filename, node.start_mark, self.numbered)
        if isinstance(node, yaml.MappingNode):
            result = {}
            for key_node, value_node in node.value:
                where = _at(self.filename, key_node.start_mark, self.numbered)
                if not isinstance(key_node, yaml.ScalarNode):
                    raise UserError(f"{where}: {'.'.join(map(str, path)) or '(top level)'}: expected a plain "
                                    f"key, found a {'list' if isinstance(key_node, yaml.SequenceNode) else 'mapping'}")
                key = key_node.value
                if key in result:
                    raise UserError(f"{where}: {'.'.join(map(str, path + (key,)))}: duplicate key {key!r}")
                result[key] = self.build(value_node, path + (key,))
            return result
        if isinstance(node, yaml.SequenceNode):
            return [self.build(v, path + (i,)) for i, v in enumerate(node.value)]
        try:
            return self.constructor.construct_object(node, deep=True)
        except (yaml.YAMLError, ValueError, OverflowError) as exc:
            problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
            raise UserError(f"{self.lines[path]}: {'.'.join(map(str, path)) or '(top level)'}: "
                            f"cannot read the value: {problem}") from None


def parse_text(text, where, numbered=True):
    """(data, lines) of YAML ``text``, bounded as described above; ``where`` names it in errors,
    followed by the line number when ``numbered``."""
    if "\x00" in text:
        raise UserError(f"{where}: expected a YAML text file, found binary data (a NUL byte)")
    check_bounds(text, where, numbered)
    try:
        node = yaml.compose(text, Loader=_LOADER)
    except yaml.YAMLError as exc:
        raise _syntax_error(exc, where, numbered) from None
    builder = _Builder(where, numbered)
    data = builder.build(node) if node is not None else None
    return data, builder.lines


def file_problem(path, lookup_errors=True):
    """Why ``path`` cannot be read as a regular file ("file not found", ...), or None if it can.

    A directory, FIFO or device would fail or block in read(); a symlink loop or a name longer
    than the system allows is an OSError, given here as its reason, or taken for no problem
    when not ``lookup_errors`` (for a caller whose own open() names it). A NUL byte, which no
    file name can hold, is always a problem."""
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        return "file not found"
    except OSError as exc:
        return f"cannot open the file ({exc.strerror})" if lookup_errors else None
    except ValueError:  # os.stat refuses a name with a NUL byte before asking the system
        return "cannot open the file (a NUL byte in its name)"
    if stat.S_ISDIR(mode):
        return "expected a regular file, found a directory"
    return None if stat.S_ISREG(mode) else "expected a regular file"


def read_bounded(path, limit_bytes, kind, prefix=""):
    """The bytes of regular file ``path`` if it holds at most ``limit_bytes``; a UserError naming
    ``path`` otherwise, its reason after ``prefix`` ("larger than the 4 MiB limit of a ``kind``")."""
    problem = file_problem(path)  # a FIFO would block the read, /dev/zero never end it
    if problem is not None:
        raise UserError(f"{path}: {prefix}{problem}")
    try:
        with open(path, "rb") as handle:
            raw = handle.read(limit_bytes + 1)
    except OSError as exc:  # no read permission
        raise UserError(f"{path}: {prefix or 'cannot read the file: '}{exc.strerror or exc}") from None
    if len(raw) > limit_bytes:
        raise UserError(f"{path}: {prefix}larger than the {limit_bytes // (1024 * 1024)} MiB limit of a {kind}")
    return raw


def _read_text(path):
    """The text of regular file ``path``, at most MAX_FILE_BYTES; a UserError otherwise."""
    raw = read_bounded(path, MAX_FILE_BYTES, "scenario or sweep file")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise UserError(f"{path}: expected UTF-8 text, found byte 0x{raw[exc.start]:02x} at offset "
                        f"{exc.start}") from None


def load_yaml(path, what="scenario fields"):
    """Read a YAML mapping from ``path``; a UserError for a missing, unreadable, oversized or
    hostile file, bad syntax, or a top level that is not a mapping (of ``what``, for the message)."""
    path = pathlib.Path(path)
    data, lines = parse_text(_read_text(path), str(path))
    if data is None:
        raise UserError(f"{path}: the file is empty; expected a YAML mapping")
    if not isinstance(data, dict):
        raise UserError(f"{path}:1: expected a mapping of {what} at the top level")
    return Sourced(data, lines)


def parse_value(text, origin):
    """One YAML value (a --set value), with the same bounds as a file; ``origin`` names it."""
    if len(text) > MAX_FILE_BYTES:
        raise UserError(f"{origin}: the value is longer than {MAX_FILE_BYTES} characters")
    data, _ = parse_text(text, origin, numbered=False)
    return data


def deep_merge(base, override):
    """``override`` merged into a copy of ``base``: mappings merge key by key, anything else replaces."""
    result = copy.deepcopy(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(result.get(key), dict):
            result[key] = deep_merge(result[key], value)
        else:
            result[key] = copy.deepcopy(value)
    return result


def set_path(data, dotted, value, origin):
    """Set ``data[a][b][0]...`` for dotted path 'a.b.0' to ``value``; list items by index.

    Missing mappings on the way are created. ``origin`` names the override in errors. Returns
    the path set, as a tuple of keys and (non-negative) list indexes.
    """
    keys = dotted.split(".")
    if "" in keys:
        raise UserError(f"{origin}: expected a dotted.path of names and list indexes, found an empty part")
    node = data
    path = []
    for depth, key in enumerate(keys):
        last = depth == len(keys) - 1
        if isinstance(node, list):
            if not _INDEX.fullmatch(key) or not -len(node) <= int(key) < len(node):
                raise UserError(f"{origin}: {'.'.join(keys[:depth + 1])}: expected a list index "
                                f"below {len(node)}, found {key!r}")
            key = int(key) % len(node)
        elif not isinstance(node, dict):
            raise UserError(f"{origin}: {'.'.join(keys[:depth])}: is not a mapping or list, cannot set {key!r}")
        path.append(key)
        if last:
            node[key] = value
            break
        if isinstance(node, dict) and key not in node and _INDEX.fullmatch(keys[depth + 1]):
            prefix = ".".join(keys[:depth + 1])
            raise UserError(f"{origin}: {prefix}: no list here to take item {keys[depth + 1]} of (the file does not "
                            f"set {prefix}); expected the whole list: --set {prefix}=[...]")
        node = node[key] if isinstance(node, list) else node.setdefault(key, {})
    return tuple(path)
