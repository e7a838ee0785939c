"""A whole engine, :class:`EngineSchema`, and how a request names one: a preset, a full
object, a preset with overrides (merged into the preset's API form by :func:`_merge`:
objects field by field; a list of objects item by item when it is as long as the
preset's, or each item into the preset's only item; any other value, and a list of
another length, replaces), or an engine stored with ``POST /v1/engines``."""

from __future__ import annotations

import copy
import difflib
import functools
import json
from collections.abc import Callable, Sequence
from contextvars import ContextVar
from typing import Annotated, Any, Self

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    create_model,
    model_validator,
)

from api.export import section_error
from api.schemas.components import (
    _RINGS,
    _SKIRT,
    BearingsSchema,
    RingsSchema,
    SkirtSchema,
    _default_of,
    _JournalFilmSchema,
)
from api.schemas.crank_train import (
    CrankshaftSchema,
    CrankTrainSchema,
    JournalBearingSchema,
    MassesSchema,
)
from api.schemas.oil import OilSchema
from api.schemas.units import (
    DEFAULT_ENGINE,
    _clean,
    _example,
    _limit_error,
    _Section,
    _validation_error,
)
from solver.bearings import VISCOSITY, default_bearings
from solver.params import KNOWN_COMPONENTS, Engine, InputError
from solver.presets import ENGINES
from solver.rings import PAPER_L4_RINGS
from solver.skirt import PAPER_L4_SKIRT


