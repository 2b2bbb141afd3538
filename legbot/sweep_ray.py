"""Running a sweep's runs as Ray tasks (`legbot sweep --backend ray`, extra `legbot[cluster]`).

Each run is one task of one CPU, never retried (a failure is recorded like a failed local
process). At most as many tasks are in flight as the instance has CPUs, so after a stop request
no queued run starts; running ones are cancelled, which raises KeyboardInterrupt in the task,
caught by the step loop's handler: the run ends ``interrupted`` with a complete log. Paths
arrive absolute (see legbot.sweep.run_sweep): on a cluster the scenario files and ``--out``
must be on a file system every node mounts at the same path.
"""

import logging
import pathlib
import socket

from legbot.errors import UserError

LOCAL_OBJECT_STORE_BYTES = 200 * 1024 * 1024  # tasks exchange only run specs and error texts


def _task(sweep, run, log_path):
    """The body of one Ray task: the run, written to ``log_path``; its error text or None."""
    from legbot.sweep import execute

    return execute(sweep, run, pathlib.Path(log_path))


def _reachable(address, timeout_s=5.0):
    """A UserError unless ``address`` ("host:port" or "ray://host:port") accepts a TCP
    connection: Ray itself retries an unreachable head for minutes."""
    host, _, port = address.removeprefix("ray://").rpartition(":")
    if not host or not port.isdigit():
        return  # "auto" or another form Ray resolves itself
    try:
        socket.create_connection((host, int(port)), timeout=timeout_s).close()
    except OSError as exc:
        raise UserError(f"--address {address}: no Ray head answers there ({exc.strerror or exc}); expected "
                        f"the address printed by `ray start --head`") from None


def _start(ray, jobs, address):
    """Join the cluster at ``address``, or start a local instance of ``jobs`` CPUs; returns the
    number of tasks to keep in flight."""
    quiet = {"include_dashboard": False, "log_to_driver": False, "logging_level": logging.ERROR,
             "configure_logging": True}
    try:
        if address:
            _reachable(address)
            ray.init(address=address, **quiet)
            return max(1, int(ray.cluster_resources().get("CPU", 1)))
        ray.init(num_cpus=jobs, object_store_memory=LOCAL_OBJECT_STORE_BYTES, **quiet)
    except (ConnectionError, RuntimeError, ValueError) as exc:
        raise UserError(f"--address {address}: cannot start or join Ray: {str(exc).splitlines()[0]}") from None
    return jobs


def run_ray(sweep, todo, jobs, address, stop, events):
    """Run ``todo`` as Ray tasks; the same ``events`` calls as the local backend."""
    try:
        import ray
        from ray.exceptions import RayError, TaskCancelledError
    except ImportError:
        raise UserError("--backend ray: Ray is not installed; expected `pip install 'legbot[cluster]'`") from None
    if not todo:
        return
    started_here = not ray.is_initialized()
    capacity = _start(ray, jobs, address) if started_here else jobs
    try:
        remote = ray.remote(num_cpus=1, max_retries=0)(_task)
        queue = list(reversed(todo))
        running = {}  # ObjectRef -> RunSpec
        signalled = 0
        while (queue and not stop.requested) or running:
            while queue and not stop.requested and len(running) < capacity:
                run = queue.pop()
                running[remote.remote(sweep, run, str(run.log_path.resolve()))] = run
                events.started(run)
            if stop.count > signalled:
                signalled = stop.count
                for ref in running:
                    ray.cancel(ref, force=signalled > 1)
            ready, _ = ray.wait(list(running), num_returns=1, timeout=0.25)
            for ref in ready:
                run = running.pop(ref)
                try:
                    error = ray.get(ref)
                except TaskCancelledError:
                    error = None  # stopped on request: its log says "interrupted"
                except RayError as exc:  # the worker died (killed, out of memory) or the node went away
                    error = f"Ray task failed ({type(exc).__name__}: {str(exc).splitlines()[0]})"
                events.finished(run, error)
            events.tick()
    finally:
        if started_here:
            ray.shutdown()
