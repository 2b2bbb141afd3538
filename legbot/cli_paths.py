"""Paths in and out of the CLI: the type of every path argument and option (click's Path,
except that an empty or blank value is refused: click would take "" for the current directory),
the checks of output directories and files made before the work that fills them, and ``echo``,
which prints a line holding a path as one line."""

import os
import tempfile

import click

from legbot.errors import UserError, one_line
from legbot.yamlio import file_problem


def echo(text, err=False):
    """Print one message line (on stderr with ``err``), its control characters escaped."""
    click.echo(one_line(text), err=err)


class NonEmptyPath(click.Path):
    """click.Path that refuses "" and whitespace-only values with one UserError line naming the option."""

    def convert(self, value, param, ctx):
        """The converted path; a UserError for an empty or blank ``value``."""
        if isinstance(value, str) and not value.strip():
            name = param.opts[0] if param is not None and param.param_type_name == "option" else \
                (param.human_readable_name if param is not None else "path")
            found = "an empty string" if not value else f"only blanks {value!r}"
            raise UserError(f"{name}: expected a path, found {found}")
        return super().convert(value, param, ctx)


def check_writable_dir(directory, origin):
    """Create ``directory`` if needed; a UserError naming ``origin`` if that fails or no file
    can be written there (caught before the work, not as a traceback after it). A file is
    written to find out, as sweeps do: root passes os.access on a read-only or /proc directory."""
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UserError(f"{origin}: cannot create the directory {directory} ({exc.strerror})") from None
    try:
        tempfile.TemporaryFile(dir=directory).close()
    except OSError as exc:
        raise UserError(f"{origin}: cannot write files in the directory {directory} ({exc.strerror})") from None


def check_output_files(paths, origin):
    """A UserError naming ``origin`` when a file of ``paths`` exists and is no regular file: a
    directory fails the write after the work, a FIFO blocks it for ever, a device swallows it."""
    for path in paths:
        if os.path.lexists(path):
            problem = file_problem(path, lookup_errors=False)
            if problem is not None:
                raise UserError(f"{origin}: {path}: {problem}")