class EngineSchema(BaseModel):
    """A full engine in engineering units; ``GET /v1/presets/{name}`` returns one.

    ``skirt``, ``rings`` and ``bearings`` may be left out (or given in part): unset
    fields are the built-in components' (those of ``paper-l4-1.5``).
    """

    model_config = ConfigDict(
        extra="forbid",
        allow_inf_nan=False,
        json_schema_extra=lambda s, c: _example(s, _preset_engine),
    )

    name: str = Field("custom", min_length=1, max_length=100, description="A label")
    crank_train: CrankTrainSchema
    masses: MassesSchema
    crankshaft: CrankshaftSchema
    conrod_bearing: JournalBearingSchema
    main_bearing: JournalBearingSchema
    skirt: SkirtSchema = Field(
        default_factory=lambda: SkirtSchema.model_validate({}),
        description="Piston skirt; unset fields are the built-in skirt's",
    )
    rings: RingsSchema = Field(
        default_factory=lambda: RingsSchema.model_validate({}),
        description="Ring pack; unset fields are the built-in pack's",
    )
    bearings: BearingsSchema = Field(
        default_factory=lambda: BearingsSchema.model_validate({}),
        description="Journal-bearing films; unset fields are the solver's defaults",
    )
    oil: OilSchema | None = Field(
        None,
        exclude_if=lambda v: v is None,
        description="The oil every contact shares (a grade or a user oil); contacts whose "
        "viscosity_mPa_s is null take it. Absent: every contact at its fixed viscosity",
    )

    @model_validator(mode="after")
    def _viscosities(self) -> Self:
        """Without an oil a null viscosity is the built-in fixed one (one cache key)."""
        if self.oil is None:
            if self.skirt.viscosity_mPa_s is None:
                self.skirt.viscosity_mPa_s = _default_of(_SKIRT, "lubricant.viscosity", 1e-3)
            if self.rings.viscosity_mPa_s is None:
                self.rings.viscosity_mPa_s = _default_of(_RINGS, "viscosity", 1e-3)
            for film in (self.bearings.conrod, *self.bearings.mains):
                if film.viscosity_mPa_s is None:
                    film.viscosity_mPa_s = _clean(VISCOSITY * 1e3)
        return self

    @classmethod
    def sections(cls) -> dict[str, type[_Section]]:
        """Section name -> its model: every field that converts to a solver dataclass on
        its own (``bearings`` needs the bearing sizes and is built by :meth:`to_solver`)."""
        out: dict[str, type[_Section]] = {}
        for name, info in cls.model_fields.items():
            ann = info.annotation
            if isinstance(ann, type) and issubclass(ann, _Section):
                out[name] = ann
        return out

    def _skirt_context(self) -> dict[str, float]:
        """What the skirt shares with the rest of the engine: radius and masses."""
        return {
            "geometry.radius": 0.5e-3 * self.crank_train.bore_mm,
            "inertia.piston_mass": self.masses.piston_kg,
            "inertia.pin_mass": self.masses.pin_kg,
        }

    def check_components(
        self, components: Sequence[str], prefix: tuple[str | int, ...] = ("engine",)
    ) -> None:
        """The limits that tie a component to the rest of the engine, for the components
        that will be solved (a crank-train case needs no valid skirt); raises a
        ValidationError at the field's path under ``prefix``."""
        if "skirt" in components:
            if not self.masses.pin_kg > 0:
                raise _limit_error(
                    (*prefix, "masses", "pin_kg"),
                    self.masses.pin_kg,
                    "> 0 with the skirt",
                    "the skirt's secondary motion needs the pin's mass",
                )
            try:
                self.skirt.to_solver(**self._skirt_context(), **self.skirt.oil_context())
            except InputError as exc:
                raise section_error(SkirtSchema, exc, (*prefix, "skirt")) from None
        if "bearings" not in components:
            return
        n_mains = len(self.crankshaft.firing_order) + 1
        if len(self.bearings.mains) not in (1, n_mains):
            raise _limit_error(
                (*prefix, "bearings", "mains"),
                len(self.bearings.mains),
                f"1 or {n_mains} items",
                f"{n_mains - 1} cylinders run on {n_mains} main bearings",
            )
        films: list[tuple[str, tuple[str | int, ...], _JournalFilmSchema]] = [
            ("conrod_bearing", ("conrod",), self.bearings.conrod)
        ]
        films += [("main_bearing", ("mains", j), m) for j, m in enumerate(self.bearings.mains)]
        for size_name, where, film in films:
            size: JournalBearingSchema = getattr(self, size_name)
            limit_um = 10.0 * size.diameter_mm  # 0.01 D
            if not film.radial_clearance_um < limit_um:
                raise _limit_error(
                    (*prefix, "bearings", *where, "radial_clearance_um"),
                    film.radial_clearance_um,
                    f"< 0.01 D = {limit_um:g} um",
                    "the thin-film Reynolds equation needs c << R",
                )
            if not 0.05 <= size.width_mm / size.diameter_mm <= 2.0:
                raise _limit_error(
                    (*prefix, size_name, "width_mm"),
                    size.width_mm,
                    f"0.05 D .. 2 D = {0.05 * size.diameter_mm:g} .. {2 * size.diameter_mm:g} mm",
                    "the bearing model holds for width over diameter 0.05 to 2",
                )

    def to_solver(self, components: Sequence[str] = KNOWN_COMPONENTS) -> Engine:
        """The solver engine; the skirt and bearings of components not solved are left
        to the solver's defaults (they may not fit an engine that only runs its crank
        train, see :meth:`check_components`)."""
        parts = {n: getattr(self, n).to_solver() for n in self.sections() if n != "skirt"}
        parts["skirt"] = (
            self.skirt.to_solver(**self._skirt_context(), **self.skirt.oil_context())
            if "skirt" in components
            else None
        )
        parts["bearings"] = (
            self.bearings.to_solver(
                self.conrod_bearing.to_solver(),
                self.main_bearing.to_solver(),
                len(self.crankshaft.firing_order) + 1,
            )
            if "bearings" in components
            else None
        )
        oil = self.oil.to_solver() if self.oil is not None else None
        from_oil = oil is not None and self.skirt.viscosity_mPa_s is None
        return Engine(name=self.name, **parts, oil=oil, skirt_from_oil=from_oil)

    @classmethod
    def from_solver(cls, engine: Engine) -> EngineSchema:
        """The API form of a solver engine; components it leaves to the solver's defaults
        (``None``) come out as those defaults, so that the two solve alike."""
        builtin = {"skirt": PAPER_L4_SKIRT, "rings": PAPER_L4_RINGS}
        parts: dict[str, Any] = {
            name: model.from_solver(getattr(engine, name) or builtin[name])
            for name, model in cls.sections().items()
        }
        parts["bearings"] = BearingsSchema.from_solver(engine.bearings or default_bearings(engine))
        return cls.model_validate({"name": engine.name, **parts})


@functools.lru_cache(maxsize=16)
def _preset_engine_json(name: str) -> str:
    return json.dumps(EngineSchema.from_solver(ENGINES[name]).model_dump(mode="json"))


def _preset_engine(name: str = DEFAULT_ENGINE) -> dict[str, Any]:
    """A built-in engine in API form (a fresh copy: callers merge into it)."""
    data: dict[str, Any] = json.loads(_preset_engine_json(name))
    return data


def _merge(base: Any, override: Any) -> Any:
    """A preset override: objects merge field by field; a list of objects merges item by
    item when it is as long as the preset's, or into the preset's only item; any other
    value (numbers, strings, lists of numbers, lists of another length) replaces."""
    if isinstance(base, dict) and isinstance(override, dict):
        out = dict(base)
        for key, value in override.items():
            out[key] = _merge(out[key], value) if key in out else value
        return out
    if (
        isinstance(base, list)
        and isinstance(override, list)
        and base
        and all(isinstance(v, dict) for v in base + override)
    ):
        if len(override) == len(base):
            return [_merge(b, o) for b, o in zip(base, override, strict=True)]
        if len(base) == 1:
            return [_merge(base[0], o) for o in override]
    return override


