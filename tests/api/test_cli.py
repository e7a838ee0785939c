"""The ``desaxe`` command: solve a file, list presets; bad input exits 2 naming the field."""

from __future__ import annotations

import json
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
            "operating_point.load: load = 'peak 5 bar'",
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
