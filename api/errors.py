"""RFC 9457 problem details for every error, and the handlers that produce them.

A 422 carries pydantic's error list in ``errors`` (``loc`` is the path of the bad
field, ``msg`` names the value and the limit); ``detail`` says the same in a line.
"""

from __future__ import annotations

import difflib
import inspect
import json
import logging
from collections.abc import Iterable, Sequence
from typing import Any, get_args

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from pydantic import BaseModel
from sqlalchemy.exc import OperationalError
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from api.budget import RETRY_AFTER_BUSY_S, KeyBusy, OverBudget, TooLong
from api.guard import escaped
from api.jobs import CaseFinished, CaseNotDone, CaseNotFound, NotOwner, QueueFull
from api.problems import problem
from api.schemas.paths import describe_input_error
from solver import InputError

log = logging.getLogger("desaxe.api")

MAX_ERRORS = 50
"""A 20000-point trace of NaN is one mistake, not 20000 entries."""
RETRY_AFTER_FULL_S = 5
RETRY_AFTER_STORE_S = 30
"""A read-only, full or locked store: time for an operator to act."""


def _jsonable(value: Any) -> Any:
    if isinstance(value, str):
        return escaped(value)  # never a raw lone surrogate (it cannot be sent as UTF-8)
    try:
        json.dumps(value, allow_nan=False)
    except (TypeError, ValueError):
        return str(value)
    return value


def clean_errors(errors: Sequence[Any]) -> list[dict[str, Any]]:
    """Pydantic's errors made JSON-safe: no URLs, no exception objects, no huge inputs."""
    out = []
    for err in list(errors)[:MAX_ERRORS]:
        item: dict[str, Any] = {
            "type": err.get("type"),
            "loc": list(err.get("loc", ())),
            "msg": escaped(str(err.get("msg"))),
        }
        value = _jsonable(err.get("input"))
        if len(json.dumps(value)) <= 200:
            item["input"] = value
        if err.get("ctx"):
            item["ctx"] = {k: _jsonable(v) for k, v in err["ctx"].items()}
        out.append(item)
    return out


def _line(error: dict[str, Any]) -> str:
    where = ".".join(str(p) for p in error["loc"])
    msg = str(error["msg"])
    value = error.get("input")
    if isinstance(value, (int, float, str)) and " = " not in msg:
        msg += f" (got {value!r})"
    return f"{where}: {msg}"


def _summary(errors: list[dict[str, Any]], total: int) -> str:
    lines = [_line(e) for e in errors[:5]]
    more = total - len(lines)
    return "; ".join(lines) + (f"; and {more} more" if more > 0 else "")


def _is_json(content_type: str) -> bool:
    media = content_type.split(";")[0].strip().lower()
    return media == "application/json" or (
        media.startswith("application/") and media.endswith("+json")
    )


def did_you_mean(name: str, known: Iterable[str]) -> str:
    """`` did you mean 'x'?`` for the closest of ``known`` (difflib), else ``""``."""
    close = difflib.get_close_matches(name, list(known), n=1, cutoff=0.6)
    return f"; did you mean {close[0]!r}?" if close else ""


def _model_in(annotation: Any) -> type[BaseModel] | None:
    """The pydantic model an annotation holds (``X``, ``X | None``, ``list[X]``, ...)."""
    if inspect.isclass(annotation) and issubclass(annotation, BaseModel):
        return annotation
    for arg in get_args(annotation):
        found = _model_in(arg)
        if found is not None:
            return found
    return None


def _names(model: type[BaseModel]) -> list[str]:
    return [f.alias or name for name, f in model.model_fields.items()]


def fields_at(model: type[BaseModel], path: Sequence[Any]) -> list[str] | None:
    """The field names of the object at ``path`` inside ``model`` (list indices and
    dict keys skipped), or None where the path leaves the models."""
    for part in path:
        if isinstance(part, int):
            continue
        by_name = {f.alias or name: f for name, f in model.model_fields.items()}
        field = by_name.get(str(part))
        if field is None:
            return None
        inner = _model_in(field.annotation)
        if inner is None:
            return None
        model = inner
    return _names(model)


def _body_model(request: Request) -> type[BaseModel] | None:
    field = getattr(request.scope.get("route"), "body_field", None)
    return _model_in(getattr(getattr(field, "field_info", None), "annotation", None))


