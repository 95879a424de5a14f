# Two commands matter: `make demo` and `make test`. Both create .venv when it is absent.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
DOCS_STAMP := $(VENV)/.docs-installed

.PHONY: demo test test-slow lint bench docs clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	$(BIN)/python -m sloshshaper._warm -q  # compile every numba kernel now, not in a user's first command
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/sloshshaper report --out out/
	@echo "report: $(CURDIR)/out/report.html (self-contained, opens offline; numbers in out/report.json, curves in out/csv/)"

test: $(STAMP)
	$(BIN)/python -m pytest -q -m "not slow"

test-slow: $(STAMP)
	$(BIN)/python -m pytest -q -m slow; rc=$$?; test $$rc -eq 0 -o $$rc -eq 5  # exit 5 (none selected) is not a failure

lint: $(STAMP)
	$(BIN)/ruff check src tests bench

$(DOCS_STAMP): $(STAMP) pyproject.toml
	$(BIN)/python -m pip install --quiet -e '.[dev,docs]'
	touch $(DOCS_STAMP)

# The documentation site, from nothing, into site/: warnings are errors, every gallery example
# runs; then tests/test_docs.py checks the built site (API names, links, a headless browser).
docs: $(DOCS_STAMP)
	rm -rf site build/docs-doctrees docs/api docs/gallery docs/_cli_output docs/sg_execution_times.rst
	$(BIN)/python -m sphinx -b html -W --keep-going -q -d build/docs-doctrees docs site
	SLOSHSHAPER_DOCS_SITE=$(CURDIR)/site $(BIN)/python -m pytest -q -p no:cacheprovider tests/test_docs.py

bench: $(STAMP)
	for f in bench/*.py; do echo "== $$f"; $(BIN)/python $$f || exit 1; done

clean:
	rm -rf $(VENV) out build site docs/api docs/gallery docs/_cli_output docs/sg_execution_times.rst src/*.egg-info .pytest_cache
