# Tress: `make test` and `make demo` work on a fresh clone; each sets up what it needs.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: test test-python bench demo clean

$(STAMP): pyproject.toml requirements.lock
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q -c requirements.lock -e '.[dev]'
	touch $(STAMP)

venv: $(STAMP)

test: test-python

test-python: $(STAMP)
	$(PY) -m pytest

# Speed and memory of the representation on a 10,000-strand, 100-point hairstyle.
bench: $(STAMP)
	$(PY) -m tress.bench

# The web demo arrives with the web app issue; until then the demo is the command line.
demo: $(STAMP)
	@echo "The web demo is not built yet. Today Tress runs from the command line:"
	@$(VENV)/bin/tress --help

clean:
	rm -rf $(VENV) *.egg-info training/*.egg-info
