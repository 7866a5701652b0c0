# StarCal — the two Quick-start commands live here: `make serve` and `make test`.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
NODE_STAMP := node_modules/.installed

.PHONY: serve test lint bench clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[dev]'
	touch $(STAMP)

$(NODE_STAMP): package.json package-lock.json  ## typescript and fake-indexeddb (frontend checks only)
	npm ci --no-audit --no-fund
	touch $(NODE_STAMP)

serve: $(STAMP)  ## set up, then run StarCal on SQLite at http://127.0.0.1:8000
	$(BIN)/starcal serve

test: lint  ## set up, lint, then run the whole test suite
	$(BIN)/python -m pytest -n 2 --dist loadfile $(PYTEST_ARGS)

lint: $(STAMP) $(NODE_STAMP)  ## tsc --checkJs of frontend/, ruff, the import contracts (import-linter) and the types (mypy)
	npx --no-install tsc -p tsconfig.json
	$(BIN)/ruff check backend tests bench migrations scripts setup.py
	$(BIN)/lint-imports
	$(BIN)/mypy

bench: $(STAMP)
	for b in bench/*.py; do $(BIN)/python $$b || exit 1; done

clean:
	rm -rf $(VENV) node_modules starcal-data test-output
