# Tress: `make test` and `make demo` work on a fresh clone; each sets up what it needs.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

NODE_STAMP := node_modules/.installed

.PHONY: test test-python test-web bench demo clean

$(STAMP): pyproject.toml requirements.lock
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q -c requirements.lock -e '.[dev]'
	touch $(STAMP)

venv: $(STAMP)

$(NODE_STAMP): package.json package-lock.json
	npm ci --no-audit --no-fund
	touch $(NODE_STAMP)

test: test-python test-web

test-python: $(STAMP)
	$(PY) -m pytest

# vitest: TypeScript against the Python-written vectors (onnxruntime-web in Node, WASM).
test-web: $(NODE_STAMP)
	npx vitest run

# Speed and memory of the representation on a 10,000-strand, 100-point hairstyle.
bench: $(STAMP)
	$(PY) -m tress.bench

# The web demo arrives with the web app issue; until then the demo is the command line.
demo: $(STAMP)
	@echo "The web demo is not built yet. Today Tress runs from the command line:"
	@$(VENV)/bin/tress --help

clean:
	rm -rf $(VENV) node_modules *.egg-info training/*.egg-info export/*.egg-info
