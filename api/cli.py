"""The ``desaxe`` command: ``serve`` the API, ``warm`` the solver's caches, ``solve`` one
case file, list ``presets``.

Each command imports what it needs inside its function (start-up speed: ``desaxe
--help`` or ``desaxe presets`` loads neither the app nor the solver's kernels)."""

from __future__ import annotations

import argparse
import json
import os
import signal
import sys
from pathlib import Path
from typing import Any

from pydantic import ValidationError


def _serve(args: argparse.Namespace) -> int:
    import uvicorn

    from api.main import create_app
    from api.serving import uvicorn_options
    from api.settings import Settings

    given = {"host": args.host, "port": args.port, "workers": args.workers}
    settings = Settings(**{k: v for k, v in given.items() if v is not None})
    print(
        f"desaxe: serving http://{settings.host}:{settings.port} (docs at /docs); /health "
        f"answers 503 'starting' until the {settings.workers} worker processes are warm",
        file=sys.stderr,
    )
    # desaxe.access logs each request with its id; uvicorn's own access line would repeat it
    uvicorn.run(create_app(settings), host=settings.host, port=settings.port, access_log=False,
                **uvicorn_options(settings))  # fmt: skip
    return 0


QUIET_LINE_S = 15.0
"""Without a terminal (a log, CI) ``desaxe warm`` repeats its stage this often."""


def _warm(args: argparse.Namespace) -> int:
    """Every stage of solver.warm as a line; on a terminal a progress bar whose clock
    ticks while a stage compiles, elsewhere the stage again every ``QUIET_LINE_S``."""
    import threading
    import time

    from tqdm import tqdm

    import solver

    t0 = time.perf_counter()
    tty = sys.stderr.isatty()
    bar = tqdm(total=0, desc="warm-up", unit="stage", file=sys.stderr, disable=not tty,
               bar_format="{n_fmt}/{total_fmt} |{bar:20}| {elapsed} {desc}")  # fmt: skip
    current = ""
    stop = threading.Event()

    def tick() -> None:
        last_line = time.perf_counter()
        while not stop.wait(1.0):
            if tty:
                bar.refresh()
            elif time.perf_counter() - last_line >= QUIET_LINE_S:
                last_line = time.perf_counter()
                print(f"warm-up {current}: still going ({last_line - t0:.0f} s)", file=sys.stderr)

    def stage(n: int, total: int, what: str) -> None:
        nonlocal current
        bar.total = total
        bar.update(n - 1 - bar.n)
        current = f"[{n}/{total}] {what}"
        tqdm.write(f"warm-up {current} (at {time.perf_counter() - t0:.1f} s)", file=sys.stderr)
        bar.set_description_str(what)

    ticker = threading.Thread(target=tick, daemon=True)
    ticker.start()
    try:
        seconds = solver.warm(stage)
        bar.update(bar.total - bar.n)
    finally:
        stop.set()
        bar.close()
    print(f"solver warmed in {seconds:.1f} s (kernels in the numba cache, bearing maps on disk)")
    return 0


def _fail(message: str) -> int:
    print(f"desaxe: {message}", file=sys.stderr)
    return 2


def _read(path: str) -> str:
    return sys.stdin.read() if path == "-" else Path(path).read_text()


def _print_errors(exc: ValidationError) -> int:
    for err in exc.errors():
        where = ".".join(str(p) for p in err["loc"]) or "case"
        got = err.get("input")
        shown = f" (got {got!r})" if isinstance(got, (int, float, str)) else ""
        print(f"desaxe: {where}: {err['msg']}{shown}", file=sys.stderr)
    return 2


def _bar(args: argparse.Namespace, total: float, unit: str, desc: str) -> Any:
    """A tqdm bar on stderr: on a terminal, or anywhere with ``--progress``."""
    from tqdm import tqdm

    show = args.progress if args.progress is not None else sys.stderr.isatty()
    fmt = "{desc} {percentage:3.0f}% |{bar:24}| {elapsed}<{remaining}"
    return tqdm(total=total, unit=unit, desc=desc, file=sys.stderr, disable=not show,
                bar_format=fmt)  # fmt: skip


