# One command each: `make sim` flies it, `make test` tests it. Both create .venv first.
PY ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: install test fuzz sim lint format clean dialect

install: $(STAMP)

# torch goes in first and pinned, so pip takes the CPU build from the local disk.
$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet torch==2.13.0
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

test: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy
	$(BIN)/pytest

# The fuzz suite in its long mode: 20 times the examples `make test` throws (tests/fuzz).
fuzz: $(STAMP)
	OCTO_FUZZ=long $(BIN)/pytest tests/fuzz

sim: $(STAMP)
	$(BIN)/octo sim --world outdoor

# The MAVLink dialect module, from octogcs/dialect/octo.xml (commit the result).
dialect: $(STAMP)
	$(BIN)/python -m octogcs.dialect._generate

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

format: $(STAMP)
	$(BIN)/ruff format .
	$(BIN)/ruff check --fix .

clean:
	rm -rf $(VENV) build *.egg-info
