"""Signals during an optimisation: SIGINT/SIGTERM stop the run after the current
generation with its log finished; a second Ctrl-C ends it at once (the log is still
finished on the way out)."""

from __future__ import annotations

import contextlib
import dataclasses
import signal
import threading
from pathlib import Path
from typing import IO

from suspga.cli.output import Progress
from suspga.optim.termination import RunStopped, StopRequest


@dataclasses.dataclass
class Run:
    """A supervised run: its stop request, and whether a second Ctrl-C cut it short."""

    stop: StopRequest = dataclasses.field(default_factory=StopRequest)
    interrupted: bool = False

    @property
    def status(self) -> int:
        """The exit status of a run cut short: 143 for SIGTERM, else 130."""
        return 143 if self.stop.reason == "terminated" else 130


@contextlib.contextmanager
def supervised(progress: Progress | None, log_path: Path | None, err: IO[str]):
    """Runs an optimisation under graceful signals; a second Ctrl-C ends it at once
    (the log is still finished on the way out) and sets ``interrupted``."""
    run = Run()
    try:
        with graceful_signals(run.stop):
            yield run
    except (KeyboardInterrupt, RunStopped) as exc:
        run.interrupted = True
        if progress:
            progress.close()
        where = f"; log finished: {log_path}" if log_path else ""
        what = (
            f"{exc.reason} in the middle of a generation too long to wait for"
            if isinstance(exc, RunStopped)
            else "interrupted"
        )
        err.write(f"suspga: {what}{where}\n")
        return
    if progress:
        progress.close()


def stop_status(reason: str, generation: int, log_path: Path | None, err: IO[str]) -> int:
    """Exit status of a finished run: 130/143 if a signal stopped it (said on stderr)."""
    status = {"interrupted": 130, "terminated": 143}.get(reason, 0)
    if status:
        where = f"; log finished: {log_path}" if log_path else ""
        err.write(f"suspga: {reason} after generation {generation}{where}\n")
    return status


@contextlib.contextmanager
def graceful_signals(stop_request: StopRequest):
    """SIGINT/SIGTERM ask the run to stop after the current generation; a second
    SIGINT interrupts at once (the log is still finished on the way out)."""

    def handler(signum: int, _frame: object) -> None:
        if signum == signal.SIGINT:
            if stop_request.reason is not None:
                raise KeyboardInterrupt
            stop_request.request("interrupted")
        else:
            stop_request.request("terminated")

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
