"""Running a sweep's runs on local processes, one fresh process per run, and stopping them.

One process per run (forked from the sweep process, which has everything imported) means a
run that dies (killed, out of memory) is one failed run: the others go on. SIGINT/SIGTERM to
the sweep process stops it: no queued run starts, running ones get SIGTERM and end
``interrupted`` with a complete log; a second signal kills them at once (their logs are then
readable up to their last chunk).
"""

import multiprocessing
import multiprocessing.connection
import signal

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class StopRequests:
    """SIGINT/SIGTERM counted instead of raising, for the time of a ``with`` block (main thread
    only); the previous handlers come back on exit."""

    def __init__(self):
        self.count = 0
        self._previous = {}

    @property
    def requested(self):
        """True once a stop signal arrived."""
        return self.count > 0

    def _request(self, signum, frame):
        self.count += 1

    def __enter__(self):
        try:
            for signum in STOP_SIGNALS:
                self._previous[signum] = signal.signal(signum, self._request)
        except ValueError:  # not the main thread: signals stay as they are
            pass
        return self

    def __exit__(self, *exc):
        for signum, handler in self._previous.items():
            signal.signal(signum, handler)


def _child(sweep, run, conn):
    """Worker process body: a stop signal before the step loop raises KeyboardInterrupt (the
    loop's own handler takes over while it runs); sends the error text or None."""
    from legbot.sweep import execute

    for signum in STOP_SIGNALS:
        signal.signal(signum, signal.default_int_handler)
    try:
        conn.send(execute(sweep, run, run.log_path.resolve()))
    except KeyboardInterrupt:
        conn.send(None)  # stopped before it started stepping; its log (if any) is not done
    finally:
        for signum in STOP_SIGNALS:  # a late stop signal must not break the process's exit
            signal.signal(signum, signal.SIG_IGN)
        conn.close()


def died(exitcode):
    """The error text of a worker that ended without reporting."""
    if exitcode is not None and exitcode < 0:
        try:
            name = signal.Signals(-exitcode).name
        except ValueError:  # a real-time signal has no name
            name = f"signal {-exitcode}"
        hint = "; out of memory?" if name == "SIGKILL" else ""
        return f"worker process died (killed by {name}{hint})"
    return f"worker process died (exit code {exitcode})"


def _result(receive, process):
    try:
        return receive.recv() if receive.poll() else died(process.exitcode)
    except EOFError:
        return died(process.exitcode)
    finally:
        receive.close()


def run_local(sweep, todo, jobs, stop, events):
    """Run ``todo`` with at most ``jobs`` processes at once. ``events.started(run)``,
    ``events.finished(run, error)`` and ``events.tick()`` (a few times a second) are called
    from this thread. Returns when all ran or, after a stop request, when the running ones
    ended."""
    import legbot.sim.loop  # noqa: F401  imported once here, inherited by every forked run

    context = multiprocessing.get_context("fork")
    queue = list(reversed(todo))
    running = {}  # sentinel -> (process, receiving end, run)
    signalled = 0
    while (queue and not stop.requested) or running:
        while queue and not stop.requested and len(running) < max(1, jobs):
            run = queue.pop()
            receive, send = context.Pipe(duplex=False)
            process = context.Process(target=_child, args=(sweep, run, send))  # not daemonic: a run may fork
            process.start()
            send.close()
            running[process.sentinel] = (process, receive, run)
            events.started(run)
        if stop.count > signalled:
            signalled = stop.count
            for process, _, _ in running.values():
                if signalled == 1:
                    process.terminate()  # SIGTERM: the run ends "interrupted" with a complete log
                else:
                    process.kill()
        for sentinel in multiprocessing.connection.wait(list(running), timeout=0.25):
            process, receive, run = running.pop(sentinel)
            process.join()
            events.finished(run, _result(receive, process))
        events.tick()
