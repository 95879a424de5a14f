# Two commands matter: `make demo` and `make test`. Both create .venv when it is absent.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
DOCS_STAMP := $(VENV)/.docs-installed

.PHONY: demo test test-slow lint bench docs clean FORCE
# a recipe that fails half-way leaves no target behind (e.g. the engine's digest before its warm-up check)
.DELETE_ON_ERROR:

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

# The engine compiled ahead of time (sloshshaper/_aot.py), rebuilt whenever one of its sources
# changes, so no command a user runs waits for a compiler (or imports numba); then every command
# path runs once on a tiny problem (sloshshaper/_warm.py, ~1 s), which checks the build.
ENGINE_AOT := src/sloshshaper/simulate/_engine_aot.sha256
ENGINE_SOURCES := $(addprefix src/sloshshaper/,simulate/engine.py simulate/kernel_metrics.py simulate/system.py _aot.py)

# a module deleted by hand while its digest stays would leave every command on numba's JIT: rebuild
# (a phony prerequisite, not a phony target: .DELETE_ON_ERROR still removes a digest whose build failed)
$(ENGINE_AOT): $(STAMP) $(ENGINE_SOURCES) $(if $(wildcard src/sloshshaper/simulate/_engine_aot*.so),,FORCE)
	$(BIN)/python -m sloshshaper._aot
	$(BIN)/python -m sloshshaper._warm -q

demo: $(ENGINE_AOT)
	$(BIN)/sloshshaper report --out out/
	@echo "report: $(CURDIR)/out/report.html (self-contained, opens offline; numbers in out/report.json, curves in out/csv/)"

test: $(ENGINE_AOT)
	$(BIN)/python -m pytest -q -m "not slow"

test-slow: $(ENGINE_AOT)
	$(BIN)/python -m pytest -q -m slow; rc=$$?; test $$rc -eq 0 -o $$rc -eq 5  # exit 5 (none selected) is not a failure

lint: $(STAMP)
	$(BIN)/ruff check src tests bench

$(DOCS_STAMP): $(ENGINE_AOT) pyproject.toml
	$(BIN)/python -m pip install --quiet -e '.[dev,docs]'
	touch $(DOCS_STAMP)

# The documentation site, from nothing, into site/: warnings are errors, every gallery example
# runs; then tests/test_docs.py checks the built site (API names, links, a headless browser).
docs: $(DOCS_STAMP)
	rm -rf site build/docs-doctrees docs/api docs/gallery docs/_cli_output docs/sg_execution_times.rst
	$(BIN)/python -m sphinx -b html -W --keep-going -q -d build/docs-doctrees docs site
	SLOSHSHAPER_DOCS_SITE=$(CURDIR)/site $(BIN)/python -m pytest -q -p no:cacheprovider tests/test_docs.py

bench: $(ENGINE_AOT)
	for f in bench/[!_]*.py; do echo "== $$f"; $(BIN)/python $$f || exit 1; done

clean:
	rm -rf $(VENV) src/sloshshaper/simulate/_engine_aot* out build site docs/api docs/gallery docs/_cli_output docs/sg_execution_times.rst src/*.egg-info .pytest_cache

FORCE:
