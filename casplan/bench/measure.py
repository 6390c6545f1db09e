"""Run one shell command and measure it the way the OS sees it.

Wall time is taken around the whole process (spawn to reap), peak memory is the
``ru_maxrss`` that ``wait4`` reports for that child (the largest resident set of
it and of the descendants it waited for), so a planner is charged for its
start-up, its solvers and its output, not only for what it says it spent. Each
command runs in a process group of its own: at the time limit the whole group
is killed, and so is anything it left behind when it exits.
"""
from __future__ import annotations

import os
import signal
import subprocess
import threading
import time
from dataclasses import dataclass
from pathlib import Path

_live: set[int] = set()          # process groups still running, for kill_running()
_live_lock = threading.Lock()


@dataclass(frozen=True)
class Measurement:
    exit_code: int | None        # None when the process died of a signal
    signal: int | None
    timed_out: bool              # killed by us at the time limit
    wall: float                  # seconds
    max_rss: int                 # bytes


def measure(command: str, stdout: Path, stderr: Path, time_limit: float) -> Measurement:
    """Run ``command`` with ``/bin/sh -c``, its output into the two files, for at most
    ``time_limit`` seconds of wall time."""
    with open(stdout, "wb") as out, open(stderr, "wb") as err:
        started = time.perf_counter()
        process = subprocess.Popen(["/bin/sh", "-c", command], stdin=subprocess.DEVNULL,
                                   stdout=out, stderr=err, start_new_session=True)
    with _live_lock:
        _live.add(process.pid)
    expired = threading.Event()

    def expire() -> None:
        expired.set()
        _kill_group(process.pid)

    timer = threading.Timer(time_limit, expire)
    timer.start()
    try:
        _, status, usage = os.wait4(process.pid, 0)
    finally:
        timer.cancel()
        wall = time.perf_counter() - started
        _kill_group(process.pid)             # whatever the command left running
        with _live_lock:
            _live.discard(process.pid)
    process.returncode = os.waitstatus_to_exitcode(status)   # reaped here, not by Popen
    code = process.returncode
    return Measurement(exit_code=code if code >= 0 else None, signal=-code if code < 0 else None,
                       timed_out=expired.is_set() and wall >= time_limit, wall=wall,
                       max_rss=usage.ru_maxrss * 1024)   # Linux reports KiB


def kill_running() -> None:
    """Kill every command still running (on interrupt: they are not in our process group)."""
    with _live_lock:
        groups = list(_live)
    for group in groups:
        _kill_group(group)


def _kill_group(group: int) -> None:
    try:
        os.killpg(group, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
