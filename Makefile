# One command each: `make run` (the default optimisation) and `make test` (the test suite).
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# test processes (pytest-xdist), each taking whole files so that a file's compiled fixtures are built
# once; TEST_WORKERS=0 runs the suite in this one process
TEST_WORKERS ?= 2
TEST_OPTS := $(if $(filter 0,$(TEST_WORKERS)),,-n $(TEST_WORKERS) --dist loadfile)

.PHONY: run test test-all lint docs bench results clean

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q -e '.[dev]'
	touch $(STAMP)

run: $(STAMP)
	$(BIN)/swing-mjx optimise configs/paper.toml --out runs/paper --continue

test: $(STAMP)
	$(BIN)/python -m pytest -q $(TEST_OPTS)

test-all: $(STAMP)
	$(BIN)/python -m pytest -q -m '' $(TEST_OPTS)

lint: $(STAMP)
	$(BIN)/ruff check swing_mjx tests experiments scripts
	$(BIN)/ruff format --check swing_mjx tests experiments scripts

docs: $(STAMP)
	$(BIN)/python scripts/check_docs.py --api build/api

bench: $(STAMP)
	$(BIN)/swing-mjx bench

# every study on today's default into runs/results/ (hours; resumable: run it again to go on), then
# docs/results_summary.json and the README's table from the runs; QUICK=1: each at a tiny budget
# into runs/results_quick/, its tables checked to be written, the README left as it is
results: $(STAMP)
ifeq ($(QUICK),1)
	$(BIN)/python scripts/results.py run --quick --out runs/results_quick
	$(BIN)/python scripts/results.py table runs/results_quick --store runs/results_quick/summary.json --readme runs/results_quick/README.md --page runs/results_quick/results.md
else
	$(BIN)/python scripts/results.py run
	$(BIN)/python scripts/results.py table
endif

clean:
	rm -rf $(VENV) runs
