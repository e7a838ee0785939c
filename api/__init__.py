"""desaxe HTTP service: FastAPI in front of the solver, SQLite as cache and job store.

Module map
----------
settings    the one ``Settings`` class (environment variables), built in the app factory
schemas     request and response models in engineering units; conversion to the solver
jobs        executor interface, the local process pool and the ``JobManager``
worker      the pure function the pool runs: request dict in, summary and series out
errors      RFC 9457 problem details and the exception handlers
main        ``create_app``: the app factory and its lifespan (pool, store, manager)
routes/     cases, presets, health
cli         the ``desaxe`` command: serve, solve, presets
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("desaxe")
except PackageNotFoundError:  # pragma: no cover - running from a bare checkout
    __version__ = "0.0.0"
