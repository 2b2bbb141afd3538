"""Which sweep the runs in an output directory belong to. `legbot sweep` and `legbot benchmark`
record in their --out (``IDENTITY_FILE``), before the first run, a digest of each run's
configuration (the sweep's shared part, e.g. the base scenario as resolved, and the run's own
log name, overrides, seed and scenario), and refuse an --out that holds runs of another sweep:

- a complete run whose configuration differs (its log would be skipped as done, mixing two
  configurations in one summary), or
- any run with a log (or kept analysis) that the new sweep does not have (the summary would be
  rewritten without it).

So the same sweep resumes as before, and so does one edited only in runs that are not complete
yet (they run again) or grown by runs (more seeds). A directory written before legbot kept the
file is taken as this sweep's when every log its summary.json lists is one of this sweep's runs."""

import hashlib
import json
import os
import pathlib
import tempfile

from legbot.errors import UserError

IDENTITY_FILE = "sweep-identity.json"
MAX_IDENTITY_BYTES = 64 << 20  # 100,000 runs of about 100 bytes each, with room to spare


def run_digests(source, runs):
    """{log name: digest} of ``runs``: ``source.configuration()`` (what every run shares) and
    each run's log name, overrides, seed and own scenario."""
    shared = json.dumps(source.configuration(), sort_keys=True, default=str)
    digests = {}
    for run in runs:
        own = json.dumps([shared, run.log_path.name, run.overrides, run.seed, run.scenario], sort_keys=True,
                         default=str)
        digests[run.log_path.name] = hashlib.sha256(own.encode("utf-8", "surrogatepass")).hexdigest()[:32]
    return digests


def _refusal(out_dir, whose, run_name, why):
    return UserError(f"--out {out_dir}: holds run {run_name} of {whose}, {why}; a sweep whose file, base scenario "
                     f"or suite was edited since counts as another; expected a new directory or this sweep's own: "
                     f"choose another --out, or remove {out_dir} to start this sweep afresh")


def _recorded(out_dir):
    """The content of ``out_dir``'s identity file, or None when there is none."""
    path = out_dir / IDENTITY_FILE
    try:
        with open(path, "rb") as handle:
            raw = handle.read(MAX_IDENTITY_BYTES + 1)
    except FileNotFoundError:
        return None
    except OSError as exc:
        raise UserError(f"--out {out_dir}: {IDENTITY_FILE}: cannot read the file ({exc.strerror})") from None
    try:
        recorded = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, ValueError, RecursionError):
        recorded = None
    runs = recorded.get("runs") if isinstance(recorded, dict) else None
    if len(raw) > MAX_IDENTITY_BYTES or not isinstance(runs, dict) or \
            not all(isinstance(value, str) for value in runs.values()):
        raise UserError(f"--out {out_dir}: {IDENTITY_FILE}: expected the run digests legbot writes there, found "
                        f"something else; choose another --out, or remove the file if the directory is this sweep's")
    return recorded


def _legacy_logs(out_dir):
    """The log names listed by ``out_dir``'s summary.json (an --out written before the identity
    file existed), or () when it has none that can be read."""
    try:
        with open(out_dir / "summary.json", "rb") as handle:
            rows = json.loads(handle.read(MAX_IDENTITY_BYTES).decode("utf-8"))
    except (OSError, UnicodeDecodeError, ValueError, RecursionError):
        return ()
    if not isinstance(rows, list):
        return ()
    return [os.path.basename(str(row["log"])) for row in rows if isinstance(row, dict) and "log" in row]


def _has_run(out_dir, name):
    """Whether recorded run ``name`` left a log or a kept analysis in ``out_dir`` (regular files
    only: the identity file is read back, and a FIFO in its place would block)."""
    from legbot.sweep_analysis import analysis_path, has_result

    log = out_dir / name
    if name != os.path.basename(name) or not name.endswith(".mcap"):
        return False
    return os.path.isfile(log) or (os.path.isfile(analysis_path(log)) and has_result(log))


def check_claim(out_dir, source, runs):
    """A UserError when ``out_dir`` holds runs of a sweep other than ``source``'s ``runs`` (see
    the module); returns this sweep's run digests. Nothing is written."""
    from legbot.sweep import run_is_done

    out_dir = pathlib.Path(out_dir)
    digests = run_digests(source, runs)
    if not os.path.isdir(out_dir):
        return digests
    recorded = _recorded(out_dir)
    if recorded is None:
        foreign = next((name for name in _legacy_logs(out_dir) if name not in digests), None)
        if foreign is not None:
            raise _refusal(out_dir, "another sweep", foreign, "which this sweep does not have (its summary.json "
                                                               "lists it)")
        return digests
    whose = f"another sweep ({str(recorded.get('sweep', 'unknown'))[:200]})"
    for name, digest in recorded["runs"].items():
        if digests.get(name) == digest or not _has_run(out_dir, name):
            continue
        if name not in digests:
            raise _refusal(out_dir, whose, name, "which this sweep does not have")
        if run_is_done(out_dir / name):
            raise _refusal(out_dir, whose, name, "complete, with another configuration than this sweep's run of "
                                                 "that name")
    return digests


def claim(out_dir, source, runs):
    """Check ``out_dir`` as ``check_claim`` does, then record there that its runs are this
    sweep's (their digests and the sweep file), written whole or not at all."""
    digests = check_claim(out_dir, source, runs)
    content = json.dumps({"sweep": str(pathlib.Path(source.source).resolve()), "runs": digests}, indent=0)
    handle = tempfile.NamedTemporaryFile("w", dir=out_dir, prefix=".sweep-identity-", delete=False)
    try:
        with handle:
            handle.write(content)
        os.replace(handle.name, pathlib.Path(out_dir) / IDENTITY_FILE)
    except OSError as exc:
        os.unlink(handle.name)
        raise UserError(f"--out {out_dir}: {IDENTITY_FILE}: cannot write the file ({exc.strerror})") from None

