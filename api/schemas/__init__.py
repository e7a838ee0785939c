"""The HTTP API's models, in engineering units: the unit is in every field name and
every numeric field carries its physical limits, so the OpenAPI page documents them.
Conversion to the solver's SI dataclasses happens here and only here: each field of an
engine section is marked with ``SI`` (the solver attribute and the factor to SI), and
the generic ``_Section`` converts both ways; adding an engine section is one class plus
one line in ``EngineSchema``.

Module map (each imports only those above it)
----------
units            ``SI``, ``_Section``, the error helpers and examples the sections share
crank_train      crank-train geometry, masses, crankshaft, the journal bearings' size
components       the skirt, the ring pack (rings, lands, face profiles), the bearing films
oil              the engine's oil: an SAE grade or a user oil
engine           ``EngineSchema``, presets and their overrides, stored engines
paths            a solver ``InputError`` at the API's field path, in its units
operating_point  speed, load (preset, targets, trace), combustion, temperatures
case             the options and ``CaseCreate``: the resolved request and its cache key
summary          ``CaseSummary``: what a solved case answers, every number with its unit
responses        a case as shown, the presets, the oils, health, problem details
steady           ``POST /v1/bearings/steady``: its request and answer
sweeps           the sweep and duty-cycle optimisation requests and answers

Underscore names are shared between these modules, not outside the package. The names
below are the package's surface (``from api.schemas import CaseCreate``).
"""

from api.schemas.case import MIN_STEP_WITH_COMPONENTS_DEG, CaseCreate, OptionsSchema
from api.schemas.components import (
    MAX_PROFILE_POINTS,
    BearingsSchema,
    RingLandSchema,
    RingSchema,
    RingsSchema,
    SkirtSchema,
)
from api.schemas.crank_train import (
    MAX_CYLINDERS,
    CrankshaftSchema,
    CrankTrainSchema,
    JournalBearingSchema,
    MassesSchema,
)
from api.schemas.engine import EngineInput, EngineSchema, _preset_engine
from api.schemas.oil import OilGrade, OilSchema
from api.schemas.operating_point import (
    MAX_TRACE_POINTS,
    CombustionSchema,
    LoadSpec,
    OperatingPointSchema,
    TraceSchema,
)
from api.schemas.paths import describe_input_error, input_validation_error
from api.schemas.responses import TERMINAL, CasePublic, CaseStatus, offset_warnings
from api.schemas.summary import CaseSummary
from api.schemas.units import DEFAULT_ENGINE, SI

__all__ = [
    "DEFAULT_ENGINE",
    "MAX_CYLINDERS",
    "MAX_PROFILE_POINTS",
    "MAX_TRACE_POINTS",
    "MIN_STEP_WITH_COMPONENTS_DEG",
    "SI",
    "TERMINAL",
    "BearingsSchema",
    "CaseCreate",
    "CasePublic",
    "CaseStatus",
    "CaseSummary",
    "CombustionSchema",
    "CrankTrainSchema",
    "CrankshaftSchema",
    "EngineInput",
    "EngineSchema",
    "JournalBearingSchema",
    "LoadSpec",
    "MassesSchema",
    "OilGrade",
    "OilSchema",
    "OperatingPointSchema",
    "OptionsSchema",
    "RingLandSchema",
    "RingSchema",
    "RingsSchema",
    "SkirtSchema",
    "TraceSchema",
    "_preset_engine",
    "describe_input_error",
    "input_validation_error",
    "offset_warnings",
]