def _write_out(path: str, data: dict[str, Any], csv_text: str) -> None:
    """``--out``: JSON or CSV by the file's suffix."""
    target = Path(path)
    if target.suffix.lower() == ".csv":
        target.write_text(csv_text)
    else:
        target.write_text(json.dumps(data, indent=2) + "\n")
    print(f"desaxe: wrote {target}", file=sys.stderr)


def _check_out(path: str | None) -> str | None:
    if path is not None and Path(path).suffix.lower() not in (".json", ".csv"):
        return f"--out {path}: give a .json or a .csv file"
    return None


def _solve(args: argparse.Namespace) -> int:
    from api import export
    from api.schemas.case import CaseCreate
    from api.schemas.paths import describe_input_error
    from api.tables import to_csv
    from solver import InputError, run_case

    if (bad := _check_out(args.out)) is not None:
        return _fail(bad)
    try:
        text = _read(args.case)
    except OSError as exc:
        return _fail(f"cannot read {args.case}: {exc.strerror}")
    try:
        case = CaseCreate.model_validate_json(text)
    except ValidationError as exc:
        return _print_errors(exc)
    bar = _bar(args, 100.0, "%", "solving")

    def progress(fraction: float) -> None:
        bar.update(max(0.0, 100.0 * fraction - bar.n))

    try:
        result = run_case(case.to_case(), progress)
    except InputError as exc:
        loc, msg, _ = describe_input_error(exc)
        return _fail(f"{'.'.join(str(p) for p in loc)}: {msg}")
    finally:
        bar.close()
    summary: dict[str, Any] = {"id": case.case_id(), **export.summary(result)}
    if args.out is not None:
        series = export.series(result)
        columns = list(series.values())
        lines = [dict(zip(series, row, strict=True)) for row in zip(*columns, strict=True)]
        _write_out(args.out, {**summary, "series": series}, to_csv(lines))
    print(json.dumps(summary, indent=2))
    return 0


def _sweep(args: argparse.Namespace) -> int:
    """A sweep's grid solved in a local process pool, then its rows and Table 3."""
    import concurrent.futures
    import multiprocessing
    import os

    from api.jobs import worker
    from api.schemas.sweeps import SweepCreate
    from api.studies import cells_of, reduction_table, sweep_rows
    from api.tables import flat_rows, to_csv
    from db.models import Job
    from db.store import CaseRecord

    if (bad := _check_out(args.out)) is not None:
        return _fail(bad)
    try:
        sweep = SweepCreate.model_validate_json(_read(args.sweep))
    except OSError as exc:
        return _fail(f"cannot read {args.sweep}: {exc.strerror}")
    except ValidationError as exc:
        return _print_errors(exc)
    grid = sweep.cells()
    ids = [case.case_id() for _, _, case in grid]
    records: dict[str, CaseRecord] = {}
    workers = args.workers or os.cpu_count() or 1
    bar = _bar(args, len(grid), "cell", f"{len(grid)} cells on {workers} processes")
    ctx = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(workers, mp_context=ctx) as pool:
        futures = {
            pool.submit(worker.solve, case.model_dump(mode="json")): (cid, case)
            for cid, (_, _, case) in zip(ids, grid, strict=True)
        }
        for fut in concurrent.futures.as_completed(futures):
            cid, _ = futures[fut]
            job = Job(id=cid, request={}, solver_version="")
            try:
                summary, _series = fut.result()
                job.status = "done"
                records[cid] = CaseRecord(job, summary)
            except Exception as exc:  # a failed cell is a row with its error
                job.status, job.error = "failed", f"{type(exc).__name__}: {exc}"
                records[cid] = CaseRecord(job, None)
            bar.update(1)
    bar.close()
    request = sweep.model_dump(mode="json")
    cells = cells_of(request, ids)
    rows = sweep_rows(cells, records)
    failed = [r for r in rows if r["status"] != "done"]
    table = reduction_table(cells, rows) if not failed else None
    result = {"id": sweep.sweep_id(), "rows": rows, "table": table}
    if args.out is not None:
        _write_out(args.out, result, to_csv(flat_rows(rows, table)))
    else:
        print(json.dumps(result, indent=2))
    for row in failed:
        print(f"desaxe: cell {row['case_id']} failed: {row.get('error')}", file=sys.stderr)
    return 1 if failed else 0


