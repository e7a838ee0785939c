"""The ``JobManager``: every case of this API process, from its request to its stored result.

Lifecycle of a case id (the hash of its resolved request)::

    POST -> JobManager.submit
            done and intact in the DB ........ cache hit
            in flight in this process ........ the same job (coalesced)
            otherwise (new, failed, cancelled,  insert/reset the Job row as queued
            corrupt) ......................... under a new attempt token, submit
    worker  -> "started", progress ........... events queue -> drainer thread -> DB
    future  -> result ........................ _watch task -> DB (result + done, one tx)
            -> SolveError / crash / timeout .. _watch task -> DB (failed, error text)
    DELETE  -> by an owner: its claim withdrawn; cancelled once no other owner wants
               it (a key that posted it, a sweep following it); a late result is
               discarded (its attempt is no longer active)
    every stored change above ............. subscribers called (SSE, sweeps)

The API process is the only writer: workers are pure functions (:mod:`api.jobs.worker`)
whose results come back through their futures and whose events come back through a
``multiprocessing`` Manager queue. The executor sits behind :class:`Executor`, so a
Dask cluster can replace :class:`LocalExecutor` without touching the routes.
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import logging
import math
import time
import uuid
from collections import OrderedDict
from collections.abc import Awaitable, Callable, Iterable, Mapping
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from datetime import UTC, datetime
from typing import Any

from api.budget import KeyBusy, case_units, check_duration
from api.jobs.executor import Executor, T
from api.jobs.worker import SolveError, SolveOutput, WorkerEvent
from api.schemas.case import CaseCreate
from api.security import ANONYMOUS, Caller
from db.models import ACTIVE, Job
from db.store import CaseRecord, Store
from solver import SOLVER_VERSION

log = logging.getLogger("desaxe.jobs")


class QueueFull(Exception):
    """More cases queued or running than ``DESAXE_MAX_QUEUE``."""


class CaseNotFound(Exception):
    pass


class CaseNotDone(Exception):
    def __init__(self, status: str, detail: str = "") -> None:
        self.status = status
        super().__init__(detail or f"the case is {status}, not done")


class CaseFinished(Exception):
    def __init__(self, status: str) -> None:
        self.status = status
        super().__init__(f"the case is already {status}")


class NotOwner(Exception):
    """A cancel by a key that did not create the case, sweep or optimisation (403)."""

    def __init__(self, what: str) -> None:
        super().__init__(
            f"{what} was created by another API key; only the key that created it (for a "
            "case: any key that posted it while it runs), or an admin key (API_ADMIN_KEYS), "
            "may cancel it"
        )


@dataclass(frozen=True)
class Submission:
    record: CaseRecord
    hit: bool = False
    coalesced: bool = False


@dataclass(eq=False)
class _InFlight:
    job_id: str
    attempt: str
    request: dict[str, Any]
    cfuture: concurrent.futures.Future[SolveOutput]
    future: asyncio.Future[SolveOutput]
    started: asyncio.Event = field(default_factory=asyncio.Event)
    finished: asyncio.Event = field(default_factory=asyncio.Event)
    cancelled: bool = False
    task: asyncio.Task[None] | None = None
    booking: tuple[str, str] | None = None
    """``(key, item)`` of the solve units booked for it (``JobManager.book``)."""
    resubmits: int = 0
    creator: str = ""
    owners: set[str] = field(default_factory=set)
    """Who still wants it: the key ids that posted it while it runs, and a token per
    sweep or optimisation following it. A cancel by one of them withdraws that claim;
    the solve is cancelled once none is left."""


@dataclass(frozen=True)
class _Done:
    output: SolveOutput


@dataclass(frozen=True)
class _Failed:
    error: str


PROGRESS_INTERVAL_S = 0.2
"""Progress is written at most this often per job."""
MAX_RESUBMITS = 1
"""Times a case that was waiting in the local pool, never started, is handed to the
rebuilt pool after another case's process died and broke the pool under it."""
LEASE_S = 30.0
"""A replica renews its jobs' leases every third of this; a job whose lease has run out
belongs to a dead replica and is taken over (``Store.claim_orphans``)."""
MAX_RECLAIMS = 2
"""Take-overs of one job before it is failed: it may be what kills its owners."""
DONE_MEMO = 4096
"""Finished cases whose records a manager keeps in memory for GET (a few kB each)."""
HEALTH_PROBE_S = 5.0
"""A store that takes no write within this is reported degraded by /health."""
FOLLOW_POLL_S = 0.25
"""How often a replica reads a job that another replica is solving, while waiting."""


