"""``/v1/sweeps`` and ``/v1/optimize`` (grids of cases, duty-cycle optimum), and the
server-sent events of cases, sweeps and optimisations.

The router's lifespan (merged into the app's by ``include_router``, inside it) builds
the :class:`~api.studies.SweepManager` on the app's job manager and store.

Events (``text/event-stream``, framed by sse-starlette): ``event: status`` with ``id:``
(the state, see :func:`event_id`), ``data: {"status", "progress"}`` and on the first a
``retry:``; a client reconnecting with ``Last-Event-ID`` is not sent that state again.
One on each change (snapshots: a quick step may be skipped, never reordered), the first at
once, the last a terminal status after which the stream ends; a ``: heartbeat``
comment after ``heartbeat_s`` without news keeps proxies from closing the connection.
Changes made in this process wake a stream at once; the state is read again every
``REREAD_S`` besides, so a case or sweep run by another replica is followed as closely.
"""

from __future__ import annotations

import asyncio
import functools
import json
from collections.abc import AsyncIterator, Awaitable, Callable
from contextlib import asynccontextmanager
from typing import Annotated, Any, Literal

from fastapi import (
    APIRouter,
    Body,
    Depends,
    FastAPI,
    Header,
    HTTPException,
    Path,
    Query,
    Request,
    Response,
)
from fastapi.openapi.models import Example
from fastapi.responses import HTMLResponse, JSONResponse, StreamingResponse
from sse_starlette import EventSourceResponse, ServerSentEvent

from api.plots import (
    FORMATS,
    MEDIA_TYPES,
    SWEEP_LAYOUTS,
    SWEEP_PLOTS,
    PlotUnavailable,
    render_sweep_plot,
)
from api.problems import problem
from api.report import sweep_report
from api.routes import ManagerDep, problem_responses
from api.routes.plots import PlotCacheDep, SizeDep, versions
from api.schemas.responses import TERMINAL
from api.schemas.sweeps import OptimizeCreate, OptimizePublic, SweepCreate, SweepPublic
from api.schemas.units import DEFAULT_ENGINE
from api.security import CallerDep
from api.studies import SweepFinished, SweepManager, SweepNotFound
from api.tables import ParquetUnavailable, flat_rows, to_csv, to_parquet

HEARTBEAT_S = 15.0
REREAD_S = 1.0
"""Seconds between reads of a streamed case or sweep without news: how soon a change
made by another replica (which publishes in its own process only) is seen."""
RETRY_AFTER_S = "2"


@asynccontextmanager
async def lifespan(app: FastAPI) -> AsyncIterator[None]:
    sweeps = SweepManager(
        app.state.manager,
        app.state.store,
        max_request_cost=app.state.settings.max_request_cost,
    )
    await sweeps.start()
    app.state.sweeps = sweeps
    try:
        yield
    finally:
        await sweeps.stop()


router = APIRouter(tags=["sweeps"], lifespan=lifespan)


def get_sweeps(request: Request) -> SweepManager:
    sweeps: SweepManager = request.app.state.sweeps
    return sweeps


SweepsDep = Annotated[SweepManager, Depends(get_sweeps)]
SweepId = Annotated[str, Path(max_length=64, description="The id from POST")]
HeartbeatQuery = Annotated[
    float, Query(ge=0.1, le=60, description="Seconds without news before a heartbeat comment")
]

_BEARINGS = {
    "engine": DEFAULT_ENGINE,
    "options": {"components": ["bearings"], "bearing_method": "mobility"},
}
SWEEP_EXAMPLES: dict[str, Example] = {
    "small": Example(
        summary="2 x 2 grid, crankshaft bearings by the mobility method (seconds)",
        value={
            "base": _BEARINGS,
            "crank_offsets_mm": [0, 12],
            "operating_points": [
                {"speed_rpm": 2000, "load": "full"},
                {"speed_rpm": 4000, "load": "part"},
            ],
            "objective": "bearings",
        },
    ),
    "paper": Example(
        summary="The paper's grid (Table 3): 7 offsets x 4 speeds x 2 loads, every component",
        value={
            "base": {"engine": DEFAULT_ENGINE},
            "crank_offsets_mm": [0, 5, 9, 12, 15, 20, 25],
            "operating_points": [
                {"speed_rpm": n, "load": load}
                for load in ("full", "part")
                for n in (1500, 2000, 3000, 4000)
            ],
            "objective": "skirt",
        },
    ),
}
OPTIMIZE_EXAMPLES: dict[str, Example] = {
    "duty": Example(
        summary="A part-load duty cycle, time-weighted, crankshaft bearings",
        value={
            "base": _BEARINGS,
            "operating_points": [
                {"speed_rpm": 2000, "load": "part", "weight": 3},
                {"speed_rpm": 4000, "load": "part", "weight": 1},
            ],
            "weights": "time",
            "objective": "bearings",
            "bounds_mm": [0, 25],
        },
    ),
    "fuel": Example(
        summary="Fuel-weighted shares, rings and bearings",
        value={
            "base": {
                "engine": DEFAULT_ENGINE,
                "options": {"components": ["rings", "bearings"], "bearing_method": "mobility"},
            },
            "operating_points": [
                {"speed_rpm": 1500, "load": "part", "weight": 2},
                {"speed_rpm": 3000, "load": "full", "weight": 1},
            ],
            "weights": "fuel",
            "objective": "total",
            "bounds_mm": [0, 20],
        },
    ),
}


def _not_found(kind: str, exc: SweepNotFound) -> HTTPException:
    return HTTPException(404, f"no {kind} with id {exc}")


def _accepted(response: Response, location: str, how: str, finished: bool) -> None:
    response.headers["Location"] = location
    response.headers["X-Cache"] = "hit" if how == "hit" else "miss"
    if finished:
        response.status_code = 200
    else:
        response.headers["Retry-After"] = RETRY_AFTER_S


# ---------------------------------------------------------------------------
# sweeps


@router.post(
    "/v1/sweeps",
    status_code=202,
    responses={
        200: {"model": SweepPublic, "description": "Done before (X-Cache: hit)"},
        202: {"description": "Accepted: poll the `Location` or follow its `/events`"},
        **problem_responses(413, 422, 429),
    },
)
async def create_sweep(
    sweep: Annotated[SweepCreate, Body(openapi_examples=SWEEP_EXAMPLES)],
    sweeps: SweepsDep,
    caller: CallerDep,
    response: Response,
) -> SweepPublic:
    """Solve `base` at every operating point and offset; each cell is an ordinary case.

    `estimated_solves` and `estimated_cost` (solve units) say what it books: past
    `DESAXE_MAX_REQUEST_COST` 422, past the key's `DESAXE_MAX_KEY_COST` 429; a base
    whose one case would outlast `DESAXE_SOLVE_TIMEOUT_S` 422 `too-long`."""
    sweep_id, how = await sweeps.submit_sweep(sweep, caller.key_id)
    view = await sweeps.sweep_view(sweep_id)
    _accepted(response, f"/v1/sweeps/{sweep_id}", how, view.status in TERMINAL)
    return view


PARQUET = "application/vnd.apache.parquet"


