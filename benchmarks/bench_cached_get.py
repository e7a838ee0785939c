"""Latency of a cached ``GET /v1/cases/{id}`` on a real uvicorn. Target: p99 < 20 ms.

Starts uvicorn on 127.0.0.1 (a free port, a temporary database), solves one case with
``?wait=60``, then times 1000 GETs of it over one keep-alive httpx client.
"""

from __future__ import annotations

import os
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import httpx

ROOT = Path(__file__).resolve().parents[1]
CASE = {
    "engine": "paper-l4-1.5",
    "operating_point": {"speed_rpm": 2000, "load": "full"},
    "crank_offset_mm": 12,
    "options": {"crank_step_deg": 1, "components": []},
}


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def _wait_healthy(proc: subprocess.Popen[bytes], url: str, timeout_s: float = 60.0) -> None:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"uvicorn exited with {proc.returncode}")
        try:
            if httpx.get(f"{url}/health", timeout=1.0).status_code == 200:
                return
        except httpx.TransportError:
            pass
        time.sleep(0.1)
    raise RuntimeError("uvicorn did not come up")


def _stop(proc: subprocess.Popen[bytes]) -> None:
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            pass
    try:
        os.killpg(proc.pid, signal.SIGKILL)  # its own group: the pool and the manager
    except ProcessLookupError:
        pass
    proc.wait(timeout=15)


def main(requests: int = 1000) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        port = _free_port()
        url = f"http://127.0.0.1:{port}"
        env = {
            **os.environ,
            "DATABASE_URL": f"sqlite:///{tmp}/bench.db",
            "DESAXE_WORKERS": "1",
        }
        proc = subprocess.Popen(
            [sys.executable, "-m", "uvicorn", "--factory", "api.main:create_app",
             "--host", "127.0.0.1", "--port", str(port), "--log-level", "warning"],
            cwd=ROOT, env=env, start_new_session=True,
        )  # fmt: skip
        try:
            _wait_healthy(proc, url)
            with httpx.Client(base_url=url, timeout=30.0) as http:
                r = http.post("/v1/cases", params={"wait": 60}, json=CASE)
                r.raise_for_status()
                assert r.json()["status"] == "done", r.json()
                path = f"/v1/cases/{r.json()['id']}"
                for _ in range(50):  # warm the connection and the server's code paths
                    http.get(path).raise_for_status()
                times = []
                for _ in range(requests):
                    t0 = time.perf_counter()
                    http.get(path).raise_for_status()
                    times.append(time.perf_counter() - t0)
        finally:
            _stop(proc)
    times.sort()
    ms = [t * 1e3 for t in times]
    p99 = ms[min(len(ms) - 1, int(0.99 * len(ms)))]
    print(
        f"cached GET /v1/cases/{{id}}, {requests} requests: p50 {statistics.median(ms):.2f} ms, "
        f"p99 {p99:.2f} ms, max {ms[-1]:.2f} ms (target p99 < 20 ms)"
    )


if __name__ == "__main__":
    main()