class JobManager:
    """Owns the in-flight jobs of this API process; the only writer of the job store."""

    def __init__(
        self,
        store: Store,
        executor: Executor,
        *,
        timeout_s: float,
        max_queue: int,
        lease_s: float = LEASE_S,
        max_key_cost: float = math.inf,
    ) -> None:
        self._store = store
        self.instance = uuid.uuid4().hex
        """This process's owner id on the jobs it submits."""
        self._lease_s = lease_s
        self._keeper: asyncio.Task[None] | None = None
        self._lease_rounds: list[Callable[[], Awaitable[None]]] = []
        self._executor = executor
        self._timeout_s = timeout_s
        self._hard_timeout_s = timeout_s + max(1.0, 0.1 * timeout_s)
        self._max_queue = max_queue
        self._lock = asyncio.Lock()
        self._inflight: dict[str, _InFlight] = {}
        self._last_progress: dict[tuple[str, str], float] = {}
        self._loop: asyncio.AbstractEventLoop | None = None
        self._subscribers: dict[str, set[Callable[[str], None]]] = {}
        self._done: OrderedDict[str, CaseRecord] = OrderedDict()
        self._max_key_cost = max_key_cost
        self._booked: dict[str, dict[str, float]] = {}
        """Solve units booked per key id: ``case:<id>:<attempt>`` for a case it posted,
        ``sweep:<id>`` for a sweep or optimisation it runs (by what is left of it)."""
        self.solves = 0
        """Solves submitted to the executor since start (coalesced requests count once)."""

    @property
    def workers(self) -> int:
        return self._executor.workers

    @property
    def ready(self) -> bool:
        """The executor can take solves at once (an executor without the notion: yes)."""
        return bool(getattr(self._executor, "ready", True))

    @property
    def queued(self) -> int:
        return sum(not e.started.is_set() for e in self._inflight.values())

    @property
    def lease_s(self) -> float:
        """Seconds an owner's lease runs without renewal (jobs and sweeps alike)."""
        return self._lease_s

    @property
    def running(self) -> int:
        return sum(e.started.is_set() for e in self._inflight.values())

    def in_flight(self, job_id: str) -> bool:
        """Whether this process has the job queued or running."""
        return job_id in self._inflight

    # -------------------------------------------------------------- budgets

    def book(self, key: str, item: str, cost: float) -> None:
        """Book ``cost`` solve units of ``item`` on ``key`` (replacing its booking)."""
        self._booked.setdefault(key, {})[item] = cost

    def unbook(self, key: str, item: str) -> None:
        items = self._booked.get(key)
        if items is not None:
            items.pop(item, None)
            if not items:
                del self._booked[key]

    def booked(self, key: str) -> float:
        """Solve units ``key`` has queued or running in this process."""
        return math.fsum(self._booked.get(key, {}).values())

    def check_duration(self, case: Mapping[str, Any], where: str = "options") -> None:
        """:class:`~api.budget.TooLong` if one such case would outlast the solve timeout."""
        check_duration(case, self._timeout_s, where)

    def check_budget(self, key: str, cost: float) -> None:
        """:class:`KeyBusy` if ``cost`` more would take ``key`` past its bound; a key
        with nothing booked may always book one request (it was bounded on its own)."""
        booked = self.booked(key)
        if booked > 0 and booked + cost > self._max_key_cost:
            raise KeyBusy(booked, cost, self._max_key_cost, anonymous=key == "")

    # -------------------------------------------------------------- claims

    def hold(self, job_id: str, holder: str) -> bool:
        """Add ``holder``'s claim to a case in flight here; whether it is in flight."""
        entry = self._inflight.get(job_id)
        if entry is None:
            return False
        entry.owners.add(holder)
        return True

    def release(self, holder: str, job_ids: Iterable[str]) -> None:
        """Withdraw ``holder``'s claim from these cases (those still in flight here)."""
        for job_id in job_ids:
            entry = self._inflight.get(job_id)
            if entry is not None:
                entry.owners.discard(holder)

    async def health(self) -> list[str]:
        """What is wrong, in words (empty: nothing): the pool and its event channel
        (the executor's own check), the lease keeper, and a write probe of the store."""
        reasons: list[str] = []
        check = getattr(self._executor, "health", None)
        if check is not None:
            try:
                reasons.extend(await asyncio.to_thread(check))
            except Exception as exc:
                reasons.append(f"the executor could not be checked ({type(exc).__name__}: {exc})")
        if self._keeper is not None and self._keeper.done():
            reasons.append("the lease keeper stopped: jobs of dead replicas are not taken over")
        try:
            problem = await asyncio.wait_for(
                asyncio.to_thread(self._store.probe_write), HEALTH_PROBE_S
            )
        except TimeoutError:
            problem = f"the store did not take a write within {HEALTH_PROBE_S:g} s"
        if problem:
            reasons.append(problem)
        return reasons

    async def start(self) -> None:
        self._loop = asyncio.get_running_loop()
        await asyncio.to_thread(self._executor.start, self._on_event)
        # jobs a crash or a stop left unfinished are solved again (bounded): on SQLite
        # this process is the only one, so every unfinished job is an orphan now
        await self._adopt_orphans(any_lease=self._store.single_process)
        self._keeper = asyncio.create_task(self._keep_leases(), name="desaxe-leases")

    async def stop(self) -> None:
        if self._keeper is not None:
            self._keeper.cancel()
            await asyncio.gather(self._keeper, return_exceptions=True)
        entries = list(self._inflight.values())
        for e in entries:
            if e.task is not None:
                e.task.cancel()
        await asyncio.gather(*(e.task for e in entries if e.task), return_exceptions=True)
        # unfinished jobs go back to the queue, for the next start or another replica
        try:
            n = await asyncio.to_thread(self._store.release, self.instance)
        except Exception as exc:  # a read-only or lost store: the leases run out instead
            log.error("could not hand the unfinished cases back (%s); they are taken over "
                      "when their leases run out", exc)  # fmt: skip
            n = 0
        if n:
            log.info("%d unfinished cases handed back to the queue", n)
        self._inflight.clear()
        await asyncio.to_thread(self._executor.shutdown)

    # -------------------------------------------------------------- ownership

    async def _adopt_orphans(self, *, any_lease: bool) -> int:
        """Take over and submit the jobs whose owner is gone; returns how many."""
        adopted = 0
        async with self._lock:
            room = self._max_queue - len(self._inflight)
            if room <= 0:
                return 0
            jobs, failed = await asyncio.to_thread(
                self._store.claim_orphans,
                self.instance,
                self._lease_s,
                room,
                MAX_RECLAIMS,
                any_lease=any_lease,
            )
            if failed:
                log.warning("%d cases interrupted too often were failed", failed)
            for job in jobs:
                await self._launch(job.id, job.attempt, job.request, job)
                adopted += 1
        if adopted:
            log.warning("%d unfinished cases of an earlier or dead process queued again", adopted)
        return adopted

    def on_lease_round(self, round_: Callable[[], Awaitable[None]]) -> Callable[[], None]:
        """Run ``round_`` in every round of the lease keeper (each ``lease_s / 3``), after
        the jobs' own: the sweeps keep their leases so. Returns the call that stops it."""
        self._lease_rounds.append(round_)
        return lambda: self._lease_rounds.remove(round_)

    async def _keep_job_leases(self) -> None:
        await asyncio.to_thread(self._store.renew_leases, self.instance, self._lease_s)
        await self._adopt_orphans(any_lease=False)

    async def _keep_leases(self) -> None:
        """Renew this process's leases; take over the jobs (and, through
        :meth:`on_lease_round`, the sweeps) of replicas that died."""
        while True:
            await asyncio.sleep(self._lease_s / 3)
            for round_ in (self._keep_job_leases, *self._lease_rounds):
                try:
                    await round_()
                except asyncio.CancelledError:
                    raise
                except Exception:  # the database away for a moment: try again next round
                    log.exception("could not renew the leases (%s)", round_.__qualname__)

    # ---------------------------------------------------------------- reads

    async def get(self, job_id: str) -> CaseRecord:
        """The case as stored. A finished one is answered from memory: a done case's
        record never changes unless it is solved again, which drops it from here."""
        done = self._done.get(job_id)
        if done is not None:
            self._done.move_to_end(job_id)
            return done
        record = await asyncio.to_thread(self._store.get_case, job_id)
        if record is None:
            raise CaseNotFound(job_id)
        if record.corrupt:
            return await self._resolve_damaged(record)
        if record.job.status == "done" and record.summary is not None:
            self._done[job_id] = record
            if len(self._done) > DONE_MEMO:
                self._done.popitem(last=False)
        return record

    async def _resolve_damaged(self, record: CaseRecord) -> CaseRecord:
        """A done case whose stored summary is damaged (logged by the store): never
        served; queued again (once, whoever asks first) and answered as it stands."""
        job_id = record.job.id
        async with self._lock:
            if job_id not in self._inflight:
                log.warning("case %s: its stored result is damaged; solving it again", job_id)
                return await self._enqueue(job_id, record.job.request, record.job.creator)
        fresh = await asyncio.to_thread(self._store.get_case, job_id)
        return fresh if fresh is not None and not fresh.corrupt else CaseRecord(record.job, None)

    async def wait(self, job_id: str, timeout_s: float) -> CaseRecord:
        """The case once finished, or as it stands after ``timeout_s``."""
        entry = self._inflight.get(job_id)
        if entry is not None and timeout_s > 0:
            try:
                await asyncio.wait_for(entry.finished.wait(), timeout_s)
            except TimeoutError:
                pass
            return await self.get(job_id)
        # in flight on another replica (or nowhere yet): follow it in the store
        loop = asyncio.get_running_loop()
        deadline = loop.time() + timeout_s
        while True:
            record = await self.get(job_id)
            if record.job.status not in ACTIVE or loop.time() >= deadline:
                return record
            entry = self._inflight.get(job_id)
            if entry is not None:  # taken over by this process meanwhile
                return await self.wait(job_id, max(0.0, deadline - loop.time()))
            await asyncio.sleep(min(FOLLOW_POLL_S, max(0.0, deadline - loop.time())))

    async def series(self, job_id: str) -> bytes:
        """The stored series as JSON text; a corrupt blob is a miss and is solved again."""
        record = await self.get(job_id)
        if record.job.status != "done":
            raise CaseNotDone(record.job.status)
        text = await asyncio.to_thread(self._store.get_series, job_id)
        if text is not None:
            return text
        async with self._lock:
            if job_id not in self._inflight:
                await self._enqueue(job_id, record.job.request)
        raise CaseNotDone("queued", "the stored result failed its checksum; solving it again")

    async def call(self, fn: Callable[..., T], *args: Any) -> T:
        """``fn(*args)`` in a worker process: CPU work (plots) kept off the event loop."""
        return await asyncio.wrap_future(self._executor.run_task(fn, *args))

    # --------------------------------------------------------------- writes

    async def submit(
        self, case: CaseCreate, creator: str = "", *, holder: str | None = None
    ) -> Submission:
        """A cache hit, the job already in flight, or a new (or re-queued) job;
        ``creator``: the hashed API key that asks (``api.security.key_id``), who then
        holds a claim on it. A sweep passes its own ``holder`` token instead, and its
        cases are not booked on the key one by one (the sweep is, as a whole).

        A new case is booked on ``creator``'s budget: :class:`KeyBusy` past it; one
        estimated to outlast the solve timeout is refused, :class:`~api.budget.TooLong`."""
        # hashing a 20000-point trace takes a few ms: not on the event loop
        job_id, request = await asyncio.to_thread(
            lambda: (case.case_id(), case.model_dump(mode="json"))
        )
        claim = creator if holder is None else holder
        if job_id not in self._inflight:  # cache hits need no lock
            hit = await self._cached(job_id)
            if hit is not None:
                return Submission(hit, hit=True)
        async with self._lock:
            if job_id in self._inflight:
                self._inflight[job_id].owners.add(claim)
                return Submission(await self.get(job_id), coalesced=True)
            hit = await self._cached(job_id)
            if hit is not None:
                return Submission(hit, hit=True)
            cost = case_units(request) if holder is None else 0.0
            if holder is None:  # a sweep's or an optimisation's run was checked as a whole
                check_duration(request, self._timeout_s)
                self.check_budget(creator, cost)
            record = await self._enqueue(job_id, request, creator)
            entry = self._inflight.get(job_id)
            if entry is not None and entry.attempt == record.job.attempt:
                entry.owners.add(claim)
                if cost:
                    item = f"case:{job_id}:{entry.attempt}"
                    self.book(creator, item, cost)
                    entry.booking = (creator, item)
            return Submission(record)

    async def _cached(self, job_id: str) -> CaseRecord | None:
        record = await asyncio.to_thread(self._store.get_case, job_id)
        if record is None or record.job.status != "done" or record.summary is None:
            return None  # a damaged summary (record.corrupt) is a miss: solved again
        intact = await asyncio.to_thread(self._store.result_intact, job_id)
        return record if intact else None

    async def _enqueue(self, job_id: str, request: dict[str, Any], creator: str = "") -> CaseRecord:
        """Queue a job and hand it to the executor; the caller holds the lock.

        A job another live replica has in flight is left to it: the record is returned
        as it stands, and ``wait`` follows it in the store."""
        if len(self._inflight) >= self._max_queue:
            raise QueueFull(f"{len(self._inflight)} cases are queued or running")
        queued = await self._queue_row(job_id, request, creator)
        if queued is None:
            return await self.get(job_id)
        attempt, job = queued
        return await self._launch(job_id, attempt, request, job)

    async def _queue_row(
        self, job_id: str, request: dict[str, Any], creator: str = ""
    ) -> tuple[str, Job] | None:
        """The job's row queued under a new attempt owned by this process; ``None`` if
        another live replica holds it."""
        self._done.pop(job_id, None)
        attempt = uuid.uuid4().hex
        job = await asyncio.to_thread(
            self._store.queue_job,
            job_id,
            request,
            SOLVER_VERSION,
            attempt,
            self.instance,
            self._lease_s,
            creator,
        )
        return None if job is None else (attempt, job)

    async def _launch(
        self, job_id: str, attempt: str, request: dict[str, Any], job: Job | None = None
    ) -> CaseRecord:
        """Hand a queued job to the executor and watch it; the caller holds the lock."""
        try:
            cfuture = self._executor.submit(job_id, attempt, request)
        except Exception as exc:
            await self._not_started(job_id, attempt, exc)
            return await self.get(job_id)
        self._track(job_id, attempt, request, cfuture, job.creator if job is not None else "")
        return CaseRecord(job, None) if job is not None else await self.get(job_id)

    async def _not_started(self, job_id: str, attempt: str, exc: Exception) -> None:
        log.error("could not submit case %s: %s", job_id, exc)
        await asyncio.to_thread(
            self._store.fail_job, job_id, attempt, f"could not start the solve: {exc}"
        )
        self._publish(job_id)

    def _track(
        self,
        job_id: str,
        attempt: str,
        request: dict[str, Any],
        cfuture: concurrent.futures.Future[SolveOutput],
        creator: str = "",
    ) -> None:
        self._done.pop(job_id, None)  # solved again: the remembered result is stale
        self.solves += 1
        future = asyncio.wrap_future(cfuture)
        future.add_done_callback(_retrieve)
        entry = _InFlight(job_id, attempt, request, cfuture, future, creator=creator)
        self._inflight[job_id] = entry
        entry.task = asyncio.create_task(self._watch(entry), name=f"watch-{job_id}")
        self._publish(job_id)

    async def submit_many(
        self, cases: list[CaseCreate], creator: str = "", holder: str = ""
    ) -> int:
        """Queue many cases at once and hand them to the executor in one batch (on Dask
        one ``Client.map``), e.g. a sweep's cells. Cases cached or in flight are left as
        they are, and so are the ones past the queue's room (a later ``submit`` queues
        them); returns how many were queued here.

        The lock is held for one batched write of the rows, never across a store round
        trip per cell: which cells are cached is read before, in one query, so a single
        case posted meanwhile waits for that one write at most. ``holder`` (a sweep's
        token) claims every case queued here, and every one already in flight."""
        prepared = await asyncio.to_thread(
            lambda: list({c.case_id(): c.model_dump(mode="json") for c in cases}.items())
        )
        ids = [job_id for job_id, _ in prepared if job_id not in self._inflight]
        records = await asyncio.to_thread(self._store.get_cases, ids)
        candidates = [
            (job_id, request)
            for job_id, request in prepared
            if job_id not in self._inflight and not _done(records.get(job_id))
        ]
        if holder:
            for job_id, _ in prepared:
                self.hold(job_id, holder)
        if not candidates:
            return 0
        async with self._lock:
            if holder:  # in flight since the read above
                for job_id, _ in candidates:
                    self.hold(job_id, holder)
            room = self._max_queue - len(self._inflight)
            items = [
                (job_id, request, uuid.uuid4().hex, creator)
                for job_id, request in candidates
                if job_id not in self._inflight
            ][: max(room, 0)]
            if not items:
                return 0
            for job_id, *_ in items:
                self._done.pop(job_id, None)
            queued = await asyncio.to_thread(
                self._store.queue_jobs, items, SOLVER_VERSION, self.instance, self._lease_s
            )
            fresh = [
                (job_id, attempt, request)
                for job_id, request, attempt, _ in items
                if job_id in queued  # else another live replica holds it
            ]
            if not fresh:
                return 0
            try:
                futures = self._executor.submit_many(fresh)
            except Exception as exc:
                for job_id, attempt, _ in fresh:
                    await self._not_started(job_id, attempt, exc)
                return 0
            for (job_id, attempt, request), cfuture in zip(fresh, futures, strict=True):
                self._track(job_id, attempt, request, cfuture, creator)
                if holder:
                    self._inflight[job_id].owners.add(holder)
            return len(fresh)

    async def cancel(self, job_id: str, caller: Caller = ANONYMOUS) -> tuple[CaseRecord, bool]:
        """A cancel of a queued or running case by ``caller``; ``(record, cancelled)``.

        Only an owner may: a key that posted it while it runs, the key that created it
        (``creator``), or an admin key; else :class:`NotOwner`. An owner's cancel
        withdraws its claim, and the solve is cancelled only when no other claim is
        left (another key that posted it, a sweep following it): ``cancelled`` is
        ``False`` then, and the case runs on for them. An admin's cancel is final (a
        sweep that needs the case submits it again). A result that comes after a
        cancel is discarded."""
        async with self._lock:
            record = await self.get(job_id)
            if record.job.status in ("done", "failed"):
                raise CaseFinished(record.job.status)
            entry = self._inflight.get(job_id)
            owners = entry.owners if entry is not None else set()
            if not caller.owns(record.job.creator, owners):
                raise NotOwner(f"case {job_id}")
            if entry is not None:
                if caller.admin:
                    owners.clear()
                else:
                    owners.discard(caller.key_id)
                if owners:
                    return record, False
            await self._cancel_now(job_id)
            return await self.get(job_id), True

    async def cancel_unwanted(self, job_ids: Iterable[str]) -> int:
        """Cancel the cases in flight here that no one holds a claim on any more (a
        cancelled sweep's unfinished cells); returns how many."""
        n = 0
        async with self._lock:
            for job_id in dict.fromkeys(job_ids):
                entry = self._inflight.get(job_id)
                if entry is not None and not entry.owners:
                    await self._cancel_now(job_id)
                    n += 1
        return n

    async def _cancel_now(self, job_id: str) -> None:
        """Cancel the job in the store and drop it from flight; the caller holds the lock."""
        entry = self._inflight.pop(job_id, None)
        if entry is not None:
            entry.cancelled = True
            entry.cfuture.cancel()  # succeeds only while it waits in the pool's queue
            entry.finished.set()
            self._unbook(entry)
        await asyncio.to_thread(self._store.cancel_job, job_id)
        self._publish(job_id)

    def _unbook(self, entry: _InFlight) -> None:
        if entry.booking is not None:
            self.unbook(*entry.booking)
            entry.booking = None

    # ----------------------------------------------------------- completion

    async def _watch(self, e: _InFlight) -> None:
        try:
            outcome = await self._outcome(e)
            if isinstance(outcome, _Done):
                summary, series = outcome.output
                try:
                    stored = await asyncio.to_thread(
                        self._store.finish_job, e.job_id, e.attempt, summary, series
                    )
                    if not stored and not e.cancelled:
                        log.warning(
                            "the result of case %s (attempt %s) was discarded: the job is no "
                            "longer this attempt's (queued again, or taken over by another "
                            "process) or no longer active",
                            e.job_id,
                            e.attempt,
                        )
                except ValueError as exc:
                    await asyncio.to_thread(
                        self._store.fail_job,
                        e.job_id,
                        e.attempt,
                        f"the solver returned a non-finite number ({exc}); result refused",
                    )
            elif isinstance(outcome, _Failed):
                await asyncio.to_thread(self._store.fail_job, e.job_id, e.attempt, outcome.error)
        except asyncio.CancelledError:
            raise
        except Exception:
            log.exception("could not record the outcome of case %s", e.job_id)
        finally:
            self._last_progress.pop((e.job_id, e.attempt), None)
            self._unbook(e)
            if self._inflight.get(e.job_id) is e:
                del self._inflight[e.job_id]
            e.finished.set()
            self._publish(e.job_id)

    async def _outcome(self, e: _InFlight) -> _Done | _Failed | None:
        fut = e.future
        if not e.started.is_set():
            started: asyncio.Future[Any] = asyncio.ensure_future(e.started.wait())
            waiters: set[asyncio.Future[Any]] = {fut, started}
            try:
                await asyncio.wait(waiters, return_when=asyncio.FIRST_COMPLETED)
            finally:
                started.cancel()
        if not fut.done():  # the clock runs from the start of the solve, not the queue
            await asyncio.wait({fut}, timeout=self._hard_timeout_s)
        if not fut.done():
            self._executor.abort(e.job_id, e.attempt)
            return _Failed(f"timed out after {self._timeout_s:g} s")
        if e.cancelled or fut.cancelled():
            return None
        exc = fut.exception()
        if exc is None:
            return _Done(fut.result())
        if isinstance(exc, SolveError):
            return _Failed(str(exc))
        if isinstance(exc, BrokenProcessPool) and not e.started.is_set():
            if e.resubmits < MAX_RESUBMITS:
                return await self._resubmit(e)
        if isinstance(exc, BrokenProcessPool):
            return _Failed(
                f"a solver process died while this case was in the pool ({exc}); "
                "the pool was restarted: submit the case again to retry"
            )
        return _Failed(f"{type(exc).__name__}: {exc}")

    async def _resubmit(self, e: _InFlight) -> _Done | _Failed | None:
        """Hand a case that never started to the rebuilt pool: another case's process
        died (a crash, a kill at its hard timeout) and the pool failed every future it
        held, this one's too."""
        e.resubmits += 1
        log.warning("case %s was waiting in a pool that broke; handing it to the new one",
                    e.job_id)  # fmt: skip
        try:
            cfuture = self._executor.submit(e.job_id, e.attempt, e.request)
        except Exception as exc:
            return _Failed(f"could not start the solve: {exc}")
        e.cfuture = cfuture
        e.future = asyncio.wrap_future(cfuture)
        e.future.add_done_callback(_retrieve)
        return await self._outcome(e)

    def _on_event(self, event: WorkerEvent) -> None:
        """Worker events, in the executor's drainer thread: write them, wake the watcher."""
        key = (event.job_id, event.attempt)
        if event.kind == "started":
            self._store.mark_running(
                event.job_id, event.attempt, datetime.fromtimestamp(event.at, UTC)
            )
            if self._loop is not None:
                try:
                    self._loop.call_soon_threadsafe(self._mark_started, key)
                except RuntimeError:  # the loop is closing
                    pass
        elif event.kind == "progress":
            now = time.monotonic()
            if now - self._last_progress.get(key, 0.0) >= PROGRESS_INTERVAL_S:
                self._last_progress[key] = now
                self._store.set_progress(event.job_id, event.attempt, event.value)
                if self._loop is not None and event.job_id in self._subscribers:
                    try:
                        self._loop.call_soon_threadsafe(self._publish, event.job_id)
                    except RuntimeError:  # the loop is closing
                        pass

    def _mark_started(self, key: tuple[str, str]) -> None:
        entry = self._inflight.get(key[0])
        if entry is not None and entry.attempt == key[1]:
            entry.started.set()
            self._publish(key[0])

    # ------------------------------------------------------------ listeners

    def subscribe(self, job_id: str, callback: Callable[[str], None]) -> Callable[[], None]:
        """Call ``callback(job_id)`` in the event loop after each stored change of the
        job (queued, running, progress, finished); returns the unsubscribe function."""
        self._subscribers.setdefault(job_id, set()).add(callback)

        def unsubscribe() -> None:
            callbacks = self._subscribers.get(job_id)
            if callbacks is not None:
                callbacks.discard(callback)
                if not callbacks:
                    del self._subscribers[job_id]

        return unsubscribe

    def _publish(self, job_id: str) -> None:
        for callback in list(self._subscribers.get(job_id, ())):
            try:
                callback(job_id)
            except Exception:
                log.exception("a listener of case %s failed", job_id)


def _done(record: CaseRecord | None) -> bool:
    """Done with an intact summary (a damaged one, or a blob failing its checksum, is
    found by ``submit`` when the cell is followed, and solved again then)."""
    return record is not None and record.job.status == "done" and record.summary is not None


def _retrieve(fut: asyncio.Future[Any]) -> None:
    """Mark a future's exception as seen (the watcher may have stopped waiting)."""
    if not fut.cancelled():
        fut.exception()