@router.get(
    "/v1/sweeps/{sweep_id}",
    responses={
        200: {
            "model": SweepPublic,
            "description": "JSON, or with `format` the table: one line per cell with its "
            "losses and their reduction against 0 mm",
            "content": {"text/csv": {}, PARQUET: {}},
        },
        **problem_responses(404, 406, 409, 422),
    },
)
async def get_sweep(
    sweep_id: SweepId,
    sweeps: SweepsDep,
    format_: Annotated[
        Literal["json", "csv", "parquet"],
        Query(alias="format", description="`csv` or `parquet`: the sweep's table alone"),
    ] = "json",
) -> Response:
    """Status and progress; when done the rows, the reduction table and the optimum."""
    try:
        view = await sweeps.sweep_view(sweep_id)
    except SweepNotFound as exc:
        raise _not_found("sweep", exc) from None
    if format_ == "json":
        return JSONResponse(view.model_dump(mode="json"))
    if view.status != "done" or view.rows is None:
        return problem(
            409,
            f"the sweep is {view.status}; its table comes once it is done",
            kind="not-done",
            headers={"Retry-After": RETRY_AFTER_S},
        )
    rows = [r.model_dump(mode="json") for r in view.rows]
    table = [t.model_dump(mode="json") for t in view.table or []]
    lines = flat_rows(rows, table)
    name = f"sweep-{sweep_id}"
    if format_ == "csv":
        disposition = {"Content-Disposition": f'inline; filename="{name}.csv"'}
        return Response(to_csv(lines), media_type="text/csv; charset=utf-8", headers=disposition)
    try:
        body = await asyncio.to_thread(to_parquet, lines)
    except ParquetUnavailable as exc:
        return problem(406, str(exc), kind="parquet-unavailable")
    disposition = {"Content-Disposition": f'attachment; filename="{name}.parquet"'}
    return Response(body, media_type=PARQUET, headers=disposition)


async def _cancel(
    sweeps: SweepManager, sweep_id: str, kind: Literal["sweep", "optimize"], caller: CallerDep,
    response: Response, path: str,
) -> JSONResponse | None:  # fmt: skip
    try:
        cancelled = await sweeps.cancel(sweep_id, kind, caller)
    except SweepNotFound as exc:
        raise _not_found("sweep" if kind == "sweep" else "optimisation", exc) from None
    except SweepFinished as exc:
        return problem(409, str(exc), kind="already-finished", instance=path)
    response.headers["X-Cancel"] = "cancelled" if cancelled else "withdrawn"
    return None


@router.delete(
    "/v1/sweeps/{sweep_id}",
    response_model=SweepPublic,
    responses=problem_responses(403, 404, 409, 422),
)
async def cancel_sweep(
    sweep_id: SweepId, sweeps: SweepsDep, caller: CallerDep, response: Response, request: Request
) -> Any:
    """Cancel a queued or running sweep; answers it, `cancelled`, with the rows so far.

    Only its creator (or an admin key, `API_ADMIN_KEYS`) may: 403 otherwise. Its
    unfinished cells are cancelled unless another key or sweep still wants them;
    finished ones stay cached. While another key that posted the same sweep still runs
    it, this key is only withdrawn (`X-Cancel: withdrawn`, the sweep as it stands)."""
    refused = await _cancel(sweeps, sweep_id, "sweep", caller, response, request.url.path)
    return refused or await sweeps.sweep_view(sweep_id)


_SWEEP_PLOTS_DOC = "; ".join(f"`{n}`: {p.title}" for n, p in SWEEP_PLOTS.items())


