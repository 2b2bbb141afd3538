"""Typed, frozen configuration objects built from plain YAML data.

A config class is a frozen dataclass; each field may carry metadata with ``doc``, ``unit``,
``min``/``max`` (inclusive), ``gt`` (exclusive minimum) and ``choices``. ``build`` turns a
mapping into an instance and collects every problem, with its dotted path, instead of stopping
at the first one.
"""

import dataclasses
import datetime
import difflib
import math
import re
import types
import typing

# The longest run legbot allows (a scenario's duration_s), about 28 h of simulated time; the shipped
# scenarios run at most 600 s. A period or time limit past it never ends, and a rate below
# MIN_RATE_HZ (one sample per longest run: 1e-300 Hz was accepted) samples nothing.
MAX_DURATION_S = 100_000.0
MIN_RATE_HZ = 1 / MAX_DURATION_S
RATE_LIMIT_DOC = f"at least {MIN_RATE_HZ:g} Hz (one per {MAX_DURATION_S:,.0f} s, the longest run)"
PERIOD_LIMIT_DOC = f"at most {MAX_DURATION_S:,.0f} s (the longest run)"


def field(default=dataclasses.MISSING, *, doc, unit=None, factory=None, **limits):
    """A dataclass field with documentation, a unit and validation limits."""
    metadata = {"doc": doc, "unit": unit, **limits}
    if factory is not None:
        return dataclasses.field(default_factory=factory, metadata=metadata)
    return dataclasses.field(default=default, metadata=metadata)


class Problems:
    """Collects one-line problems; ``where(path)`` gives the 'file:line: path' prefix."""

    def __init__(self, locate=None):
        self.lines = []
        self._locate = locate or (lambda path: None)

    def add(self, path, message):
        """Record a problem at dotted ``path``."""
        location = self._locate(path)
        dotted = ".".join(str(p) for p in path) or "(top level)"
        prefix = f"{location}: " if location else ""
        self.lines.append(f"{prefix}{dotted}: {message}")


def type_name(tp):
    """A short human name for a field type, used in messages and docs."""
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        return " or ".join(type_name(a) for a in args) + " or null"
    if origin in (tuple,):
        args = typing.get_args(tp)
        if len(args) == 2 and args[1] is Ellipsis:
            return f"list of {type_name(args[0])}"
        return f"list of {len(args)} numbers"
    if origin is list:
        return f"list of {type_name(typing.get_args(tp)[0])}"
    if origin is dict or tp is dict:
        return "mapping"
    if dataclasses.is_dataclass(tp):
        return "mapping"
    return {float: "number", int: "integer", str: "string", bool: "true/false"}.get(tp, str(tp))


def _describe(value):
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) >= 10**18:
        return f"an integer of {len(str(abs(value)))} digits"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return f"a list of {len(value)}"
    if value is None:
        return "null"
    if isinstance(value, (datetime.date, bytes)):  # what YAML reads from 2020-01-01 or !!binary
        shown = value.isoformat() if isinstance(value, datetime.date) else f"{len(value)} bytes"
        return f"a YAML {'date' if isinstance(value, datetime.date) else 'binary'} value ({shown}; quote text)"
    text = repr(value)
    return text if len(text) <= 80 else f"{text[:77]}..."


# a number YAML 1.1 reads as text: an exponent without a '.' in the mantissa or without a sign (1e-5, 1.5e3)
_TEXT_EXPONENT = re.compile(r"[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)[eE][-+]?[0-9]+")


def _exponent_hint(value):
    """For text like '1e-5', how to write it so that YAML reads a number; else ""."""
    if not isinstance(value, str) or not _TEXT_EXPONENT.fullmatch(value):
        return ""
    number = float(value)
    if not math.isfinite(number):
        return ""
    text = repr(number)
    written = text.replace("e", ".0e", 1) if "e" in text and "." not in text else text
    return f" (YAML reads {value} as text; write {written})"


def convert(tp, value, path, problems):
    """Convert ``value`` to type ``tp``; on failure record a problem and return None."""
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        if value is None:
            return None
        return convert(args[0], value, path, problems)
    if dataclasses.is_dataclass(tp):
        return build(tp, value, path, problems)
    if origin is tuple:
        args = typing.get_args(tp)
        if not isinstance(value, list):
            problems.add(path, f"expected {type_name(tp)}, found {_describe(value)}")
            return None
        if len(args) == 2 and args[1] is Ellipsis:
            items = [convert(args[0], v, path + (i,), problems) for i, v in enumerate(value)]
            return tuple(items)
        if len(value) != len(args):
            problems.add(path, f"expected {type_name(tp)}, found {_describe(value)}")
            return None
        return tuple(convert(a, v, path + (i,), problems) for i, (a, v) in enumerate(zip(args, value)))
    if origin is dict or tp is dict:
        if not isinstance(value, dict):
            problems.add(path, f"expected a mapping, found {_describe(value)}")
            return None
        return dict(value)
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            problems.add(path, f"expected a number, found {_describe(value)}{_exponent_hint(value)}")
            return None
        if abs(value) > 1e300 or (isinstance(value, float) and not math.isfinite(value)):  # .nan, .inf, 10**400
            problems.add(path, f"expected a finite number, found {_describe(value)}")
            return None
        return float(value)
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            problems.add(path, f"expected an integer, found {_describe(value)}")
            return None
        if not -2**63 <= value < 2**63:
            problems.add(path, f"expected an integer that fits in 64 bits, found {_describe(value)}")
            return None
        return value
    if tp is bool:
        if not isinstance(value, bool):
            problems.add(path, f"expected true or false, found {_describe(value)}")
            return None
        return value
    if tp is str:
        if not isinstance(value, str):
            problems.add(path, f"expected a string, found {_describe(value)}")
            return None
        return value
    raise TypeError(f"unsupported config type {tp!r}")


