# mrbench: every target that needs the virtual environment depends on `setup`.
PY      ?= python3.11
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed

.DEFAULT_GOAL := help
.PHONY: help setup test test-all lint format clean arena smoke reproduce selfcheck confirm report report-runs archive bench mutate

help:  ## list the targets
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  %-12s %s\n", $$1, $$2}'

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/pip install -q -e '.[dev]'
	@touch $(STAMP)

setup: $(STAMP)  ## make .venv and install mrbench with its dev tools (quick when nothing changed)

# The tests start many Python processes: each compiles mrbench's modules afresh where
# the environment forbids bytecode caches (PYTHONDONTWRITEBYTECODE), so the tests allow them.
test: setup  ## run the default tests (no `slow`), one pytest-xdist worker per core
	PYTHONDONTWRITEBYTECODE= $(BIN)/pytest -q -n auto

EXTRAS  := $(VENV)/.extras

$(EXTRAS): $(STAMP)
	$(BIN)/pip install -q -e '.[dev,slurm,ray]'
	@touch $(EXTRAS)

test-all: $(EXTRAS)  ## run every test, the `slow` ones included (installs the slurm and ray extras)
	PYTHONDONTWRITEBYTECODE= $(BIN)/pytest -q -m ''

lint: setup  ## ruff check and format check
	$(BIN)/ruff check mrbench tests
	$(BIN)/ruff format --check mrbench tests

format: setup  ## ruff format and autofix
	$(BIN)/ruff format mrbench tests
	$(BIN)/ruff check --fix mrbench tests

arena: setup  ## draw the default world to reports/arena.png
	$(BIN)/mrbench arena --out reports/arena.png

smoke: setup  ## train the smoke experiment's 4 toy-size trials into runs/smoke (about a minute; report them with mrbench report runs/smoke)
	$(BIN)/mrbench run +experiment=smoke

EXPERIMENT ?= paper_world
reproduce: setup  ## the paper: 10 seeds x {none, curriculum} in its world into runs/ (EXPERIMENT=curriculum: the first world)
	$(BIN)/mrbench run +experiment=$(EXPERIMENT)
	$(BIN)/mrbench report runs/$(EXPERIMENT) --out reports/runs

selfcheck: setup  ## about 20 minutes on 2 cores: 2 seeds x both conditions to step 4,000, compared with results/paper_world
	$(BIN)/mrbench run +experiment=selfcheck
	$(BIN)/mrbench compare runs/paper_world results/paper_world --out reports/runs/selfcheck

confirm: setup  ## the confirmatory plan's 20 trials (docs/preregistration.md, seeds 10-19) into runs/confirm/
	$(BIN)/mrbench run +experiment=confirm_none
	$(BIN)/mrbench run +experiment=confirm_curriculum
	$(BIN)/mrbench report runs/confirm --out reports/runs

report: setup  ## rebuild reports/<experiment>/ from the committed trials in results/ (the paper's)
	$(BIN)/mrbench report results --out reports

report-runs: setup  ## your own trials in runs/ reported into reports/runs/<experiment>/ (not the committed reports)
	$(BIN)/mrbench report runs --out reports/runs

archive: setup  ## copy runs/'s complete trials' small files into results/ (to commit them)
	$(BIN)/mrbench archive runs results

mutate: setup  ## named wrong changes against the tests that should catch them (reports/dev/mutations.json; minutes)
	$(BIN)/python tools/mutations.py

bench: setup  ## measure the real code's speed and project the paper experiment (reports/bench.json)
	$(BIN)/mrbench bench --json reports/bench.json

clean:  ## remove the venv, caches and run outputs (keeps runs/.gitkeep)
	rm -rf $(VENV) .pytest_cache .ruff_cache *.egg-info
	find runs -mindepth 1 ! -name .gitkeep -exec rm -rf {} +
