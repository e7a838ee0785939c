"""What the pool's processes run. Pure: a request dict in, the exported result out.

Workers never open the database. They report "started" and progress through the
events queue the pool initializer hands them; the API process writes those and
the result. Every failure comes back as a :class:`SolveError` carrying text only
(a solver ``InputError`` as the 422 would say it: the request's field, value and
limit in its units, :mod:`api.export`), so it always crosses the process boundary
intact. The result is exported here too (:func:`api.export.summary` and
:func:`api.export.series`): the solver's SI in the API's names and units.
"""

from __future__ import annotations

import os
import signal
import sys
import time
from collections.abc import Callable
from typing import Any, NamedTuple, Protocol

import solver
from api import export
from api.schemas.case import CaseCreate
from api.schemas.paths import describe_input_error
from api.schemas.units import DEFAULT_ENGINE
from solver import InputError, run_case

Summary = dict[str, Any]
Series = dict[str, list[float]]
SolveOutput = tuple[Summary, Series]
Progress = Callable[[float], None]
SolveFn = Callable[[dict[str, Any], Progress | None], SolveOutput]


class SolveError(Exception):
    """A solve that failed; the message is what the job's ``error`` shows."""


class WorkerEvent(NamedTuple):
    kind: str
    """``started``, ``progress``, or ``ready`` (a pool process warm, no job)"""
    job_id: str
    attempt: str
    value: float
    """progress fraction; 0 for ``started``"""
    pid: int
    at: float
    """``time.time()`` in the worker"""


class EventSink(Protocol):
    def put(self, item: WorkerEvent | None) -> None: ...


def solve(request: dict[str, Any], progress: Progress | None = None) -> SolveOutput:
    """Validate the request with the API's schema, run the case, export it."""
    result = run_case(CaseCreate.model_validate(request).to_case(), progress)
    return export.summary(result), export.series(result)


WARM_REQUEST: dict[str, Any] = {
    "engine": DEFAULT_ENGINE,
    "operating_point": {"speed_rpm": 2000.0, "load": "full"},
    "crank_offset_mm": 0.0,
    "options": {"crank_step_deg": 10.0},
}
"""A tiny case (72 crank angles, every built component) through the API's own path."""

_events: EventSink | None = None
_timeout_s: float = 0.0


class _Timeout(BaseException):
    """Raised by SIGALRM; a BaseException so no ``except Exception`` swallows it."""


def _on_alarm(signum: int, frame: object) -> None:
    raise _Timeout


def init_worker(events: EventSink | None, timeout_s: float, warm: bool = True) -> None:
    """Pool initializer: keep the events queue, ignore Ctrl-C, warm the solver."""
    global _events, _timeout_s
    _events, _timeout_s = events, timeout_s
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the API process owns shutdown
    if timeout_s > 0:
        signal.signal(signal.SIGALRM, _on_alarm)
    if warm:
        solver.warm()  # every compiled kernel, built or loaded from the numba cache
        solve(WARM_REQUEST)
    _emit("ready", "", "", 0.0)  # /health says ok once every process has said this


def use_events(events: EventSink | None) -> None:
    """Where this process's events go, for hosts that start no pool initializer (Dask)."""
    global _events
    _events = events


def ping() -> int:
    """A no-op task; submitting one per worker starts the processes."""
    return os.getpid()


def _emit(kind: str, job_id: str, attempt: str, value: float) -> None:
    """Report an event; a dead channel (the manager process killed) loses the event,
    never the solve: the result still comes back through the task's future."""
    global _events
    if _events is None:
        return
    try:
        _events.put(WorkerEvent(kind, job_id, attempt, value, os.getpid(), time.time()))
    except Exception as exc:  # BrokenPipeError, ConnectionRefusedError, EOFError...
        print(
            f"desaxe worker {os.getpid()}: the event channel is gone ({type(exc).__name__}); "
            "events of this process are dropped until the pool is rebuilt",
            file=sys.stderr,
        )
        _events = None


def run(
    job_id: str,
    attempt: str,
    request: dict[str, Any],
    fn: SolveFn = solve,
    timeout_s: float | None = None,
) -> SolveOutput:
    """The pool task: announce the start, solve under the time limit, report progress.

    The limit (``timeout_s``, else the pool initializer's) holds twice: the solver's
    own cooperative :func:`solver.time_limit`, which stops it within a crank step in
    any thread, and in the local pool's processes ``SIGALRM`` as well, for code that
    never reaches a check (a compiled kernel, a test's sleeping solve)."""
    limit = _timeout_s if timeout_s is None else timeout_s
    try:  # every step inside: a failure of any is this solve's error, never lost
        _emit("started", job_id, attempt, 0.0)
        if _timeout_s > 0:
            signal.setitimer(signal.ITIMER_REAL, _timeout_s)
        with solver.time_limit(limit):
            return fn(request, lambda fraction: _emit("progress", job_id, attempt, fraction))
    except (_Timeout, solver.TimeLimitExceeded):
        raise SolveError(f"timed out after {limit:g} s") from None
    except InputError as exc:  # in the API's names and units, as a 422 would say it
        raise SolveError(describe_input_error(exc)[1]) from None
    except Exception as exc:
        raise SolveError(f"{type(exc).__name__}: {exc}") from None
    finally:
        if _timeout_s > 0:
            signal.setitimer(signal.ITIMER_REAL, 0.0)


def timed_task(fn: Callable[..., Any], timeout_s: float, *args: Any) -> Any:
    """``fn(*args)`` under the solve time limit: ``SIGALRM`` in a pool process, the
    solver's cooperative limit anywhere; past it a :class:`SolveError`."""
    try:
        if _timeout_s > 0:
            signal.setitimer(signal.ITIMER_REAL, timeout_s)
        with solver.time_limit(timeout_s):
            return fn(*args)
    except (_Timeout, solver.TimeLimitExceeded):
        raise SolveError(f"timed out after {timeout_s:g} s") from None
    finally:
        if _timeout_s > 0:
            signal.setitimer(signal.ITIMER_REAL, 0.0)