@router.get(
    "/v1/sweeps/{sweep_id}/plots/{name}.{fmt}",
    response_class=Response,
    responses={
        200: {
            "description": "The paper's view of the sweep against crank offset, one line "
            "per speed and load",
            "content": {
                "image/svg+xml": {"schema": {"type": "string"}},
                "image/png": {"schema": {"type": "string", "format": "binary"}},
            },
        },
        **problem_responses(404, 409, 422, 503),
    },
)
async def get_sweep_plot(
    sweep_id: SweepId,
    name: Annotated[str, Path(description=f"The figure: {_SWEEP_PLOTS_DOC}")],
    fmt: Annotated[str, Path(description="`svg`, `png` or `pdf`")],
    sweeps: SweepsDep,
    manager: ManagerDep,
    cache: PlotCacheDep,
    request: Request,
    size: SizeDep,
    layout: Annotated[
        Literal["panels", "overlay"],
        Query(
            description="`panels`: one per operating point, each on its own scale, the "
            "refined optimum marked; `overlay`: every point on one axis, as the paper draws"
        ),
    ] = "panels",
) -> Response:
    """A finished sweep as the paper's figures (Figs. 4, 5, 7, 8) in SVG, PNG or PDF."""
    path = request.url.path
    if name not in SWEEP_PLOTS or fmt not in FORMATS or layout not in SWEEP_LAYOUTS:
        return problem(
            404,
            f"no sweep plot {name!r}.{fmt!r}; plots: {', '.join(SWEEP_PLOTS)}; "
            f"formats: {', '.join(FORMATS)}",
            kind="unknown-plot",
            instance=path,
        )
    key = (f"sweep-{sweep_id}", name, fmt, size, layout)
    body = cache.get(key)
    if body is not None:
        return Response(body, media_type=MEDIA_TYPES[fmt], headers={"X-Cache": "hit"})
    try:
        view = await sweeps.sweep_view(sweep_id)
    except SweepNotFound as exc:
        raise _not_found("sweep", exc) from None
    if view.status != "done" or view.rows is None:
        return problem(
            409,
            f"the sweep is {view.status}; poll GET /v1/sweeps/{{id}} until it is done",
            kind="not-done",
            headers={"Retry-After": RETRY_AFTER_S},
            instance=path,
        )
    rows = [row.model_dump(mode="json") for row in view.rows]
    optimum = [o.model_dump(mode="json") for o in view.optimum or []]
    draw = functools.partial(
        render_sweep_plot, name, rows, fmt, layout=layout, optimum=optimum, size=size
    )
    try:
        body = await manager.call(draw)
    except PlotUnavailable as exc:
        return problem(404, str(exc), kind="plot-unavailable", instance=path)
    cache.put(key, body)
    return Response(body, media_type=MEDIA_TYPES[fmt], headers={"X-Cache": "miss"})


@router.get(
    "/v1/sweeps/{sweep_id}/report.html",
    response_class=HTMLResponse,
    responses={
        200: {"description": "One self-contained page: tables, plots inline, the inputs"},
        **problem_responses(404, 409, 422, 503),
    },
)
async def get_sweep_report(sweep_id: SweepId, sweeps: SweepsDep, manager: ManagerDep) -> Response:
    """A finished sweep as one HTML page: the optimum and Table 3, its plots inline, the
    inputs and the solver version; readable offline and printable."""
    try:
        view = await sweeps.sweep_view(sweep_id)
    except SweepNotFound as exc:
        raise _not_found("sweep", exc) from None
    if view.status != "done":
        return problem(
            409,
            f"the sweep is {view.status}; its report comes once it is done",
            kind="not-done",
            headers={"Retry-After": RETRY_AFTER_S},
        )
    page = await manager.call(sweep_report, view.model_dump(mode="json"), versions())
    return HTMLResponse(page)


# ---------------------------------------------------------------------------
# duty-cycle optimum


@router.post(
    "/v1/optimize",
    status_code=202,
    responses={
        200: {"model": OptimizePublic, "description": "Done before (X-Cache: hit)"},
        202: {"description": "Accepted: poll the `Location` or follow its `/events`"},
        **problem_responses(413, 422, 429),
    },
)
async def create_optimize(
    optimize: Annotated[OptimizeCreate, Body(openapi_examples=OPTIMIZE_EXAMPLES)],
    sweeps: SweepsDep,
    caller: CallerDep,
    response: Response,
) -> OptimizePublic:
    """The single crank offset minimising the share-weighted loss of a duty cycle.

    `estimated_solves` and `estimated_cost` (solve units) say what it books: past
    `DESAXE_MAX_REQUEST_COST` 422, past the key's `DESAXE_MAX_KEY_COST` 429; a base
    whose one case would outlast `DESAXE_SOLVE_TIMEOUT_S` 422 `too-long`."""
    optimize_id, how = await sweeps.submit_optimize(optimize, caller.key_id)
    view = await sweeps.optimize_view(optimize_id)
    _accepted(response, f"/v1/optimize/{optimize_id}", how, view.status in TERMINAL)
    return view


