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

# The web demo: build the app with the shipped model package and serve it on localhost.
demo: $(NODE_STAMP)
	npm run build
	@echo "Tress demo: http://localhost:4173/ (Ctrl-C stops it)"
	npx vite preview --port 4173 --strictPort

clean:
	rm -rf $(VENV) node_modules *.egg-info training/*.egg-info export/*.egg-info
