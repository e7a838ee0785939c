"""A solver ``InputError`` at the request's field path and in its units: the case's table
of solver paths (:data:`CASE_TABLE`, built by :mod:`api.export` from the case's own
paths and every section's ``SI`` marks) and the two ways an error leaves the API."""

from __future__ import annotations

from typing import Any

from pydantic import ValidationError

from api.export import CASE_FIELDS, ApiField, api_error, fields_of
from api.schemas.components import ConrodFilmSchema, MainFilmSchema
from api.schemas.engine import EngineSchema
from api.schemas.operating_point import CombustionSchema
from api.schemas.units import _validation_error
from solver.crank_train.pressure import T as PRESSURE
from solver.params import InputError


def _case_table() -> dict[str, ApiField]:
    table = dict(CASE_FIELDS)
    for name, model in EngineSchema.sections().items():
        table.update(fields_of(model, f"engine.{name}", ("engine", name)))
    table.update(
        fields_of(ConrodFilmSchema, "engine.bearings.conrod", ("engine", "bearings", "conrod"))
    )
    table.update(
        fields_of(MainFilmSchema, "engine.bearings.mains[]", ("engine", "bearings", "mains", "[]"))
    )
    table.update(
        fields_of(CombustionSchema, f"{PRESSURE}.combustion", ("operating_point", "combustion"))
    )
    return table


CASE_TABLE: dict[str, ApiField] = _case_table()
"""Every solver path of a case -> its request field: one table lookup."""


def describe_input_error(
    exc: InputError, strip: tuple[str, ...] = ()
) -> tuple[tuple[str | int, ...], str, Any]:
    """``(loc, msg, value)`` of a solver InputError in API names and units."""
    return api_error(exc, CASE_TABLE, strip)


def input_validation_error(exc: InputError, strip: tuple[str, ...] = ()) -> ValidationError:
    """A solver InputError as a pydantic error at the field's path (relative to ``strip``)."""
    loc, msg, value = describe_input_error(exc, strip)
    return _validation_error(loc, "input_limit", msg, value)
