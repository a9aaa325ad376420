# Two entry points do all the set-up on a fresh machine:
#   make solve   install, then plan scenario (a)
#   make test    install, then run the test suite (what CI runs)
PY      ?= python3.11
VENV    ?= .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed

.PHONY: setup solve validate test test-all lint clean

# The example third-party libraries: a declaration on a built-in skill, and a skill
# written on the face alone.
EXAMPLES := examples/mosaic-tabletop-extras examples/mosaic-slide

$(STAMP): pyproject.toml $(shell find $(EXAMPLES) -name '*.py' -o -name '*.yaml' -o -name '*.toml')
	@command -v $(PY) >/dev/null || { echo "need $(PY) on PATH"; exit 1; }
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	# The CPU wheel of torch 2.13.0 first; a plain `torch` would pull a multi-GB CUDA build.
	$(BIN)/pip install --quiet torch==2.13.0
	$(BIN)/pip install --quiet -e '.[dev,ray,robots]'
	# The example third-party libraries, as a user would install them (not editable): the
	# tests check that their skills are listed and their tasks solve.
	$(BIN)/pip install --quiet --no-deps --force-reinstall $(addprefix ./,$(EXAMPLES))
	touch $(STAMP)

setup: $(STAMP)

solve: $(STAMP)
	$(BIN)/mosaic solve tasks/plate_transport.yaml --out out/plate_transport.plan.json

validate: $(STAMP)
	$(BIN)/mosaic validate tasks/ mosaic_spec/data/skills/

# Two test processes (pytest-xdist), each test file in one of them: CI's machine has two
# cores, and most tests use one.
test: $(STAMP)
	$(BIN)/python -m pytest -q -n 2 --dist loadfile --no-loadscope-reorder

# Everything, the long solves too (scenario (d) end to end, Ray inside one solve).
test-all: $(STAMP)
	$(BIN)/python -m pytest -q -m '' -n 2 --dist loadfile --no-loadscope-reorder

lint: $(STAMP)
	$(BIN)/ruff check mosaic_spec tests
	$(BIN)/mypy mosaic_spec

clean:
	rm -rf $(VENV) out .pytest_cache .mypy_cache .ruff_cache
