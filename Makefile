# medaextra: two commands do all set-up on a fresh machine (they create .venv when missing).
#   make book   execute every notebook and build the HTML book into _build/html
#   make test   unit tests + nbval over every notebook (fast mode) + headless book build (-n -W)
SHELL := /bin/bash
.SHELLFLAGS := -euo pipefail -c
.DEFAULT_GOAL := help

PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
PY     := $(VENV)/bin/python
JB     := $(VENV)/bin/jupyter-book
STAMP  := $(VENV)/.medaextra-installed
export PYTHONHASHSEED := 0

NBVAL_FLAGS := --nbval-lax --nbval-current-env --nbval-cell-timeout=1200 \
               --nbval-sanitize-with tests/nbval_sanitize.cfg
# Tests run on two worker processes (pytest-xdist); a notebook's cells stay together on one of them.
XDIST       := -n 2
TEST_BUILD  := _build/test
# nbval's executed notebooks, handed to the test build so that each notebook runs once (tests/nbshare.py).
NB_SHARE    := _build/nbval-executed
FAST_ENV    = MEDAEXTRA_FAST=1 MEDAEXTRA_KIEL_DIR= MEDAEXTRA_CACHE_DIR=$(TEST_CACHE)
# Result caches (medaextra.cache): one for the fast test runs, one for the full book; `make clean` removes both.
TEST_CACHE  := $(CURDIR)/.cache/test
BOOK_CACHE  := $(CURDIR)/.cache/book

.PHONY: help venv book test check unit nbval book-test html-test browser-test browser lab lock refresh-notebooks clean mathjax

# MathJax is served from the built book itself (no CDN), so a book built and read offline shows typeset
# math. It is fetched once from the npm registry (integrity-checked by npm) into .cache/ and copied into
# the build's _static/ by Sphinx (html_static_path and mathjax_path in _config.yml).
MATHJAX_VERSION := 3.2.2
MATHJAX_STATIC  := .cache/mathjax-static
MATHJAX         := $(MATHJAX_STATIC)/mathjax/tex-chtml.js

help:
	@echo "make book    build the whole book (executes notebooks; cached) -> _build/html/index.html"
	@echo "make test    everything CI runs: unit tests, nbval (fast), headless book build, HTML checks"
	@echo "make check   quick edit loop: unit tests and notebook hygiene only"
	@echo "make lab     open the notebooks in JupyterLab"
	@echo "make clean   remove build outputs and result caches (keeps .venv)"

$(STAMP): requirements.txt pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.txt
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps -e .
	@touch $(STAMP)

venv: $(STAMP)

# MEDAEXTRA_PROGRESS=1: each chapter's kernel writes a line to this log as each code cell starts and ends,
# with its time (medaextra.progress), after MyST-NB's "Executing notebook" line that names the chapter.
# Jupyter Book's cache keys a notebook by its own code only. What else its outputs depend on: the medaextra
# modules it imports, with everything they import, and the lock file, shipped data, Kiel tracker files,
# perturbation and versions. `medaextra book-cache` keeps each notebook's fingerprint of those in
# _build/.fingerprints.json and removes from the cache only the notebooks whose fingerprint changed, naming
# them and the changed modules (a plot module's edit re-executes the chapters that import it; the long
# runs' seeds still come from .cache/book, keyed by the experiment's own modules). Results are never
# stale. Without a cache every notebook runs. --all re-reads every page, so that a removed notebook is
# executed again and a changed _config.yml reaches every page (the others still come from the cache).
book: venv $(MATHJAX)
	$(PY) -m medaextra book-cache
	MEDAEXTRA_PROGRESS=1 MEDAEXTRA_CACHE_DIR=$(BOOK_CACHE) $(JB) build . --all --builder html -n -W --keep-going
	@echo "book: $(CURDIR)/_build/html/index.html"

test: venv unit nbval book-test html-test browser-test

check: venv
	MEDAEXTRA_KIEL_DIR= $(PY) -m pytest -q -x -m "not book_html and not slow"

unit: venv
	MEDAEXTRA_KIEL_DIR= $(PY) -m pytest $(XDIST) -m "not book_html"

