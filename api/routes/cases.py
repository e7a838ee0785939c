"""``/v1/cases``: submit a case, follow it, fetch its series, cancel it."""

from __future__ import annotations

import csv
import io
import json
from typing import Annotated, Any, Literal

from fastapi import APIRouter, Body, Path, Query, Response
from fastapi.openapi.models import Example
from fastapi.responses import JSONResponse

from api.errors import did_you_mean
from api.problems import problem
from api.routes import ManagerDep, problem_responses
from api.schemas.case import CaseCreate
from api.schemas.operating_point import example_trace
from api.schemas.responses import TERMINAL, CasePublic, offset_warnings
from api.schemas.units import DEFAULT_ENGINE
from api.security import CallerDep
from db.store import CaseRecord

router = APIRouter(prefix="/v1/cases", tags=["cases"])

RETRY_AFTER_S = "1"

_OP = {"speed_rpm": 2000, "load": "full"}
EXAMPLES: dict[str, Example] = {
    "preset": Example(
        summary="The paper's engine at full load, 12 mm offset",
        value={
            "engine": DEFAULT_ENGINE,
            "operating_point": _OP,
            "crank_offset_mm": 12,
            "options": {
                "crank_step_deg": 1,
                "components": ["skirt", "rings", "bearings"],
                "bearing_method": "fd",
            },
        },
    ),
    "override": Example(
        summary="A preset with a longer rod, part load",
        value={
            "engine": {"preset": DEFAULT_ENGINE, "crank_train": {"rod_length_mm": 140}},
            "operating_point": {"speed_rpm": 3000, "load": "part"},
            "crank_offset_mm": 9,
            "options": {"components": []},
        },
    ),
    "peak": Example(
        summary="A peak-pressure target with a later burn",
        value={
            "engine": DEFAULT_ENGINE,
            "operating_point": {
                "speed_rpm": 2000,
                "load": {"peak_bar": 55, "peak_deg_atdc": 14},
                "combustion": {"duration_deg": 55},
            },
            "crank_offset_mm": 12,
        },
    ),
    "trace": Example(
        summary="A measured pressure trace (firing TDC at 360 deg)",
        value={
            "engine": DEFAULT_ENGINE,
            "operating_point": {"speed_rpm": 2000, "load": {"trace": example_trace()}},
            "crank_offset_mm": 0,
        },
    ),
}

CaseBody = Annotated[CaseCreate, Body(openapi_examples=EXAMPLES)]
CaseId = Annotated[str, Path(max_length=64, description="The case id from POST /v1/cases")]
WaitQuery = Annotated[
    float, Query(ge=0, le=60, description="Block up to this long for the result [s]")
]
FieldsQuery = Annotated[
    str | None,
    Query(
        description="Comma-separated series names; crank_deg always comes first",
        examples=["side_force_N,rod_force_N,conrod_load_N"],
    ),
]
FormatQuery = Annotated[Literal["json", "csv"], Query(alias="format")]


def case_public(record: CaseRecord) -> CasePublic:
    job = record.job
    return CasePublic(
        id=job.id,
        status=job.status,
        progress=job.progress,
        created_at=job.created_at,
        started_at=job.started_at,
        finished_at=job.finished_at,
        error=job.error,
        request=job.request,
        summary=record.summary,
        warnings=offset_warnings(job.request.get("crank_offset_mm")),
    )


@router.post(
    "",
    status_code=202,
    responses={
        200: {"model": CasePublic, "description": "Cache hit, or finished within `wait`"},
        202: {"description": "Accepted: poll the `Location`"},
        **problem_responses(413, 422, 429, 503),
    },
)
async def create_case(
    case: CaseBody,
    manager: ManagerDep,
    caller: CallerDep,
    response: Response,
    wait: WaitQuery = 0.0,
) -> CasePublic:
    """Submit a case: a cached one answers 200 at once, `?wait=S` blocks up to S seconds.

    A new case is booked on the key's budget (`DESAXE_MAX_KEY_COST`): 429 past it; one
    estimated to take longer than the solve timeout (`DESAXE_SOLVE_TIMEOUT_S`) is
    refused, 422 `too-long`, naming the finest `crank_step_deg` that fits."""
    submission = await manager.submit(case, caller.key_id)
    record = submission.record
    response.headers["Location"] = f"/v1/cases/{record.job.id}"
    response.headers["X-Cache"] = "hit" if submission.hit else "miss"
    if not submission.hit and wait > 0 and record.job.status not in TERMINAL:
        record = await manager.wait(record.job.id, wait)
    if record.job.status in TERMINAL:
        response.status_code = 200
    else:
        response.headers["Retry-After"] = RETRY_AFTER_S
    return case_public(record)