def _deep_merge(base: dict[str, Any], overrides: dict[str, Any]) -> dict[str, Any]:
    merged: dict[str, Any] = _merge(base, overrides)
    return merged


StoredEngineLookup = Callable[[str], "dict[str, Any] | None"]
STORED_ENGINES: ContextVar[StoredEngineLookup | None] = ContextVar(
    "desaxe_stored_engines", default=None
)
"""How a request finds the engines stored by name (``POST /v1/engines``): set for each
request by the app (``api.routes.engines.use_stored_engines``); unset, presets only."""


def _stored_engine(name: object) -> dict[str, Any] | None:
    lookup = STORED_ENGINES.get()
    if lookup is None or not isinstance(name, str):
        return None
    engine = lookup(name)
    return copy.deepcopy(engine) if engine is not None else None


def _unknown_preset(name: object, loc: tuple[str, ...] = ()) -> ValidationError:
    stored = " or an engine stored by name (GET /v1/engines)" if STORED_ENGINES.get() else ""
    close = difflib.get_close_matches(str(name), list(ENGINES), n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    return _validation_error(
        loc,
        "unknown_preset",
        f"engine preset {name!r} does not exist; one of {sorted(ENGINES)}{stored}{hint}",
        name,
    )


def _named_engine(name: object, loc: tuple[str, ...] = ()) -> dict[str, Any]:
    """A preset's engine, else the one stored under the name."""
    if isinstance(name, str) and name in ENGINES:
        return _preset_engine(name)
    stored = _stored_engine(name)
    if stored is None:
        raise _unknown_preset(name, loc)
    return stored


def _resolve_engine(value: Any) -> Any:
    """A preset or stored engine name, or ``{"preset": name, <section>: {overrides}}``,
    to a full engine."""
    if isinstance(value, str):
        return _named_engine(value)
    if isinstance(value, dict) and "preset" in value:
        overrides = dict(value)
        name = overrides.pop("preset")
        base = copy.deepcopy(_named_engine(name, ("preset",)))
        if overrides.get("oil") is not None:
            oil_takes_over(base)
        return _deep_merge(base, overrides)
    return value


def oil_takes_over(engine: dict[str, Any]) -> None:
    """An engine (API form) given an oil: its contacts' fixed viscosities make way for
    the oil's (set to null; those a preset override sets again stay fixed)."""
    for section in ("skirt", "rings"):
        if isinstance(engine.get(section), dict):
            engine[section]["viscosity_mPa_s"] = None
    bearings = engine.get("bearings")
    if isinstance(bearings, dict):
        for film in [bearings.get("conrod"), *(bearings.get("mains") or [])]:
            if isinstance(film, dict):
                film["viscosity_mPa_s"] = None


EngineOverride = create_model(
    "EngineOverride",
    __config__=ConfigDict(
        extra="forbid",
        json_schema_extra={
            "examples": [
                {"preset": DEFAULT_ENGINE, "crank_train": {"rod_length_mm": 140}},
                {"preset": DEFAULT_ENGINE, "skirt": {"radial_clearance_um": 25}},
                {
                    "preset": DEFAULT_ENGINE,
                    "rings": {"rings": [{"tension_N": 10.0}, {}, {}]},
                    "bearings": {"conrod": {"radial_clearance_um": 30}},
                },
            ]
        },
    ),
    __doc__="A preset with some fields overridden: each section a partial object whose "
    "given fields replace the preset's. A list of objects (rings, their lands, main "
    "bearings) as long as the preset's overrides item by item ({} keeps an item), or, "
    "when the preset's has one item, every item overrides that one; any other list "
    "replaces the preset's whole.",
    preset=(str, Field(description=f"Preset name, one of {sorted(ENGINES)}")),
    name=(str | None, None),
    **{  # type: ignore[call-overload]
        section: (dict[str, Any] | None, Field(None, description=f"Partial {section}"))
        for section in [*EngineSchema.sections(), "bearings"]
    },
    oil=(
        OilSchema | None,
        Field(
            None,
            description="The engine's oil; the preset's fixed viscosities make way "
            "for it (those given here stay fixed)",
        ),
    ),
)

EngineInput = Annotated[
    EngineSchema,
    BeforeValidator(_resolve_engine, json_schema_input_type=str | EngineSchema | EngineOverride),
    Field(description="A preset name, a full engine object, or a preset with overrides"),
]
