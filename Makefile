# Two entry points: `make demo` runs the main job, `make test` runs the suite.
# Each creates .venv and installs the project with its dev extra on first use.
PY ?= python3
VENV := .venv
# one BLAS/MUMPS thread per process: IPOPT and numpy oversubscribe 2 cores otherwise
export OMP_NUM_THREADS ?= 1
BIN := $(VENV)/bin

.PHONY: demo test lint install unitree-sdk

$(BIN)/quad: pyproject.toml setup.py
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e ".[dev]"
	touch $(BIN)/quad

install: $(BIN)/quad

demo: install
	$(BIN)/quad demo --out out/demo

test: install
	$(BIN)/ruff check .
	# one worker per core; a file stays on one worker, so its module-scope runs are made once
	$(BIN)/python -m pytest -q -n auto --dist loadfile

lint: install
	$(BIN)/ruff check .

# Unitree SDK2 for Python beside the project, on its cyclonedds (sim/bridge/unitree_sdk.py):
# run a Unitree script with PYTHONPATH=.unitree-sdk
unitree-sdk: install
	$(BIN)/python -m quadwbc.sim.bridge.unitree_sdk .unitree-sdk