@router.get("/v1/optimize/{optimize_id}", responses=problem_responses(404, 422))
async def get_optimize(optimize_id: SweepId, sweeps: SweepsDep) -> OptimizePublic:
    """Status and progress; when done the optimum, its losses and every evaluation."""
    try:
        return await sweeps.optimize_view(optimize_id)
    except SweepNotFound as exc:
        raise _not_found("optimisation", exc) from None


@router.delete(
    "/v1/optimize/{optimize_id}",
    response_model=OptimizePublic,
    responses=problem_responses(403, 404, 409, 422),
)
async def cancel_optimize(
    optimize_id: SweepId,
    sweeps: SweepsDep,
    caller: CallerDep,
    response: Response,
    request: Request,
) -> Any:
    """Cancel a queued or running optimisation; answers it, `cancelled`.

    Only its creator (or an admin key) may: 403 otherwise. Its unfinished cases are
    cancelled unless another key or sweep still wants them; finished ones stay cached
    (`X-Cancel` as for a sweep)."""
    refused = await _cancel(sweeps, optimize_id, "optimize", caller, response, request.url.path)
    return refused or await sweeps.optimize_view(optimize_id)


# ---------------------------------------------------------------------------
# server-sent events

Subscribe = Callable[[Callable[[str], None]], Callable[[], None]]


RETRY_MS = 2000
"""The reconnection delay a stream asks of its client (the ``retry:`` field)."""


def event_id(status: str, progress: float) -> str:
    """A state's event id: a client resuming with it as ``Last-Event-ID`` is not sent
    that state again, only what follows (and 204, the end, once it had the last)."""
    return f"{status}:{progress:.6f}"


def _event(status: str, progress: float, first: bool) -> ServerSentEvent:
    data = json.dumps({"status": status, "progress": progress}, separators=(",", ":"))
    retry = RETRY_MS if first else None
    return ServerSentEvent(
        data, event="status", id=event_id(status, progress), retry=retry, sep="\n"
    )


async def _events(
    read: Callable[[], Awaitable[tuple[str, float]]],
    subscribe: Subscribe,
    heartbeat_s: float,
    reread_s: float = REREAD_S,
    last_event_id: str | None = None,
    initial: tuple[str, float] | None = None,
) -> AsyncIterator[ServerSentEvent]:
    """Status snapshots on each change until a terminal one; heartbeats between.

    A change this process makes wakes the stream at once (``subscribe``); one another
    replica makes reaches it only through the database, so the state is also read
    again every ``reread_s`` without news. A ``: heartbeat`` comment follows
    ``heartbeat_s`` without an event. A stream resumed with ``last_event_id`` skips
    the state the client already has; ``initial`` is a first state read already."""
    wake = asyncio.Event()
    unsubscribe = subscribe(lambda _: wake.set())  # before the first read: no change lost
    loop = asyncio.get_running_loop()
    try:
        last: tuple[str, float] | None = None
        first = True
        quiet_since = loop.time()
        while True:
            wake.clear()
            state = initial if initial is not None else await read()
            initial = None
            if state != last:
                if not (first and event_id(*state) == last_event_id):
                    yield _event(*state, first)
                    first = False
                last = state
                quiet_since = loop.time()
            if state[0] in TERMINAL:
                return
            to_heartbeat = heartbeat_s - (loop.time() - quiet_since)
            try:
                await asyncio.wait_for(wake.wait(), max(0.0, min(to_heartbeat, reread_s)))
            except TimeoutError:
                if loop.time() - quiet_since >= heartbeat_s:
                    yield ServerSentEvent(comment="heartbeat", sep="\n")
                    quiet_since = loop.time()
    finally:
        unsubscribe()


