"""Engineering units and SI: the :class:`SI` mark of a field (its solver attribute and
the factor to SI), the generic :class:`_Section` that converts a section both ways, and
the helpers the sections share (the package's underscore names). The error paths of
the SI marks are :mod:`api.export`'s (:func:`api.export.fields_of`)."""

from __future__ import annotations

import dataclasses
import operator
from typing import Any, ClassVar, Self

from pydantic import BaseModel, ConfigDict

from api.export import SI, _clean, _item_section, _si_of, _validation_error
from solver.presets import ENGINES

DEFAULT_ENGINE = "paper-l4-1.5"
_PRESET = ENGINES[DEFAULT_ENGINE]
"""The built-in engine the sections' OpenAPI examples show."""


_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)

# the SI marks and the error lines are api.export's (the names, units and paths of the
# API); re-exported here, where the sections have always taken them
__all__ = ["SI", "_clean", "_item_section", "_si_of", "_validation_error"]


def _solver_default(cls: type, attr: str, scale: float = 1.0) -> Any:
    """The solver dataclass's default, in API units: one source for every default."""
    value = next(f for f in dataclasses.fields(cls) if f.name == attr).default
    return SI(attr, scale).from_si(value)


class _Section(BaseModel):
    """An engine section: one solver dataclass, fields marked with :class:`SI`.

    ``groups`` names the nested dataclasses that dotted ``SI`` attributes fill, and
    a field ``list[<section>]`` converts item by item.
    """

    model_config = _STRICT
    solver_type: ClassVar[type]
    groups: ClassVar[dict[str, type]] = {}

    def to_solver(self, **context: Any) -> Any:
        """The solver dataclass; ``context`` gives attributes (dotted names allowed) that
        come from elsewhere in the engine, such as the skirt's radius from the bore."""
        flat: dict[str, Any] = {}
        for name, info in type(self).model_fields.items():
            si = _si_of(info)
            if si is not None:
                flat[si.attr] = si.to_si(getattr(self, name))
        flat.update(context)
        kwargs: dict[str, Any] = {}
        nested: dict[str, dict[str, Any]] = {group: {} for group in self.groups}
        for attr, value in flat.items():
            group, dot, rest = attr.partition(".")
            if dot:
                nested[group][rest] = value
            else:
                kwargs[attr] = value
        for group, cls in self.groups.items():
            kwargs[group] = cls(**nested[group])
        return self.solver_type(**kwargs)

    @classmethod
    def from_solver(cls, obj: Any, **extra: Any) -> Self:
        data: dict[str, Any] = {}
        for name, info in cls.model_fields.items():
            si = _si_of(info)
            if si is None:
                continue
            value = operator.attrgetter(si.attr)(obj)
            item = _item_section(info)
            if item is not None and isinstance(value, tuple):
                data[name] = [item.from_solver(v) for v in value]
            else:
                data[name] = si.from_si(value)
        data.update(extra)
        return cls.model_validate(data)


def _limit_error(loc: tuple[str | int, ...], value: Any, limit: str, reason: str = "") -> Any:
    """A pydantic error naming the field (the last part of ``loc``), value and limit."""
    msg = f"{loc[-1]} = {value!r} is outside its limit ({limit})"
    return _validation_error(loc, "input_limit", msg + (f": {reason}" if reason else ""), value)


def _example(schema: dict[str, Any], make: Any) -> None:
    """Fill ``examples`` from the live presets when the OpenAPI schema is built."""
    schema["examples"] = [make()]
