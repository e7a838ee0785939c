"""Service settings from the environment, in one class built by the app factory."""

from __future__ import annotations

import os

from pydantic import AliasChoices, Field
from pydantic_settings import BaseSettings, SettingsConfigDict


def _cpu_count() -> int:
    return os.cpu_count() or 1


class Settings(BaseSettings):
    """Every knob of the service; environment variables in brackets."""

    model_config = SettingsConfigDict(env_prefix="DESAXE_", extra="ignore")

    database_url: str = Field(
        default="sqlite:///./desaxe.db",
        validation_alias=AliasChoices("DATABASE_URL", "database_url"),
        description="SQLAlchemy URL of the job store and result cache [DATABASE_URL]",
    )
    workers: int = Field(
        default_factory=_cpu_count,
        ge=1,
        le=256,
        description="Solver processes in the pool [DESAXE_WORKERS]",
    )
    solve_timeout_s: float = Field(
        default=300.0,
        gt=0.0,
        le=86400.0,
        description="Wall time one solve may take once started [DESAXE_SOLVE_TIMEOUT_S]",
    )
    max_queue: int = Field(
        default=1000,
        ge=1,
        description="Cases queued or running before POST answers 503 [DESAXE_MAX_QUEUE]",
    )
    max_body_bytes: int = Field(
        default=4 * 1024 * 1024,
        ge=1024,
        description="Largest request body accepted before 413 [DESAXE_MAX_BODY_BYTES]",
    )
    host: str = Field(default="127.0.0.1", description="Bind address of `desaxe serve`")
    port: int = Field(default=8000, ge=1, le=65535, description="Port of `desaxe serve`")
