"""Every query of the service: the job store and the result cache.

SQLite is set up for one writing process with many reading threads: WAL (readers
never block the writer), ``busy_timeout`` (a writer waits for the lock instead of
failing), and writes in ``BEGIN IMMEDIATE`` transactions (the write lock is taken
at the start, so two writers never deadlock upgrading a read lock). pysqlite's own
transaction handling is switched off (``isolation_level=None``) so that SQLAlchemy
emits the ``BEGIN`` itself (the SQLAlchemy "serializable isolation" recipe).

Writes that finish a job are conditional on the job still being active *and* on
the submission token (``attempt``): a cancelled job or one re-queued since keeps
its state when a late result or event arrives.
"""

from __future__ import annotations

import hashlib
import json
import logging
import zlib
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import datetime
from typing import Any

from sqlalchemy import Engine, create_engine, event, func, literal, update
from sqlalchemy.engine import Connection
from sqlmodel import Session, SQLModel, col, select

from db.models import ACTIVE, CaseResult, Job, UTCDateTime, utcnow

log = logging.getLogger("desaxe.db")

BUSY_TIMEOUT_MS = 10_000


@dataclass(frozen=True)
class CaseRecord:
    """A job with its summary (``None`` unless done)."""

    job: Job
    summary: dict[str, Any] | None


def make_engine(url: str, busy_timeout_ms: int = BUSY_TIMEOUT_MS) -> Engine:
    """An engine for ``url``; on SQLite with WAL, busy_timeout and BEGIN IMMEDIATE writes."""
    if not url.startswith("sqlite"):
        return create_engine(url, pool_pre_ping=True)
    engine = create_engine(url, connect_args={"check_same_thread": False})

    @event.listens_for(engine, "connect")
    def _pragmas(dbapi_conn: Any, record: Any) -> None:
        dbapi_conn.isolation_level = None  # SQLAlchemy emits BEGIN itself, below
        cur = dbapi_conn.cursor()
        cur.execute("PRAGMA journal_mode=WAL")
        cur.execute(f"PRAGMA busy_timeout={int(busy_timeout_ms)}")
        cur.execute("PRAGMA synchronous=NORMAL")  # durable at every checkpoint in WAL
        cur.execute("PRAGMA foreign_keys=ON")
        cur.close()

    @event.listens_for(engine, "begin")
    def _begin(conn: Connection) -> None:
        mode = conn.get_execution_options().get("sqlite_begin", "DEFERRED")
        conn.exec_driver_sql(f"BEGIN {mode}")

    return engine


def encode_series(series: dict[str, list[float]]) -> tuple[bytes, str]:
    """zlib-compressed JSON and its sha256; non-finite numbers are refused."""
    blob = zlib.compress(json.dumps(series, separators=(",", ":"), allow_nan=False).encode(), 6)
    return blob, hashlib.sha256(blob).hexdigest()


def decode_series(blob: bytes, checksum: str) -> bytes | None:
    """The JSON text of a stored series, or ``None`` if the blob fails its checksum."""
    if hashlib.sha256(blob).hexdigest() != checksum:
        return None
    return zlib.decompress(blob)


