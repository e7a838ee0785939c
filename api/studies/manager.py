"""The manager of sweeps and duty-cycle optimisations, in the API process.

:class:`SweepManager`, in the API process, on top of the :class:`~api.jobs.JobManager`::

    POST  -> equal id done ....... answered from the store (200, X-Cache: hit)
             equal id running .... the same run (coalesced)
             otherwise ........... Sweep row queued, a task started
    task  -> every cell submitted as an ordinary case (cached, shared with /v1/cases) and
             followed through JobManager.subscribe; a failed or cancelled cell fails
             the sweep with that cell's error (the other cells still finish and stay cached)
             and so does a failed grid case of an optimisation; a failed case of a
             search (a skirt that does not converge there) only ends that search:
             the optimum is the best found, with ``search_error`` saying why
          -> per operating point, scipy's bounded Brent in a search thread whose every
             evaluation is a case submitted on the event loop and awaited there
             (asyncio.run_coroutine_threadsafe): no solve and no wait in the event loop
          -> the optimum stored, status done; subscribers (SSE) called on each change
    DELETE -> by its creator (or an admin key): the run stopped, its unfinished cells
             cancelled unless another key or sweep still wants them (finished ones stay
             cached), status cancelled

Ownership and budgets: a run holds a claim (a token of its own) on every case it
follows, so a cancel of a shared case by another key only withdraws that key's claim,
and a cell cancelled all the same (an admin, another replica) is submitted again
(``MAX_CELL_RESUBMITS``). A request is estimated in solve units before it is queued
(``api.budget``): past ``DESAXE_MAX_REQUEST_COST`` it is refused, and it is booked on
its key (what is left of it, as it runs) against ``DESAXE_MAX_KEY_COST``.

The rows and the table are not stored: they are rebuilt from the cells' cached
summaries when read, so a sweep reads the same after a restart. A sweep carries its
owner's lease, as a job does: one that a stopped service handed back, or a dead
replica left, is resumed from its stored request by the next start or by a live
replica once the lease has run out (its finished cells, and the search's finished
cases, come from the cache); a sweep a live replica runs is followed, not run twice.
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import functools
import logging
import math
import threading
import uuid
from collections.abc import Awaitable, Callable, Coroutine, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from api.budget import Estimate, OverBudget, optimize_estimate, sweep_estimate
from api.jobs import JobManager, NotOwner, QueueFull
from api.schemas.case import CaseCreate
from api.schemas.responses import TERMINAL, offset_warnings
from api.schemas.sweeps import OptimizeCreate, OptimizePublic, SweepCreate, SweepPublic
from api.security import Caller
from api.studies.duty import duty_shares
from api.studies.rows import cells_of, objective_loss, point_label, summary_of, sweep_rows
from api.studies.search import EvaluationFailed, Refinement, optimum_entry, refine, snap
from api.studies.table import reduction_table
from db.models import Sweep
from db.store import CaseRecord, Store
from solver import SOLVER_VERSION

log = logging.getLogger("desaxe.sweeps")


SEARCH_THREADS = 4
"""Searches running at once (each thread mostly waits for its cases)."""
RECHECK_S = 5.0
"""A case is re-read at least this often even without an event (a safety net)."""
POLL_S = 0.25
"""How often a search thread checks whether its sweep was stopped."""
QUEUE_RETRY_S = 1.0
"""Wait before submitting a cell again when the case queue is full."""
MAX_CELL_RESUBMITS = 3
"""Times a run submits again a case of its own that was cancelled under it (by an admin
key, or on another replica) before the run fails with that case."""

Kind = Literal["sweep", "optimize"]


class SweepNotFound(LookupError):
    pass


class SweepFailed(Exception):
    """A sweep that cannot finish; the message is what its ``error`` shows."""


class _Stopped(Exception):
    """Raised in a search thread when its sweep was stopped."""


class SweepFinished(Exception):
    """A cancel of a sweep that is already done or failed (409)."""

    def __init__(self, kind: str, status: str) -> None:
        self.status = status
        what = "sweep" if kind == "sweep" else "optimisation"
        super().__init__(
            f"the {what} is already {status}; only queued or running ones can be cancelled"
        )


def _leaf(exc: BaseException) -> BaseException:
    """The first failure inside (nested) exception groups, a SweepFailed first."""
    if isinstance(exc, BaseExceptionGroup):
        leaves = [_leaf(e) for e in exc.exceptions]
        return next((e for e in leaves if isinstance(e, SweepFailed)), leaves[0])
    return exc


@dataclass(eq=False)
class _Run:
    id: str
    kind: Kind
    status: str = "queued"
    progress: float = 0.0
    stop: threading.Event = field(default_factory=threading.Event)
    task: asyncio.Task[None] | None = None
    background: set[asyncio.Task[Any]] = field(default_factory=set)
    creator: str = ""
    """Hashed id of the key that created it (``api.security.key_id``)."""
    owners: set[str] = field(default_factory=set)
    """Keys that posted it while it runs; a cancel by one withdraws it, the last stops it."""
    cost: float = 0.0
    """Its estimate in solve units, booked on ``creator`` (what is left, as it runs)."""
    holder: str = field(default_factory=lambda: f"run:{uuid.uuid4().hex}")
    """Its claim on the cases it follows (``JobManager.hold``)."""
    cases: set[str] = field(default_factory=set)
    """Every case id it has followed (the cells of a cancelled run are found here)."""
    cancelled: bool = False


Report = Callable[[CaseRecord], None]


class SweepManager:
    """Runs the sweeps and optimisations of this API process; their only writer."""

    def __init__(
        self,
        jobs: JobManager,
        store: Store,
        *,
        search_threads: int = SEARCH_THREADS,
        max_request_cost: float = math.inf,
    ):
        self._jobs = jobs
        self._max_request_cost = max_request_cost
        self._store = store
        self._runs: dict[str, _Run] = {}
        self._listeners: dict[str, set[Callable[[str], None]]] = {}
        self._lock = asyncio.Lock()
        self._search_pool = ThreadPoolExecutor(search_threads, thread_name_prefix="desaxe-search")
        self._stop_keeping: Callable[[], None] | None = None

    @property
    def _single_process(self) -> bool:
        return bool(getattr(self._store, "single_process", True))

    async def start(self) -> None:
        """Run on the sweeps an earlier run of this service, or a replica that died,
        left unfinished (their finished cells come from the cache); then keep this
        process's sweep leases and take over the sweeps of replicas that die, as the
        job manager does with jobs. On SQLite this process is the only one, so every
        unfinished sweep is its own from before."""
        await self._adopt(any_lease=self._single_process)
        self._stop_keeping = self._jobs.on_lease_round(self._keep_leases)

    async def _adopt(self, *, any_lease: bool) -> int:
        rows = await asyncio.to_thread(
            self._store.claim_orphan_sweeps,
            self._jobs.instance,
            self._jobs.lease_s,
            any_lease=any_lease,
        )
        for row in rows:
            try:
                await self._resume(row)
                log.warning("%s %s left unfinished by an earlier or dead process resumed",
                            row.kind, row.id)  # fmt: skip
            except Exception as exc:
                await asyncio.to_thread(
                    self._store.fail_sweep,
                    row.id,
                    f"interrupted, and could not be resumed ({type(exc).__name__}: {exc}); "
                    "submit it again",
                )
        return len(rows)

    async def _keep_leases(self) -> None:
        """A round of the job manager's lease keeper: renew this process's sweep
        leases, take over the sweeps of replicas that died."""
        await asyncio.to_thread(
            self._store.renew_sweep_leases, self._jobs.instance, self._jobs.lease_s
        )
        await self._adopt(any_lease=False)
        await self._stop_cancelled()

    async def _stop_cancelled(self) -> None:
        """Stop the runs here whose sweep was cancelled through another replica."""
        for run in list(self._runs.values()):
            row = await asyncio.to_thread(self._store.get_sweep, run.id)
            if row is not None and row.status == "cancelled" and self._runs.get(run.id) is run:
                log.info("%s %s was cancelled elsewhere; stopping it here", run.kind, run.id)
                await self._stop_run(run)

    async def _resume(self, row: Sweep) -> None:
        req: SweepCreate | OptimizeCreate
        if row.kind == "sweep":
            req = SweepCreate.model_validate(row.request)
            same = await asyncio.to_thread(req.sweep_id) == row.id
        else:
            req = OptimizeCreate.model_validate(row.request)
            same = await asyncio.to_thread(req.optimize_id) == row.id
        if not same:
            raise ValueError(f"the solver changed since ({row.solver_version} -> {SOLVER_VERSION})")
        if isinstance(req, SweepCreate):
            await self.submit_sweep(req, row.creator, resumed=True)
        else:
            await self.submit_optimize(req, row.creator, resumed=True)

    async def stop(self) -> None:
        """Stop every run and hand its sweep back: the next start, or another replica,
        runs it on."""
        if self._stop_keeping is not None:
            self._stop_keeping()
            self._stop_keeping = None
        runs = list(self._runs.values())
        for run in runs:
            run.stop.set()
            if run.task is not None:
                run.task.cancel()
        await asyncio.gather(*(r.task for r in runs if r.task), return_exceptions=True)
        try:
            n = await asyncio.to_thread(self._store.release_sweeps, self._jobs.instance)
        except Exception as exc:  # a read-only or lost store: the leases run out instead
            log.error("could not hand the unfinished sweeps back (%s)", exc)
            n = 0
        if n:
            log.info("%d unfinished sweeps handed back", n)
        self._runs.clear()
        await asyncio.to_thread(self._search_pool.shutdown, True, cancel_futures=True)

    # ------------------------------------------------------------ listeners

    def subscribe(self, sweep_id: str, callback: Callable[[str], None]) -> Callable[[], None]:
        """Call ``callback(sweep_id)`` on each change of status or progress."""
        self._listeners.setdefault(sweep_id, set()).add(callback)

        def unsubscribe() -> None:
            callbacks = self._listeners.get(sweep_id)
            if callbacks is not None:
                callbacks.discard(callback)
                if not callbacks:
                    del self._listeners[sweep_id]

        return unsubscribe

    def _publish(self, sweep_id: str) -> None:
        for callback in list(self._listeners.get(sweep_id, ())):
            try:
                callback(sweep_id)
            except Exception:
                log.exception("a listener of sweep %s failed", sweep_id)

    def _advance(self, run: _Run, progress: float, started: bool) -> None:
        """Record progress (and the first start) of a live run, and tell the listeners."""
        progress = min(max(progress, run.progress), 1.0)
        status = "running" if started or run.status == "running" else run.status
        if (status, progress) == (run.status, run.progress):
            return
        if status != run.status:
            task = asyncio.create_task(
                asyncio.to_thread(self._store.mark_sweep_running, run.id, progress)
            )
            run.background.add(task)
            task.add_done_callback(run.background.discard)
        run.status, run.progress = status, progress
        if run.cost:
            self._jobs.book(run.creator, f"sweep:{run.id}", run.cost * (1.0 - progress))
        self._publish(run.id)

    # ---------------------------------------------------------------- reads

    async def state(self, sweep_id: str, kind: Kind) -> tuple[Sweep, str, float]:
        """The stored sweep with its live status and progress."""
        row = await asyncio.to_thread(self._store.get_sweep, sweep_id)
        if row is None or row.kind != kind:
            raise SweepNotFound(sweep_id)
        if row.status == "done" and not _intact_done(row) and sweep_id not in self._runs:
            # its stored answer is damaged (the store logged it): never served, run
            # again (its cells come from the cache, a damaged one is solved again)
            log.warning("%s %s: its stored answer is damaged; running it again", kind, sweep_id)
            await asyncio.to_thread(self._store.reopen_sweep, sweep_id)
            await self._resume(row)
            row = await asyncio.to_thread(self._store.get_sweep, sweep_id) or row
        run = self._runs.get(sweep_id)
        if run is not None:
            return row, run.status, run.progress
        return row, row.status, row.progress

    async def status(self, sweep_id: str, kind: Kind) -> tuple[str, float]:
        """Status and progress, from memory while the run is live (SSE reads this often)."""
        run = self._runs.get(sweep_id)
        if run is not None and run.kind == kind:
            return run.status, run.progress
        _, status, progress = await self.state(sweep_id, kind)
        return status, progress

    async def sweep_view(self, sweep_id: str, again: bool = True) -> SweepPublic:
        row, status, progress = await self.state(sweep_id, "sweep")
        if status == "done" and again:
            records = await asyncio.to_thread(self._store.get_cases, row.cell_ids)
            if any(r.corrupt for r in records.values()) and sweep_id not in self._runs:
                # a cell's stored summary is damaged (logged by the store): its rows and
                # table are not served; the sweep runs again and that cell is solved again
                log.warning("sweep %s: a cell's stored result is damaged; running it again",
                            sweep_id)  # fmt: skip
                await asyncio.to_thread(self._store.reopen_sweep, sweep_id)
                await self._resume(row)
                return await self.sweep_view(sweep_id, again=False)
        data: dict[str, Any] = {
            "id": row.id,
            "status": status,
            "progress": progress,
            "created_at": row.created_at,
            "finished_at": row.finished_at if status in TERMINAL else None,
            "error": row.error if status == "failed" else None,
            "cells": len(row.cell_ids),
            "request": row.request,
            "warnings": offset_warnings(row.request.get("crank_offsets_mm"), "crank_offsets_mm"),
            **_estimated(sweep_estimate(row.request)),
        }
        if status in ("done", "failed", "cancelled"):
            data.update(await asyncio.to_thread(self._results, row, status == "done"))
        return SweepPublic.model_validate(data)

    def _results(self, row: Sweep, done: bool) -> dict[str, Any]:
        cells = cells_of(row.request, row.cell_ids)
        rows = sweep_rows(cells, self._store.get_cases(row.cell_ids))
        out: dict[str, Any] = {"rows": rows}
        if done:
            out["table"] = reduction_table(cells, rows)
            out["optimum"] = (row.optimum or {}).get("optimum")
        return out

    async def optimize_view(self, optimize_id: str) -> OptimizePublic:
        row, status, progress = await self.state(optimize_id, "optimize")
        data: dict[str, Any] = {
            "id": row.id,
            "status": status,
            "progress": progress,
            "created_at": row.created_at,
            "finished_at": row.finished_at if status in TERMINAL else None,
            "error": row.error if status == "failed" else None,
            "request": row.request,
            **_estimated(optimize_estimate(row.request)),
        }
        if status == "done":
            data.update(row.optimum or {})
        return OptimizePublic.model_validate(data)

    # --------------------------------------------------------------- writes

    def _within_limit(self, kind: Kind, estimate: Estimate) -> None:
        if estimate.cost > self._max_request_cost:
            raise OverBudget(kind, estimate, self._max_request_cost)

    async def submit_sweep(
        self, req: SweepCreate, creator: str = "", *, resumed: bool = False
    ) -> tuple[str, str]:
        """``(id, how)``: how is ``hit`` (done before), ``coalesced`` or ``new``.

        ``creator``: the hashed key that asks. Past the per-request bound
        :class:`~api.budget.OverBudget`; a new run past the key's bound
        :class:`~api.budget.KeyBusy` (``resumed`` runs, from before a restart, are
        neither checked again)."""
        sweep_id, request = await asyncio.to_thread(
            lambda: (req.sweep_id(), req.model_dump(mode="json"))
        )
        estimate = sweep_estimate(request)
        if not resumed:
            self._jobs.check_duration(request["base"], "base.options")
            self._within_limit("sweep", estimate)
        how = await self._existing(sweep_id, creator)
        if how is not None:
            return sweep_id, how

        def prepare() -> tuple[list[tuple[int, float, CaseCreate]], list[str]]:
            cells = req.cells()
            return cells, [c.case_id() for _, _, c in cells]

        cells, ids = await asyncio.to_thread(prepare)
        return sweep_id, await self._launch(
            sweep_id,
            "sweep",
            request,
            ids,
            lambda run: self._run_sweep(run, req, cells, ids),
            creator,
            estimate.cost,
            resumed,
        )

    async def submit_optimize(
        self, req: OptimizeCreate, creator: str = "", *, resumed: bool = False
    ) -> tuple[str, str]:
        """As :meth:`submit_sweep`, for a duty-cycle optimisation."""
        optimize_id, request = await asyncio.to_thread(
            lambda: (req.optimize_id(), req.model_dump(mode="json"))
        )
        estimate = optimize_estimate(request)
        if not resumed:
            self._jobs.check_duration(request["base"], "base.options")
            self._within_limit("optimize", estimate)
        how = await self._existing(optimize_id, creator)
        if how is not None:
            return optimize_id, how
        return optimize_id, await self._launch(
            optimize_id,
            "optimize",
            request,
            [],
            lambda run: self._run_optimize(run, req),
            creator,
            estimate.cost,
            resumed,
        )

    async def _existing(self, sweep_id: str, creator: str | None = None) -> str | None:
        run = self._runs.get(sweep_id)
        if run is not None:
            if creator is not None:
                run.owners.add(creator)
            return "coalesced"
        row = await asyncio.to_thread(self._store.get_sweep, sweep_id)
        return "hit" if row is not None and _intact_done(row) else None

    async def _launch(
        self,
        sweep_id: str,
        kind: Kind,
        request: dict[str, Any],
        cell_ids: list[str],
        work: Callable[[_Run], Awaitable[dict[str, Any]]],
        creator: str = "",
        cost: float = 0.0,
        resumed: bool = False,
    ) -> str:
        async with self._lock:
            how = await self._existing(sweep_id, creator)
            if how is not None:
                return how
            if not resumed:
                self._jobs.check_budget(creator, cost)
            row = await asyncio.to_thread(
                self._store.put_sweep,
                sweep_id,
                kind,
                request,
                cell_ids,
                SOLVER_VERSION,
                self._jobs.instance,
                self._jobs.lease_s,
                creator,
            )
            if row is None:  # a live replica runs it: followed through the database
                return "coalesced"
            # a resumed run has no live poster: its creator (the stored column) may cancel
            run = _Run(sweep_id, kind, creator=creator, cost=cost)
            if not resumed:
                run.owners.add(creator)
            self._jobs.book(creator, f"sweep:{sweep_id}", cost)
            self._runs[sweep_id] = run
            run.task = asyncio.create_task(self._drive(run, work), name=f"{kind}-{sweep_id}")
            return "new"

    async def _drive(self, run: _Run, work: Callable[[_Run], Awaitable[dict[str, Any]]]) -> None:
        try:
            answer = await work(run)
            await asyncio.to_thread(self._store.finish_sweep, run.id, answer)
            run.status, run.progress = "done", 1.0
        except asyncio.CancelledError:
            raise  # a stop (handed back) or a cancel (:meth:`cancel` writes it)
        except Exception as exc:
            leaf = _leaf(exc)
            if isinstance(leaf, SweepFailed):
                error = str(leaf)
            else:
                log.error("%s %s failed", run.kind, run.id, exc_info=leaf)
                error = f"{type(leaf).__name__}: {leaf}"
            await asyncio.to_thread(self._store.fail_sweep, run.id, error)
            run.status = "failed"
        finally:
            run.stop.set()  # ends any search thread still waiting
            self._jobs.release(run.holder, run.cases)
            self._jobs.unbook(run.creator, f"sweep:{run.id}")
            if self._runs.get(run.id) is run:
                del self._runs[run.id]
            self._publish(run.id)

    # --------------------------------------------------------------- cancel

    async def cancel(self, sweep_id: str, kind: Kind, caller: Caller) -> bool:
        """A cancel of a sweep or optimisation by ``caller``; whether it was cancelled.

        Only its creator, a key that posted it while it runs, or an admin key may
        (else :class:`~api.jobs.NotOwner`); a key's cancel while another key that posted
        it still runs it only withdraws that key (``False``). Cancelled: the run is
        stopped, its unfinished cases are cancelled unless another key or sweep still
        wants them (finished ones stay cached), and its status is ``cancelled``."""
        row = await asyncio.to_thread(self._store.get_sweep, sweep_id)
        if row is None or row.kind != kind:
            raise SweepNotFound(sweep_id)
        run = self._runs.get(sweep_id)
        owners = run.owners if run is not None else set()
        what = f"{'sweep' if kind == 'sweep' else 'optimisation'} {sweep_id}"
        if not caller.owns(row.creator, owners):
            raise NotOwner(what)
        if row.status in ("done", "failed"):
            raise SweepFinished(kind, row.status)
        if run is not None:
            if caller.admin:
                owners.clear()
            else:
                owners.discard(caller.key_id)
            if owners:
                return False
            await self._stop_run(run)
        if row.status != "cancelled":
            await asyncio.to_thread(self._store.cancel_sweep, sweep_id)
        self._publish(sweep_id)
        return True

    async def _stop_run(self, run: _Run) -> None:
        """Stop a live run and cancel the cases it alone wanted."""
        run.cancelled = True
        run.stop.set()
        if run.task is not None:
            run.task.cancel()
            await asyncio.gather(run.task, return_exceptions=True)
        row = await asyncio.to_thread(self._store.get_sweep, run.id)
        cells = row.cell_ids if row is not None else []
        n = await self._jobs.cancel_unwanted([*cells, *run.cases])
        await asyncio.to_thread(self._store.cancel_sweep, run.id)
        run.status = "cancelled"
        log.info("%s %s cancelled (%d unfinished cases cancelled with it)", run.kind, run.id, n)

    # ---------------------------------------------------------------- cases

    async def _solve(
        self,
        case: CaseCreate,
        report: Report | None = None,
        case_id: str | None = None,
        run: _Run | None = None,
    ) -> CaseRecord:
        """Submit a case through the JobManager (cached, coalesced) and await its end;
        ``run`` holds a claim on it meanwhile. A case cancelled under a live run (by an
        admin key, or through another replica) is submitted again, at most
        ``MAX_CELL_RESUBMITS`` times: a cancel by another owner never fails the run."""
        resubmits = 0
        while True:
            record = await self._follow(case, report, case_id, run)
            if (
                record.job.status != "cancelled"
                or run is None
                or run.stop.is_set()
                or resubmits >= MAX_CELL_RESUBMITS
            ):
                return record
            resubmits += 1
            log.warning("%s %s: case %s was cancelled under it; submitting it again",
                        run.kind, run.id, record.job.id)  # fmt: skip
            case_id = None

    async def _follow(
        self,
        case: CaseCreate,
        report: Report | None,
        case_id: str | None,
        run: _Run | None,
    ) -> CaseRecord:
        """One submission of a case and its end.

        With its ``case_id`` known and the case in flight in this process (a sweep's
        cell just queued by ``submit_many``), nothing is hashed or read until it
        changes: a 400-cell sweep costs no burst of 400 hashes and store reads."""
        wake = asyncio.Event()
        if case_id is not None and self._jobs.in_flight(case_id):
            job_id = case_id
            if run is not None:
                run.cases.add(job_id)
                self._jobs.hold(job_id, run.holder)
            unsubscribe = self._jobs.subscribe(job_id, lambda _: wake.set())
            if not self._jobs.in_flight(job_id):
                wake.set()  # finished in between: read it at once
        else:
            creator, holder = (run.creator, run.holder) if run is not None else ("", "")
            while True:
                try:
                    # shielded: a sweep failing elsewhere must not cut a submission in half
                    submission = await asyncio.shield(
                        self._jobs.submit(case, creator, holder=holder)
                    )
                    break
                except QueueFull:
                    await asyncio.sleep(QUEUE_RETRY_S)
            record = submission.record
            if run is not None:
                run.cases.add(record.job.id)
            if record.job.status in TERMINAL:
                if report is not None:
                    report(record)
                return record
            job_id = record.job.id
            unsubscribe = self._jobs.subscribe(job_id, lambda _: wake.set())
            wake.set()
        try:
            while True:
                try:
                    await asyncio.wait_for(wake.wait(), RECHECK_S)
                except TimeoutError:
                    pass
                wake.clear()
                record = await self._jobs.get(job_id)
                if report is not None:
                    report(record)
                if record.job.status in TERMINAL:
                    return record
        finally:
            unsubscribe()

    async def _solve_done(
        self,
        case: CaseCreate,
        what: str,
        report: Report | None = None,
        case_id: str | None = None,
        run: _Run | None = None,
    ) -> CaseRecord:
        record = await self._solve(case, report, case_id, run)
        if record.job.status != "done" or record.summary is None:
            raise SweepFailed(
                f"{what} (case {record.job.id}) {record.job.status}: "
                f"{record.job.error or 'no result'}"
            )
        return record

    async def _search(
        self,
        run: _Run,
        f: Callable[[float], Coroutine[Any, Any, float]],
        xs: Sequence[float],
        ys: Sequence[float],
        xatol: float,
        max_evaluations: int,
    ) -> Refinement:
        """:func:`refine` in a search thread; each ``f(x)`` runs on the event loop."""
        loop = asyncio.get_running_loop()

        def blocking(x: float) -> float:
            fut: concurrent.futures.Future[float] = asyncio.run_coroutine_threadsafe(f(x), loop)
            while True:
                try:
                    return float(fut.result(timeout=POLL_S))
                except TimeoutError:
                    if run.stop.is_set():
                        fut.cancel()
                        raise _Stopped from None

        search = functools.partial(
            refine, blocking, xs, ys, xatol=xatol, max_evaluations=max_evaluations
        )
        return await loop.run_in_executor(self._search_pool, search)

    # --------------------------------------------------------------- sweeps

    async def _run_sweep(
        self,
        run: _Run,
        req: SweepCreate,
        cells: list[tuple[int, float, CaseCreate]],
        ids: list[str],
    ) -> dict[str, Any]:
        expanded = req.points()
        points = [p.model_dump(mode="json") for p, _ in expanded]
        refining = req.objective is not None and len(req.crank_offsets_mm) > 1
        units = len(set(ids)) + (len(points) if refining else 0)
        cell_progress = dict.fromkeys(ids, 0.0)
        refined = 0

        def progress() -> float:
            return (sum(cell_progress.values()) + refined) / units

        def on_cell(record: CaseRecord) -> None:
            status = record.job.status
            value = {"done": 1.0, "running": record.job.progress}.get(status, 0.0)
            cell_progress[record.job.id] = value
            self._advance(run, progress(), status in ("running", "done"))

        def what(j: int, x: float) -> str:
            return f"cell {points[j]['speed_rpm']:g} rpm {point_label(points[j])} at {x:g} mm"

        records: dict[str, CaseRecord] = {}

        async def solve_cell(j: int, x: float, case: CaseCreate, case_id: str) -> None:
            records[case_id] = await self._solve_done(case, what(j, x), on_cell, case_id, run)

        # the grid in one batch (on Dask one Client.map, results as they finish); the
        # cells below then find their case in flight, or cached
        await self._jobs.submit_many([case for _, _, case in cells], run.creator, run.holder)
        async with asyncio.TaskGroup() as tg:
            seen: set[str] = set()
            for (j, x, case), case_id in zip(cells, ids, strict=True):
                if case_id not in seen:
                    seen.add(case_id)
                    tg.create_task(solve_cell(j, x, case, case_id))
        if req.objective is None:
            return {"optimum": None}
        objective = req.objective
        grid = cells_of(req.model_dump(mode="json"), ids)

        async def optimum(j: int) -> dict[str, Any]:
            nonlocal refined
            mine = [c for c in grid if c.point == j]
            xs = [c.crank_offset_mm for c in mine]
            ys = [objective_loss(summary_of(records[c.case_id]), objective) for c in mine]
            case_of = {c.crank_offset_mm: c.case_id for c in mine}
            point, grade = expanded[j]

            async def f(x: float) -> float:
                case = await asyncio.to_thread(req.base.case, point, x, None, req.compare_at, grade)
                try:
                    record = await self._solve_done(case, what(j, x), run=run)
                except SweepFailed as exc:
                    raise EvaluationFailed(str(exc)) from None
                case_of[x] = record.job.id
                return objective_loss(summary_of(record), objective)

            if not refining:  # one offset: nothing to search
                return optimum_entry(
                    mine, ys, Refinement(xs[0], ys[0], None, (), True), case_of, objective
                )
            ref = await self._search(run, f, xs, ys, req.xatol_mm, req.max_evaluations)
            refined += 1
            self._advance(run, progress(), True)
            return optimum_entry(mine, ys, ref, case_of, objective)

        async with asyncio.TaskGroup() as tg:
            tasks = [tg.create_task(optimum(j)) for j in range(len(points))]
        return {"optimum": [t.result() for t in tasks]}

    # ------------------------------------------------------------- optimize

    async def _run_optimize(self, run: _Run, req: OptimizeCreate) -> dict[str, Any]:
        points = req.operating_points
        dumps = [p.model_dump(mode="json", exclude={"weight"}) for p in points]
        lo, hi = req.bounds_mm
        grid = sorted({snap(float(x), lo, hi) for x in np.linspace(lo, hi, req.grid_points)})
        fuel = req.weights == "fuel"
        units = len(points) * (len(grid) + req.max_evaluations + (1 if fuel else 0))
        finished = 0

        def count(record: CaseRecord) -> None:
            nonlocal finished
            if record.job.status in TERMINAL:
                finished += 1
            self._advance(run, min(finished / units, 0.99), record.job.status != "queued")

        def what(j: int, x: float) -> str:
            return f"point {dumps[j]['speed_rpm']:g} rpm {point_label(dumps[j])} at {x:g} mm"

        async def solve_points(x: float, components: list[str] | None = None) -> list[CaseRecord]:
            cases = [
                await asyncio.to_thread(req.base.case, p, x, components, req.compare_at)
                for p in points
            ]
            async with asyncio.TaskGroup() as tg:
                tasks = [
                    tg.create_task(self._solve_done(c, what(j, x), count, run=run))
                    for j, c in enumerate(cases)
                ]
            return [t.result() for t in tasks]

        fuel_q: list[float | None] = [None] * len(points)
        imep: list[float | None] = [None] * len(points)
        if fuel:
            for j, record in enumerate(await solve_points(req.reference_offset_mm, [])):
                pressure = summary_of(record).pressure
                fuel_q[j], imep[j] = pressure.fuel_energy_J, pressure.imep_bar
        try:
            shares, basis = duty_shares(
                [p.weight for p in points],
                [p.speed_rpm for p in points],
                fuel_q,
                imep,
                req.weights,
            )
        except ValueError as exc:
            raise SweepFailed(str(exc)) from None
        objective = req.objective
        evaluated: dict[float, list[CaseRecord]] = {}

        async def weighted(x: float, searching: bool = False) -> float:
            try:
                records = await solve_points(x)
            except BaseExceptionGroup as group:
                failed = _leaf(group)
                if searching and isinstance(failed, SweepFailed):
                    raise EvaluationFailed(str(failed)) from None
                raise
            evaluated[x] = records
            losses = [objective_loss(summary_of(r), objective) for r in records]
            return float(sum(s * loss for s, loss in zip(shares, losses, strict=True)))

        async with asyncio.TaskGroup() as tg:
            tasks = [tg.create_task(weighted(x)) for x in grid]
        ys = [t.result() for t in tasks]
        ref = await self._search(
            run,
            functools.partial(weighted, searching=True),
            grid,
            ys,
            req.xatol_mm,
            req.max_evaluations,
        )
        at_best = evaluated[ref.x]
        per_point = [
            {
                "speed_rpm": p.speed_rpm,
                "load": dumps[j]["load"],
                "load_label": point_label(dumps[j]),
                "weight": p.weight,
                "share": shares[j],
                "loss_W": objective_loss(summary_of(at_best[j]), objective),
                "power_loss_W": summary_of(at_best[j]).power_loss_W.figures(),
                "case_id": at_best[j].job.id,
            }
            for j, p in enumerate(points)
        ]
        evaluations = [
            {
                "crank_offset_mm": x,
                "loss_W": float(
                    sum(
                        s * objective_loss(summary_of(r), objective)
                        for s, r in zip(shares, records, strict=True)
                    )
                ),
                "per_point_loss_W": [objective_loss(summary_of(r), objective) for r in records],
            }
            for x, records in sorted(evaluated.items())
        ]
        return {
            "optimum_mm": ref.x,
            "loss_W": ref.y,
            "share_basis": basis,
            "converged": ref.converged,
            "search_error": ref.failure,
            "bracket_mm": list(ref.bracket) if ref.bracket else None,
            "per_point": per_point,
            "evaluations": evaluations,
        }


def _estimated(estimate: Estimate) -> dict[str, Any]:
    return {"estimated_solves": estimate.solves, "estimated_cost": round(estimate.cost, 1)}


def _intact_done(row: Sweep) -> bool:
    """Done, with its answer read back intact (``Store.get_sweep`` drops a damaged one)."""
    return row.status == "done" and row.optimum is not None