def _check_limits(meta, value, path, problems):
    unit = f" {meta['unit']}" if meta.get("unit") else ""
    numbers = value if isinstance(value, tuple) else (value,)
    for number in numbers:
        if not isinstance(number, (int, float)) or isinstance(number, bool):
            continue
        if "gt" in meta and not number > meta["gt"]:
            problems.add(path, f"expected a value > {meta['gt']}{unit}, found {number!r}")
            return
        if "min" in meta and number < meta["min"]:
            problems.add(path, f"expected a value >= {meta['min']}{unit}, found {number!r}")
            return
        if "max" in meta and number > meta["max"]:
            problems.add(path, f"expected a value <= {meta['max']}{unit}, found {number!r}")
            return
    if "choices" in meta and value not in meta["choices"]:
        close = difflib.get_close_matches(str(value), [str(c) for c in meta["choices"]], n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        choices = ", ".join(str(c) for c in meta["choices"])
        problems.add(path, f"expected one of {choices}, found {value!r}{hint}")


def unknown_key_message(key, known):
    """'unknown key X (did you mean Y?); expected one of ...' for a mapping."""
    close = difflib.get_close_matches(str(key), known, n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    return f"unknown key {key!r}{hint}; expected one of {', '.join(known)}"


def build(cls, data, path=(), problems=None):
    """Build config class ``cls`` from mapping ``data``; problems go to ``problems``.

    Without a ``problems`` collector, raises ValueError listing every problem.
    """
    own = problems is None
    problems = problems or Problems()
    if data is None:
        data = {}
    if not isinstance(data, dict):
        problems.add(path, f"expected a mapping, found {_describe(data)}")
        return None
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    for key in data:
        if key not in fields:
            problems.add(path + (key,), unknown_key_message(key, list(fields)))
    hints = typing.get_type_hints(cls)
    values = {}
    for name, f in fields.items():
        if name in data:
            value = convert(hints[name], data[name], path + (name,), problems)
            if value is not None:
                _check_limits(f.metadata, value, path + (name,), problems)
            values[name] = value
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            problems.add(path + (name,), f"required field missing; expected {type_name(hints[name])}")
            values[name] = None
    if own and problems.lines:
        raise ValueError("\n".join(problems.lines))
    try:
        return cls(**values)
    except (TypeError, ValueError) as exc:
        problems.add(path, str(exc))
        if own:
            raise ValueError("\n".join(problems.lines)) from None
        return None


def to_plain(obj):
    """A config object as plain data (dicts, lists, numbers), for YAML output and logs."""
    if dataclasses.is_dataclass(obj):
        return {f.name: to_plain(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, (tuple, list)):
        return [to_plain(v) for v in obj]
    if isinstance(obj, dict):
        return {k: to_plain(v) for k, v in obj.items()}
    return obj


def _shown(value):
    """A default value as a scenario author would write it in YAML."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f"`{value}`" if value else '""'
    if isinstance(value, (tuple, list)):
        return "[" + ", ".join(_shown(v).strip("`") for v in value) + "]"
    if isinstance(value, dict):
        return "{}" if not value else repr(value)
    return f"{value:g}" if isinstance(value, float) else repr(value)


def describe_fields(cls, prefix=""):
    """Rows (dotted name, type, unit, default, doc) for a config class, nested ones expanded.

    The type says "one of ..." for a field with ``choices``; a field whose metadata has
    ``required=True`` (one the loader demands although the class gives it a default) reads
    "required", one with ``shown_default`` (a default the loader fills in) shows that text;
    both drop "or null" from the type.
    """
    rows = []
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        if not f.init:
            continue
        tp = hints[f.name]
        inner = [a for a in typing.get_args(tp) if a is not type(None)] or [tp]
        name = f"{prefix}{f.name}"
        filled = f.metadata.get("required") or "shown_default" in f.metadata
        shown_type = type_name(inner[0] if filled else tp)
        if f.metadata.get("required"):
            default = "required"
        elif "shown_default" in f.metadata:
            default = f.metadata["shown_default"]
        elif f.default is not dataclasses.MISSING:
            default = _shown(f.default) if not dataclasses.is_dataclass(f.default) else "see below"
        elif f.default_factory is not dataclasses.MISSING:
            produced = f.default_factory()
            default = "see below" if dataclasses.is_dataclass(produced) else _shown(to_plain(produced))
        else:
            default = "required"
        if "choices" in f.metadata:
            shown_type += ": one of " + ", ".join(f"`{c}`" for c in f.metadata["choices"])
        rows.append((name, shown_type, f.metadata.get("unit") or "", default, f.metadata.get("doc", "")))
        if dataclasses.is_dataclass(inner[0]):
            rows.extend(describe_fields(inner[0], prefix=f"{name}."))
    return rows