class Store:
    """The job store on one database; thread-safe, one per API process."""

    def __init__(self, url: str) -> None:
        self.url = url
        self.engine = make_engine(url)
        self._writer = self.engine.execution_options(sqlite_begin="IMMEDIATE")

    def create_all(self) -> None:
        SQLModel.metadata.create_all(self._writer)

    def dispose(self) -> None:
        self.engine.dispose()

    @contextmanager
    def _read(self) -> Iterator[Session]:
        with Session(self.engine, expire_on_commit=False) as session:
            yield session

    @contextmanager
    def _write(self) -> Iterator[Session]:
        with Session(self._writer, expire_on_commit=False) as session:
            yield session

    # ------------------------------------------------------------------ reads

    def journal_mode(self) -> str:
        with self._read() as s:
            return str(s.connection().exec_driver_sql("PRAGMA journal_mode").scalar())

    def get_job(self, job_id: str) -> Job | None:
        with self._read() as s:
            return s.get(Job, job_id)

    def get_case(self, job_id: str) -> CaseRecord | None:
        """The job and, when done, its summary; one query, the blob not read."""
        stmt = (
            select(Job, CaseResult.summary)
            .outerjoin(CaseResult, col(CaseResult.id) == col(Job.id))
            .where(col(Job.id) == job_id)
        )
        with self._read() as s:
            row = s.exec(stmt).first()
        if row is None:
            return None
        job, summary = row
        done = summary is not None and job.status == "done"
        return CaseRecord(job, dict(summary) if done else None)

    def result_intact(self, job_id: str) -> bool:
        """Whether a stored result exists and its blob matches its checksum."""
        stmt = select(CaseResult.series, CaseResult.checksum).where(col(CaseResult.id) == job_id)
        with self._read() as s:
            row = s.exec(stmt).first()
        if row is None:
            return False
        ok = hashlib.sha256(row[0]).hexdigest() == row[1]
        if not ok:
            log.warning("result %s fails its checksum; treated as a miss", job_id)
        return ok

    def get_series(self, job_id: str) -> bytes | None:
        """The series as JSON text; ``None`` when missing or when the checksum fails."""
        stmt = select(CaseResult.series, CaseResult.checksum).where(col(CaseResult.id) == job_id)
        with self._read() as s:
            row = s.exec(stmt).first()
        if row is None:
            return None
        text = decode_series(row[0], row[1])
        if text is None:
            log.warning("result %s fails its checksum; treated as a miss", job_id)
        return text

    def count_by_status(self) -> dict[str, int]:
        stmt = select(Job.status, func.count()).group_by(Job.status)
        with self._read() as s:
            return {status: int(n) for status, n in s.exec(stmt).all()}

    # ----------------------------------------------------------------- writes

    def queue_job(
        self, job_id: str, request: dict[str, Any], solver_version: str, attempt: str
    ) -> Job:
        """Insert the job, or reset a finished one, as queued under a new ``attempt``."""
        now = utcnow()
        with self._write() as s:
            job = s.get(Job, job_id)
            if job is None:
                job = Job(id=job_id, request=request, solver_version=solver_version)
            job.status, job.progress, job.error = "queued", 0.0, None
            job.created_at, job.started_at, job.finished_at = now, None, None
            job.request, job.solver_version, job.attempt = request, solver_version, attempt
            s.add(job)
            old = s.get(CaseResult, job_id)
            if old is not None:
                s.delete(old)
            s.commit()
        return job

    def _update_active(
        self, job_id: str, attempt: str | None, statuses: tuple[str, ...], **values: Any
    ) -> bool:
        stmt = update(Job).where(col(Job.id) == job_id, col(Job.status).in_(statuses))
        if attempt is not None:
            stmt = stmt.where(col(Job.attempt) == attempt)
        with self._write() as s:
            n = s.exec(stmt.values(**values)).rowcount
            s.commit()
        return bool(n)

    def mark_running(self, job_id: str, attempt: str, started_at: datetime) -> bool:
        return self._update_active(
            job_id, attempt, ("queued",), status="running", started_at=started_at
        )

    def set_progress(self, job_id: str, attempt: str, progress: float) -> bool:
        return self._update_active(
            job_id, attempt, ("running",), progress=min(max(progress, 0.0), 1.0)
        )

    def finish_job(
        self,
        job_id: str,
        attempt: str,
        summary: dict[str, Any],
        series: dict[str, list[float]],
    ) -> bool:
        """Store the result and mark the job done, in one transaction; ``False`` when the
        job is no longer this attempt's or no longer active (the result is discarded)."""
        json.dumps(summary, allow_nan=False)  # refuse non-finite numbers before writing
        blob, checksum = encode_series(series)
        now = utcnow()
        stmt = (
            update(Job)
            .where(
                col(Job.id) == job_id,
                col(Job.attempt) == attempt,
                col(Job.status).in_(ACTIVE),
            )
            .values(
                status="done",
                progress=1.0,
                error=None,
                finished_at=now,
                started_at=func.coalesce(Job.started_at, literal(now, UTCDateTime())),
            )
        )
        with self._write() as s:
            if not s.exec(stmt).rowcount:
                s.rollback()
                return False
            s.merge(
                CaseResult(
                    id=job_id, summary=summary, series=blob, checksum=checksum, created_at=now
                )
            )
            s.commit()
        return True

    def fail_job(self, job_id: str, attempt: str | None, error: str) -> bool:
        return self._update_active(
            job_id, attempt, ACTIVE, status="failed", error=error, finished_at=utcnow()
        )

    def cancel_job(self, job_id: str) -> bool:
        return self._update_active(job_id, None, ACTIVE, status="cancelled", finished_at=utcnow())

    def fail_orphans(self, reason: str) -> int:
        """Fail jobs left active by an earlier process; returns how many."""
        stmt = (
            update(Job)
            .where(col(Job.status).in_(ACTIVE))
            .values(status="failed", error=reason, finished_at=utcnow())
        )
        with self._write() as s:
            n = s.exec(stmt).rowcount
            s.commit()
        return int(n)
