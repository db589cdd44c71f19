"""How a run stops on a signal: a trial marks itself interrupted, and no process trains on.

SIGTERM (`kill`, a scheduler) and Ctrl-C end the trials that are running at the end of
their step, each writing a checkpoint of that step (job.py, STOP_WRITE_S) and `interrupted`
into its meta.json, so `mrbench ls` shows it and a second run resumes it from there.
`mrbench run` passes SIGTERM to the worker processes of its sweep; a worker whose trial was
stopped leaves rather than take the sweep's next trial.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import time
from typing import Any

from mrbench.machine.procs import alive, children

COMMAND_PID = "MRBENCH_COMMAND_PID"  # `mrbench run` sets it: which process is the command


class Interrupt:
    """SIGTERM or SIGINT during a trial. Between steps (`defer`) it is noted, and the trial
    stops at the end of its step, where its state is whole and can be checkpointed; during
    an evaluation, which the state holds only once it has ended, KeyboardInterrupt comes at
    once, and at the step's end where that one was lost.

    A handler runs wherever the main thread is, and an exception raised inside a finalizer
    is printed ("Exception ignored in …") and dropped. rerun's `RecordingStream.__del__`
    flushes: of 200 SIGTERMs sent while streams were opened, logged to and closed in a
    loop, 36 were lost that way. A trial sent one right after a checkpoint (where its
    recording's stream is closed and the next opened) ran on in 1 of 132 tries beside a busy
    core, and once in CI (tests/test_app.py).
    """

    def __init__(self) -> None:
        self.signum: int | None = None
        self.defer = False  # the trial stops at its step's end (StoreHook sets it)

    def __call__(self, signum: int, frame: Any) -> None:
        if self.signum is not None:  # a second one (a group's and its parent's): stopping
            return  # already, and raising now could cut the write of "interrupted"
        self.signum = signum
        if not self.defer:
            raise KeyboardInterrupt(f"signal {signum}")


def handle(signums: tuple[int, ...], handler: Any) -> dict[int, Any]:
    """Install `handler` for each signal Python would turn into KeyboardInterrupt anyway
    (SIGTERM; SIGINT where it has Python's default handler, not where a launcher ignores
    it); the handlers replaced, to put back."""
    previous = {}
    for signum in signums:
        current = signal.getsignal(signum)
        if signum == signal.SIGTERM or current is signal.default_int_handler:
            previous[signum] = signal.signal(signum, handler)
    return previous


def leave_if_a_worker(signum: int | None) -> None:
    """A launcher's worker process (joblib's, not `mrbench run`'s own) whose trial a signal
    stopped exits here. Otherwise it hands the interrupt back and takes the sweep's next
    trial: measured, after SIGTERM to the whole group or to `mrbench run` alone, a worker
    trained the next trial on, orphaned, minutes after its parent had gone.

    It leaves only once its sibling workers have stopped too (they ignore the signal from
    then on, or are gone), for at most SIBLINGS_S: loky SIGKILLs the other workers as soon
    as one exits, and a sibling still ending its step would lose its checkpoint."""
    if signum is None or os.environ.get(COMMAND_PID, str(os.getpid())) == str(os.getpid()):
        return
    signal.signal(signum, signal.SIG_IGN)  # stopped: what the siblings wait for
    deadline = time.monotonic() + SIBLINGS_S
    while time.monotonic() < deadline and children(os.getppid(), signum, but=os.getpid()):
        time.sleep(0.05)
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(128 + signum)


SIBLINGS_S = 30  # a step and its checkpoint: under 2 s at the paper's sizes


def stop_with_the_workers(signum: int, frame: object) -> None:
    """SIGTERM to `mrbench run` (`kill PID`): pass it to the worker processes of its sweep,
    wait until they have marked their trials interrupted and gone, then stop as Ctrl-C
    stops it. Without it the workers trained on, orphaned (`leave_if_a_worker`)."""
    signal.signal(signum, signal.SIG_IGN)  # once: a scheduler may send it to every process
    workers = children(os.getpid(), signum)
    for pid in workers:
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signum)
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and any(alive(pid) for pid in workers):
        time.sleep(0.05)
    raise KeyboardInterrupt(f"signal {signum}")
