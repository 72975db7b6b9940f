# The two set-up commands of the README:
#   make run   - create .venv, install everything, start the workbench (embedded mode) on http://127.0.0.1:8000
#   make test  - install everything (and the Debian chromium for browser tests), run ruff, mypy and pytest
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin

.PHONY: run test install frontend browser lint

$(BIN)/python:
	$(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip

install: $(BIN)/python
	$(BIN)/pip install -q -e '.[test]'
	$(BIN)/python -m telasto.sim.track_kernel  # compile the track and snow kernels into numba's cache once
	$(BIN)/python -m telasto.sim.sample_kernel
	$(BIN)/python -m telasto.sim.vehicle.snow_kernel
	$(BIN)/python -m telasto.sim.vehicle.loss_kernel

# Only to update the committed uPlot copy (frontend/static/vendor) from npm; installing needs no npm.
frontend:
	bash frontend/build.sh

browser:
	@command -v chromium >/dev/null 2>&1 || (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null)

run: install
	$(BIN)/telasto serve

lint:
	$(BIN)/ruff check backend jobs tests bench
	$(BIN)/ruff format --check backend jobs tests bench
	$(BIN)/mypy

test: install browser lint
	$(BIN)/pytest -q
