"""The README shows the defaults and load-preset tables the code actually uses."""

from pathlib import Path

from api.defaults import (
    BEARINGS_DEFAULTS,
    OIL_DEFAULTS,
    RINGS_DEFAULTS,
    SKIRT_DEFAULTS,
    defaults_markdown,
    grades_markdown,
    load_presets_markdown,
)

README = (Path(__file__).resolve().parents[1] / "README.md").read_text()


def test_the_readme_shows_the_defaults_table_of_the_code():
    assert defaults_markdown() in README
    assert defaults_markdown(RINGS_DEFAULTS) in README
    assert defaults_markdown(BEARINGS_DEFAULTS) in README
    assert defaults_markdown(SKIRT_DEFAULTS) in README
    assert defaults_markdown(OIL_DEFAULTS) in README
    assert grades_markdown() in README


def test_the_readme_shows_the_load_presets_the_code_computes():
    assert load_presets_markdown() in README


def test_the_quick_start_is_make_run_and_make_test():
    assert "make run" in README
    assert "make test" in README
