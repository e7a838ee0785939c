"""The errors the solver raises on purpose, one hierarchy.

::

    SolverError                   every deliberate failure of a solve
    ├── InputError                an input outside its range: its solver path, SI value, limit
    ├── NonConvergence            an iteration stopped short of its tolerance; no numbers
    │   ├── ConvergenceError      a component's iteration (skirt, rings, blow-by, bearings,
    │   │                         mobility): which, where and how far
    │   └── FilmConvergenceError  one film solve (Reynolds and its cavitation, a
    │                             superposition) did not meet its tolerance
    └── TimeLimitExceeded         a solve ran past its cooperative time limit

Each is also the built-in its callers already catch: ``InputError`` a ``ValueError``, the
others a ``RuntimeError``. They are re-exported where they lived before this module
(``solver.params.InputError``, ``solver.components.ConvergenceError`` and
``TimeLimitExceeded``, ``solver.lubrication.reynolds.ConvergenceError``, which is
:class:`FilmConvergenceError`), so existing imports keep working.

The two kinds of non-convergence are siblings, not one class: the bearings read a
component's :class:`ConvergenceError` from a mobility orbit as "the film collapsed
here" (a fallback start, a temperature too hot to carry the load), and a failed film
solve must not be taken for that; a film's failure reaches the caller wrapped in a
component's error that says where it happened. Catch :class:`NonConvergence` for both.
"""

from __future__ import annotations

__all__ = [
    "ConvergenceError",
    "FilmConvergenceError",
    "InputError",
    "NonConvergence",
    "SolverError",
    "TimeLimitExceeded",
]


class SolverError(Exception):
    """A solve failed on purpose: bad input, no convergence or no time left."""


class InputError(SolverError, ValueError):
    """An input outside its physical range: the solver's path of it, its value and its
    limit, all in SI and in the solver's names.

    path : where the input sits among the solver's dataclasses, dotted attribute names
        with list indices in brackets: ``operating_point.speed``, ``crank_offset``,
        ``engine.crank_train.rod_length``, ``rings[1].lands[0].width``. A check that
        does not know where its dataclass sits raises the path inside it (a
        :class:`~solver.rings.RingPack`'s ``rings[1].width``); whoever knows adds the
        rest with :meth:`within` (``engine.rings``).
    value : the value as given, SI
    limit : the rule the value breaks, words and ``{}`` where a number of ``bounds``
        goes: ``"|Co| <= {}"``
    bounds : the numbers of the rule, SI, in ``unit``
    unit : the SI unit of ``value`` and ``bounds`` (``"m"``, ``"Pa"``; ``""`` for none)
    reason : why, in words (optional)

    ``str()`` reads ``path = value is outside its limit (rule): reason``, the bounds with
    their SI unit. :mod:`api.export` maps the path to the request's field and shows
    the value and the bounds in the API's units: the solver names no API field.
    """

    def __init__(
        self,
        path: str,
        value: object,
        limit: str,
        reason: str = "",
        *,
        bounds: tuple[float, ...] = (),
        unit: str = "",
    ) -> None:
        self.path = path
        self.value = value
        self.limit = limit
        self.reason = reason
        self.bounds = tuple(float(b) for b in bounds)
        self.unit = unit
        text = f"{path} = {value!r} is outside its limit ({self.rule()})"
        super().__init__(f"{text}: {reason}" if reason else text)

    def rule(self, scale: float = 1.0, offset: float = 0.0, unit: str | None = None) -> str:
        """The limit with its bounds filled in, ``bound * scale + offset`` in ``unit``
        (by default SI, in :attr:`unit`)."""
        if not self.bounds:
            return self.limit
        shown = self.unit if unit is None else unit
        numbers = [
            f"{b * scale + offset:.6g}" + (f" {shown}" if shown else "") for b in self.bounds
        ]
        return self.limit.format(*numbers)

    def within(self, prefix: str) -> InputError:
        """The same error at ``prefix.path``: where the caller knows the checked
        dataclass sits (``exc.within("engine.skirt")``)."""
        path = f"{prefix}.{self.path}" if self.path else prefix
        return InputError(
            path, self.value, self.limit, self.reason, bounds=self.bounds, unit=self.unit
        )


class NonConvergence(SolverError, RuntimeError):
    """An iteration stopped without meeting its tolerance; no numbers are returned."""


class ConvergenceError(NonConvergence):
    """A component's iteration did not converge: says which, where and how far."""


class FilmConvergenceError(NonConvergence):
    """A film solve (Reynolds, its cavitation, a superposition) stopped without meeting
    its tolerance; no numbers are returned."""


class TimeLimitExceeded(SolverError, RuntimeError):
    """A solve ran past the time limit of :func:`solver.components.time_limit`; says
    where it stopped."""
