# Quick start: `make run` and `make test`. Each creates .venv when missing and installs the project.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: run test install lint format bench clean

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	touch $(STAMP)

install: $(STAMP)

run: $(STAMP)
	$(PY) -m ssa_sim run experiments/simple_path.yaml

# One pytest-xdist worker per core; worksteal evens out the long simulations (a plain `pytest` stays serial).
test: $(STAMP)
	$(PY) -m pytest -q -n auto --dist worksteal

lint: $(STAMP)
	$(PY) -m ruff check ssa_sim tests examples
	$(PY) -m ruff format --check ssa_sim tests examples
	$(VENV)/bin/lint-imports

format: $(STAMP)
	$(PY) -m ruff format ssa_sim tests examples

clean:
	rm -rf $(VENV) build *.egg-info
