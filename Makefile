# One command each: `make run` (the default optimisation) and `make test` (the test suite).
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: run test test-all lint docs bench clean

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q -e '.[dev]'
	touch $(STAMP)

run: $(STAMP)
	$(BIN)/swing-mjx optimise configs/paper.toml --out runs/paper --continue

test: $(STAMP)
	$(BIN)/python -m pytest -q

test-all: $(STAMP)
	$(BIN)/python -m pytest -q -m ''

lint: $(STAMP)
	$(BIN)/ruff check swing_mjx tests experiments scripts
	$(BIN)/ruff format --check swing_mjx tests experiments scripts

docs: $(STAMP)
	$(BIN)/python scripts/check_docs.py --api build/api

bench: $(STAMP)
	$(BIN)/swing-mjx bench

clean:
	rm -rf $(VENV) runs