def _unknown_field(error: dict[str, Any], model: type[BaseModel] | None) -> dict[str, Any]:
    """An ``extra_forbidden`` error saying which field was meant."""
    loc = list(error["loc"])
    known = fields_at(model, loc[1:-1]) if model is not None and loc[:1] == ["body"] else None
    name = str(loc[-1])
    hint = did_you_mean(name, known) if known else ""
    msg = f"unknown field {name!r}{hint}"
    if known and not hint:
        msg += f"; the fields here: {', '.join(known)}"
    return {**error, "msg": msg}


def _json_error(error: dict[str, Any], document: Any) -> dict[str, Any]:
    """FastAPI's ``body.<character>`` of a JSON syntax error as a line and a column."""
    pos = error["loc"][1] if len(error["loc"]) > 1 else None
    reason = (error.get("ctx") or {}).get("error", "JSON decode error")
    if not isinstance(pos, int) or not isinstance(document, (str, bytes)):
        return {**error, "loc": ["body"], "msg": f"the body is not valid JSON: {reason}"}
    text = document.decode("utf-8", "replace") if isinstance(document, bytes) else document
    line = text.count("\n", 0, pos) + 1
    column = pos - (text.rfind("\n", 0, pos) + 1) + 1
    return {
        "type": "json_invalid",
        "loc": ["body"],
        "msg": f"the body is not valid JSON: {reason} at line {line}, column {column} "
        f"(character {pos})",
        "ctx": {"error": reason, "line": line, "column": column, "position": pos},
    }


async def _validation(request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, RequestValidationError)
    raw = exc.errors()
    content_type = request.headers.get("content-type")
    if content_type and not _is_json(content_type) and any(e["loc"] == ("body",) for e in raw):
        # FastAPI hands a non-JSON body over as bytes; say what is wrong with it
        return problem(
            415,
            f"the body is {content_type.split(';')[0]}; send it as application/json",
            kind="unsupported-media-type",
        )
    errors = clean_errors(raw)
    model = _body_model(request)
    for i, err in enumerate(errors):
        if err["type"] == "extra_forbidden":
            errors[i] = _unknown_field(err, model)
        elif err["type"] == "json_invalid" and err["loc"][:1] == ["body"]:
            errors[i] = _json_error(err, getattr(exc, "body", None))
    return problem(422, _summary(errors, len(raw)), kind="validation-error", errors=errors)


async def _input_error(request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, InputError)
    loc, msg, value = describe_input_error(exc)
    errors = [{"type": "input_limit", "loc": ["body", *loc], "msg": msg, "input": _jsonable(value)}]
    return problem(422, _summary(errors, 1), kind="validation-error", errors=errors)


BODY_PARSE_ERROR = "There was an error parsing the body"
"""FastAPI's 400 for a body it cannot decode (bad UTF-8, say): bad input, so 422 here."""


async def _http(request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, StarletteHTTPException)
    if exc.status_code == 400 and exc.detail == BODY_PARSE_ERROR:
        errors = [
            {
                "type": "json_invalid",
                "loc": ["body"],
                "msg": "the body could not be decoded: send UTF-8 JSON",
            }
        ]
        return problem(422, _summary(errors, 1), kind="validation-error", errors=errors)
    headers = dict(exc.headers) if exc.headers else None
    return problem(exc.status_code, str(exc.detail), headers=headers)


async def _not_found(request: Request, exc: Exception) -> JSONResponse:
    return problem(404, f"no case with id {exc}", kind="not-found", instance=request.url.path)


async def _not_done(request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, CaseNotDone)
    return problem(
        409,
        f"{exc}; poll GET /v1/cases/{{id}} until its status is done",
        kind="not-done",
        headers={"Retry-After": "1"},
        instance=request.url.path,
    )


async def _finished(request: Request, exc: Exception) -> JSONResponse:
    return problem(
        409,
        f"{exc}; only queued or running cases can be cancelled",
        kind="already-finished",
        instance=request.url.path,
    )


async def _not_owner(request: Request, exc: Exception) -> JSONResponse:
    return problem(403, str(exc), kind="not-owner", instance=request.url.path)


