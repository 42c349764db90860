# Tress: `make test` and `make demo` work on a fresh clone; each sets up what it needs.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

NODE_STAMP := node_modules/.installed

# Blender as a Python module (bpy, about 1 GB installed) for the interoperability tests and .abc
# output, in a venv of its own: bpy 4.5 needs Python 3.11 and numpy < 2 (docs/interop.md).
BLENDER_VENV  := .venv-blender
BLENDER_STAMP := $(BLENDER_VENV)/.installed
export TRESS_BLENDER_PYTHON ?= $(CURDIR)/$(BLENDER_VENV)/bin/python

# The browser of the end-to-end tests and the web benchmark (Debian's package; playwright-core
# drives it). The harness reads CHROMIUM too.
export CHROMIUM ?= /usr/bin/chromium
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: test test-python test-web test-e2e chromium venv-blender bench bench-web demo wheels clean

$(STAMP): pyproject.toml requirements.lock
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q -c requirements.lock -e '.[dev]'
	touch $(STAMP)

venv: $(STAMP)

$(BLENDER_STAMP): requirements-blender.lock
	$(PYTHON) -m venv $(BLENDER_VENV)
	$(BLENDER_VENV)/bin/python -m pip install -q -r requirements-blender.lock
	touch $(BLENDER_STAMP)

venv-blender: $(BLENDER_STAMP)

$(NODE_STAMP): package.json package-lock.json
	npm ci --no-audit --no-fund
	touch $(NODE_STAMP)

# In this order: one e2e test reads a saved file with the Python reader in $(VENV).
test: test-python test-web test-e2e

# TRESS_REQUIRE_BLENDER: the Blender checks fail instead of skipping when bpy is missing.
test-python: $(STAMP) $(BLENDER_STAMP)
	TRESS_REQUIRE_BLENDER=1 $(PY) -m pytest

# vitest: TypeScript against the Python-written vectors (onnxruntime-web in Node, WASM).
test-web: $(NODE_STAMP)
	npx vitest run

# End-to-end: build the app, serve dist/ and drive chromium through it (vitest.e2e.config.ts,
# tests/e2e/*.test.ts); screenshots and saved files land in test-artifacts/e2e/.
test-e2e: $(NODE_STAMP) $(STAMP) chromium
	npm run build
	npx tsc -p tests/e2e
	npx vitest run -c vitest.e2e.config.ts

# Installs Debian's chromium when it is missing (a CHROMIUM of your own is left to you).
chromium:
	@[ -x "$(CHROMIUM)" ] || [ "$(CHROMIUM)" != /usr/bin/chromium ] || \
		{ $(SUDO) apt-get update && $(SUDO) apt-get install -y chromium; }

# Speed and memory of the representation on a 10,000-strand, 100-point hairstyle.
# The web app's (page load, generation stages, frame time in chromium): make bench-web.
bench: $(STAMP)
	$(PY) -m tress.tools.bench
	@echo "The web app's benchmark (chromium, WASM): make bench-web"

bench-web: $(NODE_STAMP) chromium
	npm run build
	npm run bench

# The web demo: build the app with the shipped model package and serve it on localhost.
demo: $(NODE_STAMP)
	npm run build
	@echo "Tress demo: http://localhost:4173/ (Ctrl-C stops it)"
	npx vite preview --port 4173 --strictPort

# What an accelerator machine's Python 3.12 lacks, as wheels for scripts/accelerator.sh (.whl/).
wheels: $(STAMP)
	$(VENV)/bin/python -m pip download -q --no-deps --only-binary=:all: --python-version 3.12 \
	  --implementation cp --platform manylinux_2_28_x86_64 --platform manylinux_2_17_x86_64 \
	  -d .whl kmedoids==0.5.5

clean:
	rm -rf $(VENV) $(BLENDER_VENV) node_modules test-artifacts *.egg-info training/*.egg-info export/*.egg-info
