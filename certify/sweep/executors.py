"""Where sweep points run: the calling process, local worker processes, or a Dask cluster.

:func:`results` yields each point's row as soon as it completes, whichever executor
runs it, so the sweep writes rows as they finish.  On SIGINT (KeyboardInterrupt) the
workers are stopped at once (local workers ignore SIGINT themselves and are
terminated; Dask futures are cancelled), so the command stops within a second with
every completed row kept.
"""

from __future__ import annotations

import multiprocessing
import signal
from collections.abc import Callable, Iterable, Iterator
from typing import Any

from certify.errors import ParameterError


def _ignore_sigint() -> None:
    # workers leave SIGINT to the parent, which terminates them: no tracebacks from half-finished points
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _inline(fn: Callable, points: list) -> Iterator[Any]:
    for p in points:
        yield fn(p)


def _spawn_pool(workers: int) -> tuple[Any, Any]:
    """(a pool of ``workers`` spawned processes that start with SIGINT ignored, the signal mask to restore).

    A Ctrl-C reaches every process of the terminal's group.  A worker still starting up (importing certify,
    before :func:`_ignore_sigint` runs) would print a KeyboardInterrupt traceback; an ignored signal stays
    ignored across exec, so the workers are spawned while SIGINT is ignored here.  It is also blocked here
    meanwhile, and Linux keeps a blocked signal pending even while it is ignored: the caller lifts the block
    inside the try that stops the pool, so a Ctrl-C of those milliseconds is raised there, not lost.
    """
    context = multiprocessing.get_context("spawn")
    if not hasattr(signal, "pthread_sigmask"):  # pragma: no cover - not POSIX
        return context.Pool(workers, initializer=_ignore_sigint), None
    # the pool would start multiprocessing's resource tracker, which unblocks SIGINT when it has started it
    # (and a Ctrl-C then met the ignored disposition and was lost): start it first, outside the window
    from multiprocessing import resource_tracker  # deferred on purpose: POSIX only

    resource_tracker.ensure_running()
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    handler = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        pool = context.Pool(workers, initializer=_ignore_sigint)
    except BaseException:
        signal.signal(signal.SIGINT, handler)
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)
        raise
    signal.signal(signal.SIGINT, handler)  # still blocked: a pending Ctrl-C waits for the caller
    return pool, mask


def _processes(fn: Callable, points: list, workers: int) -> Iterator[Any]:
    pool, mask = _spawn_pool(workers)
    try:
        if mask is not None:
            signal.pthread_sigmask(signal.SIG_SETMASK, mask)  # a Ctrl-C held back is raised here
        yield from pool.imap_unordered(fn, points, chunksize=1)
        pool.close()
    finally:
        pool.terminate()  # no-op after a clean close; stops every worker at once on an interrupt
        pool.join()


def connect(scheduler: Any):
    """A Dask client for ``scheduler`` (connected now, so a bad address fails before any output is written)."""
    try:
        from distributed import Client  # deferred on purpose: dask only for --scheduler
    except ImportError:  # pragma: no cover - dask[distributed] is a dependency
        raise ParameterError("--scheduler needs dask[distributed] installed") from None
    try:
        return Client(scheduler, timeout="10s") if isinstance(scheduler, str) else Client(scheduler)
    # ValueError: a malformed address ("", "foo", "tcp://"); AssertionError: distributed's loop runner asserts
    # when its event-loop thread has not started in time (seen on a loaded machine, for any address)
    except (OSError, TimeoutError, ValueError, AssertionError) as exc:
        raise ParameterError(f"--scheduler {scheduler!r}: cannot connect ({' '.join(str(exc).split())})") from None


def _dask(fn: Callable, points: list, client: Any) -> Iterator[Any]:
    from distributed import as_completed  # deferred on purpose: dask only for --scheduler

    futures = [client.submit(fn, p, pure=False) for p in points]
    try:
        for fut in as_completed(futures):
            yield fut.result()
    finally:
        client.cancel(futures)
        client.close()


def check_executor(workers: int, scheduler: Any) -> None:
    """Refuse a bad executor choice before any work (exit 2)."""
    if scheduler is None and (not isinstance(workers, int) or isinstance(workers, bool) or workers < 1):
        raise ParameterError(f"--workers must be a positive integer, got {workers!r}")


def results(fn: Callable, points: Iterable, *, workers: int = 1, client: Any = None) -> Iterator[Any]:
    """fn(point) for every point, yielded in completion order (see the module docstring).

    ``client``: a Dask client from :func:`connect` (then ``workers`` is ignored).
    """
    points = list(points)
    if not points:
        if client is not None:
            client.close()
        return iter(())
    if client is not None:
        return _dask(fn, points, client)
    if workers == 1 or len(points) == 1:
        return _inline(fn, points)
    return _processes(fn, points, min(workers, len(points)))


__all__ = ["results", "check_executor", "connect"]
