# Quick start: `make run` starts the service, `make test` runs the whole suite.
PYTHON ?= python3
VENV   ?= .venv
BIN     = $(VENV)/bin
HOST   ?= 127.0.0.1
PORT   ?= 8000
STAMP   = $(VENV)/.installed

.PHONY: install warm run test lint bench clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

$(STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

install: $(STAMP)

# compile the numba kernels into their cache and tabulate the bearing maps once, so
# that every spawned worker loads them in a fraction of a second
warm: $(STAMP)
	$(BIN)/python -c "import solver; print(f'solver warmed in {solver.warm():.1f} s')"

run: warm
	$(BIN)/desaxe serve --host $(HOST) --port $(PORT)

test: warm
	$(BIN)/python -m pytest

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

bench: $(STAMP)
	$(BIN)/python -m pip install --quiet -e '.[dev,bench]'
	$(BIN)/python benchmarks/bench_crank_train.py
	$(BIN)/python benchmarks/reynolds.py
	$(BIN)/python benchmarks/bench_cached_get.py
	$(BIN)/python benchmarks/bench_cold_start.py

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache .mypy_cache *.egg-info desaxe.db*
