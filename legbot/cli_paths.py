"""Paths in and out of the CLI: the type of every path argument and option (click's Path,
except that an empty or blank value is refused: click would take "" for the current directory),
and ``echo``, which prints a line holding a path as one line."""

import click

from legbot.errors import UserError, one_line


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
