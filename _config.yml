# Jupyter Book v1 configuration (jupyter-book >=1.0.4,<2; v2 cannot build offline here).
title: "MedaExtra: a stick-insect robot's self-organized locomotion, reproduced"
author: the medaextra developers
copyright: "2026"
logo: ""

# Build only what _toc.yml lists; never look into environments, outputs or package code.
only_build_toc_files: true
exclude_patterns:
  - .venv
  - _build
  - .jupyter_cache
  - "**.ipynb_checkpoints"
  - .ci
  - data
  - medaextra
  - tests
  - README.md
  - .pytest_cache
  - "*.egg-info"

execute:
  # `make book` re-uses outputs of unchanged notebooks (cache in _build/.jupyter_cache);
  # `make test` builds into a fresh folder, so every notebook runs there.
  execute_notebooks: cache
  timeout: 3600          # seconds per cell: the longest full-length cells take several minutes alone; this leaves room on a loaded machine
  allow_errors: false    # a notebook stops at its first failing cell
  # A failing notebook is a warning (so, under -W, an error) and the build goes on with the next one
  # (--keep-going): `make book` builds every chapter and then fails, naming each failing chapter, and
  # show_tb prints the error, which for a chapter's last cell (check_claims) lists every failed claim.
  raise_on_error: false
  show_tb: true
  stderr_output: warn    # anything a notebook writes to stderr is a warning (an error under -W)
  run_in_temp: false

parse:
  myst_enable_extensions:
    - amsmath
    - dollarmath
    - colon_fence
    - deflist
    - substitution

bibtex_bibfiles:
  - book/references.bib

html:
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false
  home_page_in_navbar: true

launch_buttons:
  notebook_interface: jupyterlab

sphinx:
  local_extensions:
    medaextra_book: book/_ext   # de-duplicates the page scripts (see the module)
  config:
    numfig: true
    numfig_secnum_depth: 0
    bibtex_reference_style: author_year
    bibtex_default_style: plain
    nb_merge_streams: true
    html_show_copyright: false
    html_last_updated_fmt: ""
    html_context:
      default_mode: auto   # light or dark after the reader's system (unset, the theme logs an error in every page)
    # math offline: MathJax from the book's own _static/ (fetched by `make mathjax`), not from a CDN
    html_static_path: [".cache/mathjax-static"]
    mathjax_path: mathjax/tex-chtml.js