def _presets(args: argparse.Namespace) -> int:
    from api.defaults import (
        BEARINGS_DEFAULTS,
        OIL_DEFAULTS,
        RINGS_DEFAULTS,
        SKIRT_DEFAULTS,
        defaults_markdown,
        grades_markdown,
        load_presets_markdown,
    )
    from solver.presets import ENGINES

    if not args.table:
        print("\n".join(ENGINES))
        return 0
    print(f"## Defaults ({', '.join(ENGINES)})\n")
    print(defaults_markdown())
    print("\n## Piston skirt\n")
    print(defaults_markdown(SKIRT_DEFAULTS))
    print("\n## Ring pack\n")
    print(defaults_markdown(RINGS_DEFAULTS))
    print("\n## Engine bearings\n")
    print(defaults_markdown(BEARINGS_DEFAULTS))
    print("\n## The oil (engine.oil)\n")
    print(grades_markdown())
    print()
    print(defaults_markdown(OIL_DEFAULTS))
    print("\n## Load presets\n")
    print(load_presets_markdown())
    return 0


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="desaxe", description="Engine crank-train loads and friction with a crank offset."
    )
    sub = p.add_subparsers(dest="command", required=True)
    serve = sub.add_parser("serve", help="run the HTTP API (uvicorn)")
    serve.add_argument("--host", help="bind address (DESAXE_HOST, default 127.0.0.1)")
    serve.add_argument("--port", type=int, help="port (DESAXE_PORT, default 8000)")
    serve.add_argument("--workers", type=int, help="solver processes (DESAXE_WORKERS)")
    serve.set_defaults(run=_serve)
    warm = sub.add_parser(
        "warm", help="compile the numba kernels and tabulate the bearing maps into their caches"
    )
    warm.set_defaults(run=_warm)
    progress = argparse.ArgumentParser(add_help=False)
    progress.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="a progress bar on stderr (default: on a terminal only)",
    )
    progress.add_argument(
        "--out", metavar="FILE", help="also write the result to FILE: .json, or .csv (a table)"
    )
    solve = sub.add_parser(
        "solve", parents=[progress], help="solve one case file in this process, print the summary"
    )
    solve.add_argument("case", help="a JSON case as POST /v1/cases takes it; - reads stdin")
    solve.set_defaults(run=_solve)
    sweep = sub.add_parser(
        "sweep",
        parents=[progress],
        help="solve a sweep file's grid in local processes, print its rows and Table 3",
    )
    sweep.add_argument("sweep", help="a JSON sweep as POST /v1/sweeps takes it; - reads stdin")
    sweep.add_argument("--workers", type=int, help="solver processes (default: the CPU count)")
    sweep.set_defaults(run=_sweep)
    presets = sub.add_parser("presets", help="list the engine presets")
    presets.add_argument(
        "--table", action="store_true", help="print the defaults and the load presets (Markdown)"
    )
    presets.set_defaults(run=_presets)
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        code: int = args.run(args)
        sys.stdout.flush()  # a closed pipe shows here, not at exit as a traceback
    except BrokenPipeError:
        # the reader went away (`desaxe presets --table | head`): stop quietly, as
        # a Unix tool killed by SIGPIPE would, and keep Python's exit flush from failing
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 128 + signal.SIGPIPE
    return code


if __name__ == "__main__":
    sys.exit(main())
