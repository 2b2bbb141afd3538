"""The `legbot` console script: imports nothing heavy itself, so a Ctrl-C while the CLI and its
modules load is the same "aborted" line and exit code 130 as a Ctrl-C later, not a traceback."""

import signal
import sys

_interrupted = []  # the SIGINTs our handler saw


def _on_interrupt(signum, frame):
    _interrupted.append(signum)
    raise KeyboardInterrupt


def _abort():
    sys.stderr.write("aborted\n")
    sys.exit(130)


def main():
    """Load legbot.cli and run it; a Ctrl-C that click does not handle prints "aborted" and exits 130.

    A Ctrl-C inside a C extension's import (pybullet importing numpy) comes out as an ImportError,
    or is swallowed by an optional import, so the handler notes that it fired. The handler is set
    inside the try: setting it runs Python code, during which a Ctrl-C already meets it."""
    try:
        signal.signal(signal.SIGINT, _on_interrupt)
        from legbot.cli import main as run_cli

        if _interrupted:
            _abort()
        run_cli()
    except KeyboardInterrupt:
        _abort()
    except Exception:
        if _interrupted:
            _abort()
        raise
