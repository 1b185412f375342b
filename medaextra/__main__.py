"""``python -m medaextra``: the command-line interface (see :mod:`medaextra.cli`)."""

from medaextra.cli import main

if __name__ == "__main__":
    raise SystemExit(main())
