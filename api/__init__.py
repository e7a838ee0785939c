"""desaxe HTTP service: FastAPI in front of the solver, SQLite (or PostgreSQL) as cache
and job store, the local process pool (or a Dask cluster) for the solves.

Module map
----------
settings       the one ``Settings`` class (environment variables), built in the app factory
export         the API's names, units and paths of the solver's SI answers and errors: one
               table each (series, summary and extras; error paths to request fields)
schemas/       request and response models in engineering units (units, engine sections,
               operating point, case, the typed summary, responses, sweeps); conversion
               to the solver (``api.sweep_schemas`` is the sweeps' earlier import path)
jobs/          the executor protocol, the local pool, Dask, the ``JobManager``, the worker
               (``api.worker`` and ``api.dask_executor`` are earlier import paths)
studies/       sweeps and optimisations: rows, Table 3, the bounded search, duty shares, the
               manager (``api.sweeps`` is its earlier import path)
plots          the figures of a case or a sweep (matplotlib, run in the workers)
report         the self-contained HTML report of a case or a sweep (run in the workers)
tables         a sweep's rows and Table 3 as one flat table: CSV, Parquet
traces         measured pressure traces from CSV, any angle convention, cycles averaged
client         the Python client of the service (httpx, sync and async)
security       optional API keys on every /v1 route
observability  request ids and JSON logs
problems       RFC 9457 problem+json answers: the one builder of every error answer
errors         the exception handlers, the body-size limit
main           ``create_app``: the app factory and its lifespan (pool, store, manager)
routes/        cases, listing, plots (and reports), presets, oils, engines, traces,
               bearings, sweeps (and events), health
cli            the ``desaxe`` command: serve, warm, solve, sweep, presets
local          a service in a child process on a free local port (examples, benchmarks, tests)
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("desaxe")
except PackageNotFoundError:  # pragma: no cover - running from a bare checkout
    __version__ = "0.0.0"
