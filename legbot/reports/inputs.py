"""What a report is made from: the JSON files (a sweep's summary.json, a benchmark's cells.json),
one line naming the file and the entry when one is not what legbot wrote, instead of a traceback
from deep inside a table; and the logs of a directory that belong to the report."""

import json

from legbot.errors import UserError
from legbot.recording.reader import open_log
from legbot.yamlio import file_problem

NUMBER = (int, float)
OPTIONAL_NUMBER = (int, float, type(None))


def read_json(path):
    """The parsed JSON of the file at ``path``; UserError naming it when it cannot be read or parsed,
    or is not a regular file (a FIFO would block, /dev/zero be read without end)."""
    problem = file_problem(path)
    if problem is not None:
        raise UserError(f"{path}: cannot read the file: {problem}")
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise UserError(f"{path}: cannot read the file: {getattr(exc, 'strerror', None) or exc}") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise UserError(f"{path}: expected JSON as legbot writes it, found a syntax error ({exc})") from None
    except (RecursionError, ValueError) as exc:  # nested past the parser's depth; an integer of thousands of digits
        reason = "nested too deep" if isinstance(exc, RecursionError) else str(exc).split(";")[0]
        raise UserError(f"{path}: expected JSON as legbot writes it, found a value it cannot read ({reason})") from None


def read_wall_seconds(run_dir):
    """The sweep wall time (whole seconds) that make wrote into ``run_dir``/wall_seconds, or None
    when the file is absent; UserError naming it when it is not one whole number of seconds."""
    path = run_dir / "wall_seconds"
    if not path.is_file():
        return None
    try:
        text = path.read_text().strip()
    except (OSError, UnicodeDecodeError) as exc:
        raise UserError(f"{path}: cannot read the file: {getattr(exc, 'strerror', None) or exc}") from None
    if not text.isascii() or not text.isdigit() or len(text) > 12:
        raise UserError(f"{path}: expected the sweep's wall time as whole seconds (e.g. 2400), found {text[:40]!r}")
    return int(text)


NAMES = {dict: "a mapping", list: "a list", str: "a string", type(None): "null", bool: "true or false",
         int: "an integer", float: "a number"}


def _kind(value):
    return NAMES.get(type(value), type(value).__name__)


def _expected(kinds):
    """"a number or null" for (int, float, NoneType): an int is a number too."""
    names = [NAMES[k] for k in kinds if not (k is int and float in kinds)]
    return " or ".join(names)


def check_list(path, where, value):
    """``value`` (entry ``where`` of file ``path``) must be a list; returns it."""
    if not isinstance(value, list):
        raise UserError(f"{path}: {where}: expected a list, found {_kind(value)}")
    return value


def check_fields(path, where, value, fields, required=True):
    """``value`` (entry ``where`` of file ``path``, "" for the whole file) must be a mapping with
    each key of ``fields`` (key -> the type or tuple of types its value must have; a bool is not
    taken for a number), or without some of them when not ``required``; returns it."""
    if not isinstance(value, dict):
        raise UserError(f"{path}: {where or 'the file'}: expected a mapping, found {_kind(value)}")
    for key, kinds in fields.items():
        name = f"{where}.{key}" if where else key
        if key not in value:
            if not required:
                continue
            raise UserError(f"{path}: {name}: required field missing")
        kinds = kinds if isinstance(kinds, tuple) else (kinds,)
        found = value[key]
        if not isinstance(found, kinds) or (isinstance(found, bool) and bool not in kinds):
            raise UserError(f"{path}: {name}: expected {_expected(kinds)}, found {json.dumps(found)[:40]}")
    return value


def check_strings(path, where, value):
    """``value`` (entry ``where`` of file ``path``) must be a list of strings; returns it."""
    for i, item in enumerate(check_list(path, where, value)):
        if not isinstance(item, str):
            raise UserError(f"{path}: {where}.{i}: expected a string, found {json.dumps(item)[:40]}")
    return value


def logs_of(log_dir, wanted, what, hint, recursive=False):
    """The .mcap logs of directory ``log_dir`` (and its subdirectories when ``recursive``) whose
    scenario (a dict) ``wanted`` accepts, sorted (a log that cannot be read stays in: the report
    names it); UserError naming the directory, ``what`` the report wants and ``hint`` (how to make
    such logs) when there is none, so that another paper's logs do not make a report of nothing."""
    paths = sorted(log_dir.rglob("*.mcap") if recursive else log_dir.glob("*.mcap")) if log_dir.is_dir() else []
    kept = [path for path in paths if _accepts(wanted, path)]
    if not kept:
        found = (f"{len(paths)} .mcap log{'' if len(paths) == 1 else 's'}, none of {what}" if paths
                 else "no .mcap logs in this directory")
        raise UserError(f"{log_dir}: {found}; {hint}")
    return kept


def _accepts(wanted, path):
    try:
        return wanted(open_log(path).scenario())
    except UserError:
        return True