async def _over_budget(request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, OverBudget)
    errors = [
        {
            "type": "over_budget",
            "loc": ["body"],
            "msg": str(exc),
            "input": round(exc.estimate.cost, 1),
            "ctx": {"estimated_solves": exc.estimate.solves, "limit": exc.limit},
        }
    ]
    return problem(422, str(exc), kind="over-budget", errors=errors)


async def _too_long(request: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, TooLong)
    errors = [
        {
            "type": "too_long",
            "loc": ["body", *exc.where.split("."), "crank_step_deg"],
            "msg": str(exc),
            "input": round(exc.estimate, 1),
            "ctx": {"timeout_s": exc.timeout_s, "finest_step_deg": exc.finest_step_deg},
        }
    ]
    return problem(422, str(exc), kind="too-long", errors=errors)


async def _key_busy(request: Request, exc: Exception) -> JSONResponse:
    return problem(429, str(exc), kind="key-busy", headers={"Retry-After": str(RETRY_AFTER_BUSY_S)})


async def _queue_full(request: Request, exc: Exception) -> JSONResponse:
    return problem(
        503,
        f"the solve queue is full ({exc}); try again later",
        kind="queue-full",
        headers={"Retry-After": str(RETRY_AFTER_FULL_S)},
    )


STORE_UNWRITABLE = ("readonly", "read-only", "disk is full", "database or disk is full",
                    "database is locked", "unable to open", "disk i/o error")  # fmt: skip


async def _store_error(request: Request, exc: Exception) -> JSONResponse:
    """The store cannot be written (read-only, full, locked) or reached: 503, not 500."""
    assert isinstance(exc, OperationalError)
    text = str(exc.orig if exc.orig is not None else exc).splitlines()[0]
    log.error("the store failed on %s %s: %s", request.method, request.url.path, text)
    if any(word in text.lower() for word in STORE_UNWRITABLE):
        detail = (
            f"the result store cannot be written ({text}); nothing was changed: "
            "an operator must make the database writable (permissions, free space); "
            f"try again in {RETRY_AFTER_STORE_S} s"
        )
    else:
        detail = f"the result store is unavailable ({text}); try again in {RETRY_AFTER_STORE_S} s"
    return problem(
        503, detail, kind="store-unavailable", headers={"Retry-After": str(RETRY_AFTER_STORE_S)}
    )


async def _unexpected(request: Request, exc: Exception) -> JSONResponse:
    log.exception("unhandled error on %s %s", request.method, request.url.path)
    return problem(500, f"internal error: {type(exc).__name__}", kind="internal-error")


def install(app: FastAPI) -> None:
    """Register every handler on ``app``."""
    app.add_exception_handler(RequestValidationError, _validation)
    app.add_exception_handler(InputError, _input_error)
    app.add_exception_handler(StarletteHTTPException, _http)
    app.add_exception_handler(CaseNotFound, _not_found)
    app.add_exception_handler(CaseNotDone, _not_done)
    app.add_exception_handler(CaseFinished, _finished)
    app.add_exception_handler(NotOwner, _not_owner)
    app.add_exception_handler(OverBudget, _over_budget)
    app.add_exception_handler(TooLong, _too_long)
    app.add_exception_handler(KeyBusy, _key_busy)
    app.add_exception_handler(QueueFull, _queue_full)
    app.add_exception_handler(OperationalError, _store_error)
    app.add_exception_handler(Exception, _unexpected)


class BodySizeLimit:
    """413 for a request body over ``max_bytes``, declared or streamed."""

    def __init__(self, app: ASGIApp, max_bytes: int) -> None:
        self.app = app
        self.max_bytes = max_bytes

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        declared = dict(scope.get("headers", ())).get(b"content-length")
        if declared is not None and declared.isdigit() and int(declared) > self.max_bytes:
            await self._reject(send)
            return
        seen = 0

        async def limited() -> Message:
            nonlocal seen
            message = await receive()
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                if seen > self.max_bytes:
                    raise StarletteHTTPException(413, self._detail())
            return message

        await self.app(scope, limited, send)

    def _detail(self) -> str:
        return f"the request body is over the limit of {self.max_bytes} bytes"

    async def _reject(self, send: Send) -> None:
        response = problem(413, self._detail(), kind="too-large")
        await send({"type": "http.response.start", "status": 413, "headers": response.raw_headers})
        await send({"type": "http.response.body", "body": response.body})
