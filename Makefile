# One command each: `make sim` flies it, `make test` tests it, `make check` is the quick tier.
# All create .venv first.
PY ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: install test check paper fuzz sim lint format types warm clean dialect

install: $(STAMP)

# torch goes in first and pinned, so pip takes the CPU build from the local disk. No byte-
# compiling at install (torch alone: 20 s -> 6 s here): Python compiles what is imported, once.
$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet --no-compile torch==2.13.0
	$(BIN)/python -m pip install --quiet --no-compile -e '.[test]'
	touch $(STAMP)

# Every core (-n auto); tests marked xdist_group share a worker. The 25 slowest are printed.
PYTEST_PARALLEL := -n auto --dist loadgroup

test: lint types warm
	$(BIN)/pytest $(PYTEST_PARALLEL) --durations=25

# The inner loop: lint, format, types and every test that starts no process.
check: lint types warm
	$(BIN)/pytest $(PYTEST_PARALLEL) -m "not processes"

# `octo paper`'s test on every flight it flies by default (make test flies a subset).
paper: $(STAMP)
	OCTO_PAPER=full $(BIN)/pytest tests/e2e/test_paper.py --durations=0

# The fuzz suite in its long mode: 20 times the examples `make test` throws (tests/fuzz).
fuzz: $(STAMP)
	OCTO_FUZZ=long $(BIN)/pytest tests/fuzz

sim: $(STAMP)
	$(BIN)/octo sim --world outdoor

# The MAVLink dialect module, from octogcs/dialect/octo.xml (commit the result).
dialect: $(STAMP)
	$(BIN)/python -m octogcs.dialect._generate

# numba's cache of the compiled physics, filled once: else every worker and every process it
# starts on a fresh clone compiles the same kernels (≈15 s of CPU each) until one has written it.
warm: $(STAMP)
	$(BIN)/python -m sitl.physics.warmup

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

types: $(STAMP)
	$(BIN)/mypy

format: $(STAMP)
	$(BIN)/ruff format .
	$(BIN)/ruff check --fix .

clean:
	rm -rf $(VENV) build *.egg-info
