"""Solve functions that misbehave on purpose, picked by the crank offset; imported by
the spawned workers of ``test_failures`` (so: a module, not a test file)."""

from __future__ import annotations

import os
import signal
import tempfile
import time
from pathlib import Path
from typing import Any

from api.worker import Progress, SolveOutput, solve
from solver import InputError
from solver.components import check_time

CRASH, SLOW_FOREVER, DEAF_FOREVER, SLOW, BAD_INPUT = 13.0, 14.0, 15.0, 16.0, 17.0
CHECKS_TIME = 18.0
"""A solve that runs for a minute unless its time limit stops it, as the solver's
components do (it checks :func:`solver.components.check_time` every 10 ms)."""
STOPPED_MARK = Path(tempfile.gettempdir()) / f"desaxe-test-stopped-{os.getuid()}"
"""Where the ``CHECKS_TIME`` solve writes how long it ran once it stops."""


def misbehave(request: dict[str, Any], progress: Progress | None = None) -> SolveOutput:
    offset = request["crank_offset_mm"]
    if offset == CRASH:
        os._exit(3)
    if offset == SLOW_FOREVER:
        time.sleep(60)
    if offset == DEAF_FOREVER:
        signal.signal(signal.SIGALRM, signal.SIG_IGN)  # only a kill stops this one
        time.sleep(60)
    if offset == SLOW:
        time.sleep(1.0)
    if offset == CHECKS_TIME:
        started = time.monotonic()
        try:
            while time.monotonic() - started < 60.0:
                check_time("a test's solve that checks its time")
                time.sleep(0.01)
        finally:
            STOPPED_MARK.write_text(f"{time.monotonic() - started:.3f}")
    if offset == BAD_INPUT:
        raise InputError(
            "crank_offset", 0.017, "|Co| <= {}", "made up for a test", bounds=(0.001,), unit="m"
        )
    return solve(request, progress)


def refuse(request: dict[str, Any], progress: Progress | None = None) -> SolveOutput:
    """Fails every solve at once: the fuzzer exercises the HTTP layer, not the solver."""
    raise InputError("crank_offset", 0.0, "none", "this test service solves nothing")
