"""Run one shell command and measure it the way the OS sees it.

Wall time is taken around the whole process (spawn to reap), peak memory is the
``ru_maxrss`` that ``wait4`` reports for it (the largest resident set of it and
of the descendants it waited for), so a planner is charged for its start-up,
its solvers and its output, not only for what it says it spent.

Linux counts in a process's ``ru_maxrss`` the memory of the process it was
forked from, as it was at the ``exec``: a command forked straight from this
Python process would be charged for the harness (hundreds of MiB under pytest).
So the command is forked by a small ``/bin/sh`` instead, which starts it in the
background and exits; this process is a child subreaper (``prctl``), so the
orphaned command becomes its child and is reaped here with its own usage. The
command waits on a pipe until then, so that it cannot end before it is ours.

Each command runs in a process group of its own: at the time limit the whole
group is killed, and so is anything it left behind when it exits.
"""
from __future__ import annotations

import ctypes
import functools
import os
import shlex
import signal
import subprocess
import threading
import time
from pathlib import Path

from ..record import record

PR_SET_CHILD_SUBREAPER = 36
_live: set[int] = set()          # process groups still running, for kill_running()
_live_lock = threading.Lock()


@record(frozen=True)
class Measurement:
    exit_code: int | None        # None when the process died of a signal
    signal: int | None
    timed_out: bool              # killed by us at the time limit
    wall: float                  # seconds
    max_rss: int                 # bytes


def measure(command: str, stdout: Path, stderr: Path, time_limit: float,
            env: dict[str, str] | None = None) -> Measurement:
    """Run ``command`` with ``/bin/sh``, its output into the two files, for at most
    ``time_limit`` seconds of wall time."""
    _become_subreaper()
    pid_file = stdout.with_name(stdout.name + ".pid")
    launcher = (f"exec 3<&0 </dev/null\n"              # fd 3: the gate; the command reads nothing
                f"{{ read -r _ <&3; exec 3<&-\n{command}\n}} &\n"
                f"echo $! > {shlex.quote(str(pid_file))}\n")
    gate, opener = os.pipe()
    with open(stdout, "wb") as out, open(stderr, "wb") as err:
        started = time.perf_counter()
        shell = subprocess.Popen(["/bin/sh", "-c", launcher], stdin=gate, stdout=out, stderr=err,
                                 env=env, start_new_session=True)
    os.close(gate)
    group = shell.pid
    with _live_lock:
        _live.add(group)
    expired = threading.Event()

    def expire() -> None:
        expired.set()
        _kill_group(group)

    timer = threading.Timer(time_limit, expire)
    timer.start()
    try:
        shell.wait()
        pid = int(pid_file.read_text())
        pid_file.unlink()
        os.write(opener, b"\n")
        _, status, usage = os.wait4(pid, 0)
    finally:
        timer.cancel()
        wall = time.perf_counter() - started
        os.close(opener)
        _kill_group(group)                   # whatever the command left running
        _reap(group)
        with _live_lock:
            _live.discard(group)
    code = os.waitstatus_to_exitcode(status)
    return Measurement(exit_code=code if code >= 0 else None, signal=-code if code < 0 else None,
                       timed_out=expired.is_set() and wall >= time_limit, wall=wall,
                       max_rss=usage.ru_maxrss * 1024)   # Linux reports KiB


def kill_running() -> None:
    """Kill every command still running (on interrupt: they are not in our process group)."""
    with _live_lock:
        groups = list(_live)
    for group in groups:
        _kill_group(group)


@functools.cache
def _become_subreaper() -> None:
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0) != 0:
        raise OSError(ctypes.get_errno(), "casplan bench needs Linux's PR_SET_CHILD_SUBREAPER")


def _kill_group(group: int) -> None:
    try:
        os.killpg(group, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def _reap(group: int, patience: float = 1.0) -> None:
    """Reap what the killed group left to us (its orphans are our children now)."""
    deadline = time.monotonic() + patience
    while True:
        try:
            pid, _ = os.waitpid(-group, os.WNOHANG)
        except ChildProcessError:
            return
        if pid == 0:
            if time.monotonic() > deadline:
                return
            time.sleep(0.01)