def _stream(
    events: AsyncIterator[ServerSentEvent], state: tuple[str, float], last_event_id: str | None
) -> Response:
    """The stream, on sse-starlette; 204 (a client stops reconnecting) for one that
    resumes after the terminal event it already has."""
    if state[0] in TERMINAL and last_event_id == event_id(*state):
        return Response(status_code=204)
    return EventSourceResponse(
        events,
        ping=0,  # our own heartbeat after heartbeat_s of quiet, not sse-starlette's ping
        sep="\n",
        headers={"Cache-Control": "no-cache", "X-Accel-Buffering": "no"},
    )


LastEventId = Annotated[
    str | None,
    Header(
        alias="Last-Event-ID",
        max_length=64,
        description="Resume: the `id` of the last event received (sent by EventSource)",
    ),
]


EVENTS_DOC = {
    200: {
        "description": "Server-sent events, one `status` event per change",
        "content": {
            "text/event-stream": {
                "example": 'event: status\ndata: {"status":"running","progress":0.4}\n\n'
            }
        },
    },
    **problem_responses(404, 422),
}


@router.get(
    "/v1/cases/{case_id}/events",
    tags=["cases"],
    response_class=StreamingResponse,
    responses=EVENTS_DOC,
)
async def case_events(
    case_id: SweepId,
    manager: ManagerDep,
    heartbeat_s: HeartbeatQuery = HEARTBEAT_S,
    last_event_id: LastEventId = None,
) -> Response:
    """A case's status and progress as server-sent events, until it finishes."""

    async def read() -> tuple[str, float]:
        job = (await manager.get(case_id)).job
        return job.status, job.progress

    state = await read()  # 404 before the stream starts
    subscribe: Subscribe = lambda cb: manager.subscribe(case_id, cb)  # noqa: E731
    events = _events(read, subscribe, heartbeat_s, last_event_id=last_event_id, initial=state)
    return _stream(events, state, last_event_id)


@router.get("/v1/sweeps/{sweep_id}/events", response_class=StreamingResponse, responses=EVENTS_DOC)
async def sweep_events(
    sweep_id: SweepId,
    sweeps: SweepsDep,
    heartbeat_s: HeartbeatQuery = HEARTBEAT_S,
    last_event_id: LastEventId = None,
) -> Response:
    """A sweep's status and progress as server-sent events, until it finishes."""
    return await _run_events(sweeps, sweep_id, "sweep", heartbeat_s, last_event_id)


@router.get(
    "/v1/optimize/{optimize_id}/events", response_class=StreamingResponse, responses=EVENTS_DOC
)
async def optimize_events(
    optimize_id: SweepId,
    sweeps: SweepsDep,
    heartbeat_s: HeartbeatQuery = HEARTBEAT_S,
    last_event_id: LastEventId = None,
) -> Response:
    """An optimisation's status and progress as server-sent events, until it finishes."""
    return await _run_events(sweeps, optimize_id, "optimize", heartbeat_s, last_event_id)


async def _run_events(
    sweeps: SweepManager,
    run_id: str,
    kind: Literal["sweep", "optimize"],
    heartbeat_s: float,
    last_event_id: str | None,
) -> Response:
    """The event stream of a sweep or an optimisation (``kind``), 404 if there is none."""
    try:
        state = await sweeps.status(run_id, kind)
    except SweepNotFound as exc:
        raise _not_found("sweep" if kind == "sweep" else "optimisation", exc) from None
    events = _events(
        lambda: sweeps.status(run_id, kind),
        lambda cb: sweeps.subscribe(run_id, cb),
        heartbeat_s,
        last_event_id=last_event_id,
        initial=state,
    )
    return _stream(events, state, last_event_id)
