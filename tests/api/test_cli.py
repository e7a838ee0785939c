"""The ``desaxe`` command: solve a file, list presets; bad input exits 2 naming the field."""

from __future__ import annotations

import csv
import io
import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from api.cli import main
from tests.conftest import case_body


def test_solve_prints_the_summary(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "case.json"
    path.write_text(json.dumps(case_body()))
    assert main(["solve", str(path)]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["geometry"]["crank_offset_mm"] == pytest.approx(12.0)
    assert len(summary["id"]) == 32
    assert "conrod" in summary["bearings"]


@pytest.mark.parametrize(
    ("body", "needle"),
    [
        (case_body(crank_offset_mm=40), "crank_offset_mm: crank_offset_mm = 40.0"),
        (
            case_body(engine={"preset": "paper-l4-1.5", "crank_train": {"bore_mm": -1}}),
            "engine.crank_train.bore_mm: Input should be greater than 0 (got -1)",
        ),
        (
            case_body(operating_point={"speed_rpm": 2000, "load": {"peak_bar": 5}}),
            "operating_point.load.peak_bar: peak_bar = 5.0 is outside its limit",
        ),
    ],
)
def test_solve_bad_input_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], body: dict[str, object], needle: str
) -> None:
    path = tmp_path / "case.json"
    path.write_text(json.dumps(body))
    assert main(["solve", str(path)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert needle in captured.err


def test_solve_missing_file(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["solve", "/nonexistent/case.json"]) == 2
    assert "cannot read" in capsys.readouterr().err


def test_presets(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["presets"]) == 0
    assert capsys.readouterr().out.split() == ["paper-l4-1.5"]
    assert main(["presets", "--table"]) == 0
    out = capsys.readouterr().out
    assert "| `crank_train.bore` | 75.5 mm |" in out
    assert "| full | 2000 |" in out


def test_solve_shows_progress_and_writes_csv(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "case.json"
    path.write_text(json.dumps(case_body()))
    out = tmp_path / "series.csv"
    assert main(["solve", str(path), "--progress", "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert "solving 100%" in captured.err  # the bar, run to its end
    assert f"wrote {out}" in captured.err
    assert json.loads(captured.out)["geometry"]["crank_offset_mm"] == pytest.approx(12.0)
    rows = list(csv.reader(io.StringIO(out.read_text())))
    assert rows[0][0] == "crank_deg"
    assert "side_force_N" in rows[0]
    assert len(rows) == 1 + 720


def test_solve_writes_json(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "case.json"
    path.write_text(json.dumps(case_body()))
    out = tmp_path / "case.json.out.json"
    assert main(["solve", str(path), "--no-progress", "--out", str(out)]) == 0
    written = json.loads(out.read_text())
    assert written["id"] == json.loads(capsys.readouterr().out)["id"]
    assert len(written["series"]["crank_deg"]) == 720


def test_out_needs_json_or_csv(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "case.json"
    path.write_text(json.dumps(case_body()))
    assert main(["solve", str(path), "--out", str(tmp_path / "x.xlsx")]) == 2
    assert ".json or a .csv" in capsys.readouterr().err


@pytest.mark.slow
def test_sweep_solves_the_grid_and_writes_the_table(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    sweep = {
        "base": {
            "engine": "paper-l4-1.5",
            "options": {"components": ["bearings"], "bearing_method": "mobility"},
        },
        "crank_offsets_mm": [0, 10],
        "operating_points": [{"speed_rpm": 2000, "load": "full"}],
        "objective": "bearings",
    }
    path = tmp_path / "sweep.json"
    path.write_text(json.dumps(sweep))
    out = tmp_path / "table.csv"
    assert main(["sweep", str(path), "--workers", "1", "--progress", "--out", str(out)]) == 0
    assert "2 cells on 1 processes 100%" in capsys.readouterr().err
    rows = list(csv.DictReader(io.StringIO(out.read_text())))
    assert [float(r["crank_offset_mm"]) for r in rows] == [0.0, 10.0]
    assert float(rows[0]["reduction_bearings_pct"]) == 0.0
    assert float(rows[1]["power_loss_bearings_W"]) > 0
    assert rows[0]["power_loss_skirt_W"] == ""  # not solved


def test_a_closed_pipe_ends_quietly() -> None:
    """`desaxe presets --table | head`: the reader is gone before the writer writes."""
    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        done = subprocess.run(
            [sys.executable, "-m", "api.cli", "presets", "--table"],
            stdout=write_end,
            stderr=subprocess.PIPE,
            text=True,
            timeout=120,
            check=False,
        )
    finally:
        os.close(write_end)
    assert "Traceback" not in done.stderr
    assert "BrokenPipe" not in done.stderr
    assert done.returncode == 128 + signal.SIGPIPE
