"""Limits on one run of a command: ``--time-limit`` and ``--memory-limit`` hold
over every phase (reading, grounding, encoding, solving, validating), and
Ctrl-C ends a run at once.

A command calls ``start`` as soon as it knows its limits; loops that can be
long call ``checkpoint``, which raises ``LimitReached`` once the time is up
(the command line reports it with exit status 1); clingo's search is given
``remaining()`` and interrupted then. clingo's grounding and other long calls
into C cannot be interrupted from Python: in the ``casplan`` process a watcher
thread (``watch``) ends the process shortly after the deadline, when the
memory limit is exceeded, or on Ctrl-C, whatever the main thread is doing.
"""
from __future__ import annotations

import os
import time

GRACE = 0.5          # seconds after the deadline before the watcher ends the process
POLL = 0.05          # seconds between the watcher's looks at the clock and the memory

_deadline: float | None = None
_memory: int | None = None             # bytes
began: float | None = None             # perf_counter at the start of the process, if known


class LimitReached(Exception):
    """The time limit passed: the run ends with status 1, without a result."""


def start(seconds: float | None = None, memory_mb: float | None = None) -> None:
    """Count ``seconds`` from the start of the process (``began``, set by the
    command line) or else from now; ``memory_mb`` is watched by ``watch``'s thread."""
    global _deadline, _memory
    _deadline = None if seconds is None else (began or time.perf_counter()) + seconds
    _memory = None if memory_mb is None else int(memory_mb * 2**20)


def remaining() -> float | None:
    """Seconds left before the deadline (0 once it has passed), or None."""
    return None if _deadline is None else max(0.0, _deadline - time.perf_counter())


def checkpoint() -> None:
    """LimitReached once the deadline has passed."""
    if _deadline is not None and time.perf_counter() >= _deadline:
        raise LimitReached("time limit reached")


def watch() -> None:
    """Start the watcher thread of this process. SIGINT is blocked in every other
    thread (those started later inherit the mask), so that it waits for the
    watcher, which takes it even while the main thread is inside clingo."""
    import _thread
    import signal
    signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    _thread.start_new_thread(_watcher, ())


def _watcher() -> None:
    import resource
    import signal
    while True:
        if signal.sigtimedwait({signal.SIGINT}, POLL) is not None:
            end("interrupted", 130)
        if _deadline is not None and time.perf_counter() >= _deadline + GRACE:
            end("time limit reached", 1)
        if _memory is not None and \
                resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024 > _memory:
            end(f"memory limit of {_memory / 2**20:g} MB reached", 1)


def end(reason: str, status: int) -> None:
    """End the process now, saying why (what is still buffered for stdout is
    dropped, so that no part of a plan is printed)."""
    os.write(2, f"casplan: {reason}\n".encode())
    os._exit(status)
