"""Fixtures shared by the service tests (api, db): cases, ports, a live server."""

from __future__ import annotations

import copy
import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest

ROOT = Path(__file__).resolve().parents[1]

BASE_CASE: dict[str, Any] = {
    "engine": "paper-l4-1.5",
    "operating_point": {"speed_rpm": 2000, "load": "full"},
    "crank_offset_mm": 12,
    "options": {"crank_step_deg": 1, "components": []},
}


def case_body(**changes: Any) -> dict[str, Any]:
    """The base case with top-level keys replaced."""
    body = copy.deepcopy(BASE_CASE)
    body.update(copy.deepcopy(changes))
    return body


@pytest.fixture(scope="session")
def anyio_backend() -> str:
    return "asyncio"


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def start_server(db_path: Path, workers: int = 1) -> tuple[subprocess.Popen[bytes], str]:
    """uvicorn with the app factory on a free port, in its own process group."""
    port = free_port()
    env = {**os.environ, "DATABASE_URL": f"sqlite:///{db_path}", "DESAXE_WORKERS": str(workers)}
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "uvicorn",
            "--factory",
            "api.main:create_app",
            "--host",
            "127.0.0.1",
            "--port",
            str(port),
            "--log-level",
            "warning",
        ],
        cwd=ROOT,
        env=env,
        start_new_session=True,
    )
    return proc, f"http://127.0.0.1:{port}"


def wait_healthy(proc: subprocess.Popen[bytes], url: str, timeout_s: float = 60.0) -> None:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"the server exited with {proc.returncode}")
        try:
            if httpx.get(f"{url}/health", timeout=1.0).status_code == 200:
                return
        except httpx.TransportError:
            pass
        time.sleep(0.1)
    raise RuntimeError(f"the server did not answer /health within {timeout_s} s")


def stop_server(proc: subprocess.Popen[bytes]) -> None:
    """SIGTERM (graceful: the lifespan stops the pool), then SIGKILL the whole group."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            pass
    try:
        os.killpg(proc.pid, signal.SIGKILL)  # the group we started: workers, manager
    except ProcessLookupError:
        pass
    proc.wait(timeout=15)


@pytest.fixture
def live_server(tmp_path: Path) -> Iterator[str]:
    proc, url = start_server(tmp_path / "server.db")
    try:
        wait_healthy(proc, url)
        yield url
    finally:
        stop_server(proc)