@router.get("/{case_id}", responses=problem_responses(404, 422))
async def get_case(case_id: CaseId, manager: ManagerDep) -> CasePublic:
    """A case's status and progress, and its summary once done."""
    return case_public(await manager.get(case_id))


@router.delete("/{case_id}", responses=problem_responses(403, 404, 409, 422))
async def cancel_case(
    case_id: CaseId, manager: ManagerDep, caller: CallerDep, response: Response
) -> CasePublic:
    """Cancel a queued or running case; a result that arrives later is discarded.

    Only a key that posted it (or an admin key) may: 403 otherwise. Equal requests
    share one case, so while another key, or a sweep, still wants it, this key's claim
    is withdrawn and the case runs on for them (`X-Cancel: withdrawn`); the last
    claim cancels it (`X-Cancel: cancelled`)."""
    record, cancelled = await manager.cancel(case_id, caller)
    response.headers["X-Cancel"] = "cancelled" if cancelled else "withdrawn"
    return case_public(record)


def _wanted(fields: str | None) -> list[str] | None:
    if fields is None or not fields.strip():
        return None
    return [f.strip() for f in fields.split(",") if f.strip()]


def _check_names(wanted: list[str], have: list[str]) -> None:
    """One short 422 for every name this case's series lacks, each with the name
    meant (difflib), and this case's fields listed once, in the detail."""
    unknown = [n for n in dict.fromkeys(wanted) if n not in have]
    if not unknown:
        return
    errors: list[dict[str, Any]] = [
        {
            "type": "unknown_field",
            "loc": ["query", "fields"],
            "msg": f"unknown series field {name!r}{did_you_mean(name, have)}",
            "input": name,
        }
        for name in unknown
    ]
    lines = "; ".join(e["msg"] for e in errors)
    raise _SeriesNames(f"{lines}. This case's series: {', '.join(have)}", errors)


class _SeriesNames(Exception):
    def __init__(self, detail: str, errors: list[dict[str, Any]]) -> None:
        super().__init__(detail)
        self.detail, self.errors = detail, errors


def _csv(columns: dict[str, list[Any]]) -> str:
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(columns)
    writer.writerows(zip(*columns.values(), strict=True))
    return out.getvalue()


@router.get(
    "/{case_id}/series",
    response_class=Response,
    responses={
        200: {
            "description": "Columnar series, every name with its unit",
            "content": {
                "application/json": {
                    "example": {"crank_deg": [0.0, 1.0], "side_force_N": [-12.5, -20.1]}
                },
                "text/csv": {"example": "crank_deg,side_force_N\n0.0,-12.5\n1.0,-20.1\n"},
            },
        },
        **problem_responses(404, 409, 422),
    },
)
async def get_series(
    case_id: CaseId,
    manager: ManagerDep,
    fields: FieldsQuery = None,
    format_: FormatQuery = "json",
) -> Response:
    """The time series over one cycle, columnar JSON or CSV; `fields` picks the columns."""
    wanted = _wanted(fields)
    text = await manager.series(case_id)
    if wanted is None and format_ == "json":
        return Response(text, media_type="application/json")
    data: dict[str, list[Any]] = json.loads(text)
    if wanted is not None:
        try:
            _check_names(wanted, list(data))
        except _SeriesNames as exc:
            return problem(422, exc.detail, kind="validation-error", errors=exc.errors)
        order = ["crank_deg", *(n for n in dict.fromkeys(wanted) if n != "crank_deg")]
        data = {name: data[name] for name in order if name in data}
    if format_ == "csv":
        return Response(
            _csv(data),
            media_type="text/csv; charset=utf-8",
            headers={"Content-Disposition": f'inline; filename="{case_id}.csv"'},
        )
    return JSONResponse(data)
