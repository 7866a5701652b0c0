# StarCal — the two Quick-start commands live here: `make serve` and `make test`.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: serve test lint bench clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[dev]'
	touch $(STAMP)

serve: $(STAMP)  ## set up, then run StarCal on SQLite at http://127.0.0.1:8000
	$(BIN)/starcal serve

test: lint  ## set up, lint, then run the whole test suite
	$(BIN)/python -m pytest -n 2 --dist loadfile $(PYTEST_ARGS)

lint: $(STAMP)  ## ruff, the import contracts (import-linter) and the types (mypy) of pyproject.toml
	$(BIN)/ruff check backend tests bench migrations scripts setup.py
	$(BIN)/lint-imports
	$(BIN)/mypy

bench: $(STAMP)
	for b in bench/*.py; do $(BIN)/python $$b || exit 1; done

clean:
	rm -rf $(VENV) starcal-data test-output