nbval: venv
	rm -rf $(NB_SHARE)
	$(FAST_ENV) $(PY) -m pytest $(NBVAL_FLAGS) $(XDIST) --dist loadfile -p tests.nbshare --nb-share $(NB_SHARE) notebooks

# The fast build, headless, failing on any warning. Notebooks that nbval has just run (same code, same
# settings) come from its run; any other notebook is executed here.
book-test: venv $(MATHJAX)
	rm -rf $(TEST_BUILD)
	$(FAST_ENV) $(PY) tests/nbshare.py seed $(NB_SHARE) $(TEST_BUILD)/_build/.jupyter_cache notebooks
	MEDAEXTRA_PROGRESS=1 $(FAST_ENV) $(JB) build . --builder html --path-output $(TEST_BUILD) -n -W --keep-going

html-test: venv
	MEDAEXTRA_BOOK_HTML=$(TEST_BUILD)/_build/html $(PY) -m pytest -m book_html tests/test_book_html.py

# The fast test build in headless Chromium with the network off (tests/test_book_browser.py); the browser is
# Debian's, installed here when missing (these machines run as root), the driver bindings from PyPI.
BROWSER_STAMP := $(VENV)/.medaextra-browser-installed
browser: $(BROWSER_STAMP)

$(BROWSER_STAMP): requirements-browser.txt $(STAMP)
	@if ! command -v chromium >/dev/null || ! command -v chromedriver >/dev/null; then \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	    echo "browser: installing chromium and chromium-driver (apt-get)"; \
	    apt-get install -y -q chromium chromium-driver >/dev/null || { apt-get update -q >/dev/null && apt-get install -y -q chromium chromium-driver >/dev/null; }; \
	  else echo "browser: Chromium is missing: install it with 'sudo apt-get install -y chromium chromium-driver'" >&2; exit 1; fi; fi
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements-browser.txt
	@touch $(BROWSER_STAMP)

browser-test: venv browser
	MEDAEXTRA_BOOK_HTML=$(TEST_BUILD)/_build/html $(PY) -m pytest -m book_html tests/test_book_browser.py

# JupyterLab refuses to start as root without --allow-root; these machines (and many containers) run as root.
LAB_ARGS ?=
lab: venv
	@root=""; if [ "$$(id -u)" = 0 ]; then root="--allow-root"; \
	  echo "lab: running as root (as in many containers): starting JupyterLab with --allow-root"; fi; \
	MEDAEXTRA_LIVE=1 exec $(VENV)/bin/jupyter lab $$root $(LAB_ARGS) notebooks

# Re-run notebooks (fast mode) and keep only the outputs of NBVAL_CHECK_OUTPUT cells.
refresh-notebooks: venv
	MEDAEXTRA_KIEL_DIR= $(PY) -m medaextra notebooks refresh notebooks/*.ipynb

# Re-lock requirements.txt from the current environment (after changing pyproject.toml ranges).
lock: venv
	$(PY) -m pip freeze --exclude-editable | grep -v '^medaextra' > requirements.txt

mathjax: $(MATHJAX)

$(MATHJAX):
	@command -v npm >/dev/null || { echo "mathjax: npm is needed once to fetch MathJax $(MATHJAX_VERSION) for offline math (apt-get install -y npm)" >&2; exit 1; }
	rm -rf .cache/mathjax-pack $(MATHJAX_STATIC) && mkdir -p .cache/mathjax-pack $(MATHJAX_STATIC)/mathjax/output/chtml/fonts $(MATHJAX_STATIC)/mathjax/input/tex
	cd .cache/mathjax-pack && npm pack --silent mathjax@$(MATHJAX_VERSION) >/dev/null && tar -xzf mathjax-$(MATHJAX_VERSION).tgz
	cd .cache/mathjax-pack/package/es5 && cp -r a11y ui ../../../../$(MATHJAX_STATIC)/mathjax/ \
	  && cp -r input/tex/extensions ../../../../$(MATHJAX_STATIC)/mathjax/input/tex/ \
	  && cp -r output/chtml/fonts/woff-v2 ../../../../$(MATHJAX_STATIC)/mathjax/output/chtml/fonts/ \
	  && cp tex-chtml.js ../../../../$(MATHJAX)
	rm -rf .cache/mathjax-pack

clean:
	rm -rf _build .pytest_cache .cache notebooks/.cache .hypothesis
